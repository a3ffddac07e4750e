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
#include "apps/common/stability.hpp"
#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <functional>
#include <memory>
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
    int exit_code = exit_ok; // 128 + the signal number when interrupted
    std::string status;      // ok, unstable, interrupted, stopped (--max-steps)
    double wall_seconds = 0;
    std::size_t steps = 0;
    std::string message;
};

// Prints the per-stage table (busy seconds, share, microseconds per particle
// per step over the `steps` this process took) and returns it as JSON for
// summary.json.
template <int Dim>
nlohmann::json timing_table(const engine::Simulation<Dim>& sim, double wall, int threads,
                            std::size_t steps, bool print);

// Chrome trace-event JSON (Perfetto, chrome://tracing): one event per node run.
void write_trace(const std::string& path, const engine::StageTimers& timers);

// Called by app_main once the flags are parsed and --out exists, before any
// stepping: refuses (std::invalid_argument, exit 2) a --trace or --graph-json
// file whose folder is missing or not writable, naming the path; and ignores
// SIGXFSZ, so that a file-size limit (ulimit -f) makes a write fail with EFBIG,
// a message and exit 4, instead of killing the run with a core dump.
void prepare_outputs(const CommonOptions& opt);

// Copies the particle store into a SWIFT-layout snapshot and writes it atomically.
// (apps/common/checkpoint.hpp writes the same layout plus the engine state.)
template <int Dim>
void write_snapshot(const std::string& path, const engine::Simulation<Dim>& sim,
                    const std::map<std::string, std::string>& parameters);

// Wall seconds from one checkpoint (or the start of the run) to the next:
// the first comes after a minute, or sooner at a shorter cadence, so that a
// run killed at any time after its first minute resumes; then one every
// `cadence_minutes` (--checkpoint-every). 0 minutes: none (infinity).
double checkpoint_wait_seconds(double cadence_minutes, bool first);

template <int Dim>
class Run {
public:
    using Diagnostics = std::function<void(const engine::Simulation<Dim>&, nlohmann::json&)>;

    Run(CommonOptions opt, std::string app_name, std::map<std::string, std::string> parameters)
        : opt_(std::move(opt)), app_(std::move(app_name)), parameters_(std::move(parameters)) {}

    // Steps sim to opt.t_end (or continues from opt.restart); `final_diagnostics`
    // adds the app's numbers to summary.json once t_end is reached; `on_output`
    // runs at every snapshot time and may add to the output's summary entry.
    // Checkpoints at opt.checkpoint_every / checkpoint_dt, at the end, and on
    // SIGINT, SIGTERM or SIGHUP (then it returns 128 + the signal number).
    RunResult execute(engine::Simulation<Dim>& sim, const Diagnostics& final_diagnostics,
                      const Diagnostics& on_output = {});

    // An app's own column in energy.csv, evaluated after every step
    // (for example the Kelvin-Helmholtz mode amplitude).
    using Column = std::function<double(const engine::Simulation<Dim>&)>;
    void add_column(std::string name, Column value) {
        columns_.push_back({std::move(name), std::move(value), {}});
    }
    // An app column's value at every step so far, as (time, value); it
    // survives restarts (the checkpoint holds it), unlike an app's own copy.
    std::vector<std::pair<double, double>> history(const std::string& column) const;
    // summary.json's entries of every output so far, restarts included.
    const nlohmann::json& outputs() const { return outputs_; }

private:
    struct AppColumn {
        std::string name;
        Column value;
        std::vector<double> values; // one per step
    };
    // A new energy.csv; on a restart it starts with the first `keep_rows` rows
    // of `previous` (the checkpoint's folder's energy.csv).
    void open_energy_csv(const engine::Simulation<Dim>& sim, std::uint64_t keep_rows,
                         const std::string& previous);
    void log_row(const engine::Simulation<Dim>& sim);

    // The steps of execute(): --describe (prints and throws Described), a
    // restart's state, a snapshot, a checkpoint, the end-of-run message for a
    // stop or an interruption, and summary.json with the timing table.
    [[noreturn]] void describe(engine::Simulation<Dim>& sim) const;
    void resume(engine::Simulation<Dim>& sim, StabilityMonitor<Dim>& monitor);
    void output(const engine::Simulation<Dim>& sim, StabilityMonitor<Dim>& monitor,
                const Diagnostics& on_output);
    void checkpoint(const engine::Simulation<Dim>& sim, const StabilityMonitor<Dim>& monitor) const;
    void report_stop(const engine::Simulation<Dim>& sim, RunResult& result) const;
    void write_summary(const engine::Simulation<Dim>& sim, nlohmann::json summary,
                       RunResult& result, const Diagnostics& final_diagnostics,
                       std::size_t first_step);
    std::string checkpoint_path() const { return opt_.out + "/checkpoint.hdf5"; }

    // Where the run is in its outputs: the next snapshot's index and time, and
    // the energy.csv rows a restart keeps.
    struct Cursor {
        int snapshot_index = 0;
        double next_output = 0;
        std::uint64_t kept_rows = 0;
    };
    Cursor cursor_;
    std::size_t evaluations_at_start_ = 0; // density evaluations before this run's first step

    CommonOptions opt_;
    std::string app_;
    std::map<std::string, std::string> parameters_;
    std::vector<AppColumn> columns_;
    std::vector<double> column_times_;
    nlohmann::json outputs_ = nlohmann::json::array();
    // energy.csv, appended and flushed row by row: a kill loses at most one row.
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> energy_{nullptr, &std::fclose};
    std::uint64_t energy_rows_ = 0;
};

extern template class Run<1>;
extern template class Run<2>;
extern template class Run<3>;

} // namespace apps
