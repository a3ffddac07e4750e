// The run loop shared by the thin apps: steps the engine to t_end, writes
// snapshots, energy.csv, summary.json, a timing table and a trace.
//
//   apps::Run<1> run(opt, app_name, config_text);
//   auto result = run.execute(sim, [&](auto& sim, nlohmann::json& diag) { ... });
//   return result.exit_code;
//
// It sits above engine/ and io/ so that the engine never includes io/.
#pragma once

#include "apps/common/options.hpp"
#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace apps {

// Exit codes users can script against.
enum ExitCode { exit_ok = 0, exit_bad_input = 2, exit_unstable = 3, exit_io_error = 4 };

// Thrown by Run::execute under --describe once the scene is described, so that
// no app goes on to post-process a run that never happened; app_main returns
// its exit code.
struct Described {
    int exit_code;
};

struct RunResult {
    int exit_code = exit_ok;
    double wall_seconds = 0;
    std::size_t steps = 0;
    std::string message;
};

// Prints the per-stage table (busy seconds, share, microseconds per particle
// per step) and returns it as JSON for summary.json.
template <int Dim>
nlohmann::json timing_table(const engine::Simulation<Dim>& sim, double wall, int threads,
                            bool print);

// Chrome trace-event JSON (Perfetto, chrome://tracing): one event per node run.
void write_trace(const std::string& path, const engine::StageTimers& timers);

// Called by app_main once the flags are parsed and --out exists, before any
// stepping: refuses (std::invalid_argument, exit 2) a --trace or --graph-json
// file whose folder is missing or not writable, naming the path; and ignores
// SIGXFSZ, so that a file-size limit (ulimit -f) makes a write fail with EFBIG,
// a message and exit 4, instead of killing the run with a core dump.
void prepare_outputs(const CommonOptions& opt);

// Copies the particle store into a SWIFT-layout snapshot and writes it atomically.
template <int Dim>
void write_snapshot(const std::string& path, const engine::Simulation<Dim>& sim,
                    const std::map<std::string, std::string>& parameters);

template <int Dim>
class Run {
public:
    using Diagnostics = std::function<void(const engine::Simulation<Dim>&, nlohmann::json&)>;

    Run(CommonOptions opt, std::string app_name, std::map<std::string, std::string> parameters)
        : opt_(std::move(opt)), app_(std::move(app_name)), parameters_(std::move(parameters)) {}

    // Steps sim to opt.t_end; `final_diagnostics` adds the app's numbers to
    // summary.json; `on_output` runs at every snapshot time.
    RunResult execute(engine::Simulation<Dim>& sim, const Diagnostics& final_diagnostics,
                      const Diagnostics& on_output = {});

    // An app's own column in energy.csv, evaluated after every step
    // (for example the Kelvin-Helmholtz mode amplitude).
    using Column = std::function<double(const engine::Simulation<Dim>&)>;
    void add_column(std::string name, Column value) {
        columns_.push_back({std::move(name), std::move(value)});
    }

private:
    void log_row(const engine::Simulation<Dim>& sim);
    void write_energy_csv() const;

    CommonOptions opt_;
    std::string app_;
    std::map<std::string, std::string> parameters_;
    std::vector<std::string> energy_rows_;
    std::string header_; // energy.csv columns: time, step, the scene's diagnostics
    std::vector<std::pair<std::string, Column>> columns_;
};

extern template class Run<1>;
extern template class Run<2>;
extern template class Run<3>;

} // namespace apps
