#include "apps/common/driver.hpp"

#include "apps/common/stability.hpp"
#include "engine/checks.hpp"

#include "apps/common/checkpoint.hpp"
#include "apps/common/mhd_options.hpp"
#include "apps/common/run_folder.hpp"
#include "engine/audit.hpp"
#include "io/atomic_file.hpp"
#include "io/snapshot.hpp"

#include <tbb/task_arena.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace apps {

// --- timing table and trace -----------------------------------------------

// steps: the steps this process took (a restarted run's timers start at zero).
template <int Dim>
nlohmann::json timing_table(const engine::Simulation<Dim>& sim, double wall, int threads,
                            std::size_t steps, bool print) {
    const auto& t = sim.timers();
    const double per = 1e6 / (static_cast<double>(sim.particles().size()) *
                              static_cast<double>(std::max<std::size_t>(steps, 1)));
    nlohmann::json stages = nlohmann::json::array();
    std::ostringstream os;
    os << "\n"
       << std::left << std::setw(16) << "stage" << std::right << std::setw(11) << "busy [s]"
       << std::setw(11) << "wall [s]" << std::setw(8) << "share" << std::setw(14)
       << "us/part/step\n";
    for (const auto& name : t.order()) {
        const bool phase = t.is_phase(name);
        const double w = t.wall_seconds(name, threads);
        const double share = wall > 0 ? w / wall : 0;
        std::ostringstream busy;
        if (phase)
            busy << "-";
        else
            busy << std::fixed << std::setprecision(3) << t.busy(name);
        os << std::left << std::setw(16) << (phase ? name + " *" : name) << std::right
           << std::setw(11) << busy.str() << std::fixed << std::setprecision(3) << std::setw(11)
           << w << std::setw(7) << std::setprecision(1) << 100 * share << "%" << std::setw(13)
           << std::setprecision(3) << w * per << "\n";
        stages.push_back({{"stage", name},
                          {"outside_graph", phase},
                          {"busy_seconds", phase ? 0.0 : t.busy(name)},
                          {"wall_seconds", w},
                          {"share", share},
                          {"us_per_particle_step", w * per}});
    }
    // Thread-seconds the graph's nodes left unused while it ran.
    const double idle = std::max(0.0, t.wall() * threads - t.total_busy());
    os << std::left << std::setw(16) << "idle in graph" << std::right << std::setw(11)
       << std::setprecision(3) << idle << "\n"
       << "wall " << std::setprecision(3) << wall << " s, " << steps << " steps, "
       << sim.particles().size() << " particles, " << threads
       << " threads: " << std::setprecision(3) << wall * per << " us per particle per step\n"
       << "(busy: thread-seconds in graph nodes; wall: busy / threads for a graph stage;\n"
       << " * runs outside the graph on the calling thread with parallel parts: measured wall)\n";
    if (print) std::cout << os.str();
    return {{"stages", stages},
            {"graph_idle_thread_seconds", idle},
            {"us_per_particle_step", wall * per}};
}

// With individual timesteps: how many particles took each level of step last,
// level 0 the longest (each level's step half the one above).
template <int Dim>
std::vector<std::size_t> step_occupancy(const engine::Particles<Dim>& p) {
    const double* ticks = p.col(engine::Field::step_ticks);
    const double longest = *std::max_element(ticks, ticks + p.size());
    std::vector<std::size_t> count;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto level = static_cast<std::size_t>(std::lround(std::log2(longest / ticks[i])));
        if (level >= count.size()) count.resize(level + 1, 0);
        ++count[level];
    }
    return count;
}

// The last step's bins and the updates individual steps would have taken.
template <int Dim>
nlohmann::json timestep_bins_summary(const engine::Simulation<Dim>& sim, bool print) {
    const auto& bins = sim.timestep_bins();
    const auto& st = sim.stats();
    const double ratio =
        st.individual_updates > 0 ? st.global_updates / st.individual_updates : 1.0;
    const auto histogram = bins.histogram();
    if (print && !histogram.empty()) {
        std::cout << "timestep bins: individual steps would take " << std::setprecision(3) << ratio
                  << "x fewer particle updates than these global ones (estimated);\n"
                  << "  particles per bin at the end, dt = " << std::setprecision(3) << bins.dt_min
                  << " x 2^bin:";
        for (std::size_t L = 0; L < histogram.size(); ++L)
            std::cout << " " << L << ":" << histogram[L];
        std::cout << "\n";
    }
    return {{"dt_min", bins.dt_min},
            {"limiter_gap", engine::TimestepBins::limiter_gap},
            {"histogram_last_step", histogram},
            {"particle_updates_global", st.global_updates},
            {"particle_updates_individual_estimate", st.individual_updates},
            {"update_ratio_estimate", ratio}};
}

void write_trace(const std::string& path, const engine::StageTimers& timers) {
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : timers.events())
        events.push_back({{"name", e.stage},
                          {"cat", "stage"},
                          {"ph", "X"},
                          {"ts", static_cast<double>(e.start_ns) * 1e-3},
                          {"dur", static_cast<double>(e.end_ns - e.start_ns) * 1e-3},
                          {"pid", 0},
                          {"tid", e.thread},
                          {"args", {{"block", e.block}, {"step", e.step}}}});
    io::write_text_atomic(
        path, nlohmann::json{{"traceEvents", events}, {"displayTimeUnit", "ms"}}.dump());
}

// --- output paths -----------------------------------------------------------

namespace {
// A file the run writes at its end: its folder must exist and be writable now,
// not after hours of stepping.
void check_output_file(const std::string& flag, const std::string& path, const std::string& out) {
    namespace fs = std::filesystem;
    if (path.empty()) return;
    const fs::path file(path);
    fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
    std::error_code ec;
    // The run creates --out itself (once it has started): a file inside it
    // needs the nearest folder that exists above it to be writable.
    if (!fs::exists(folder, ec) && fs::path(out).lexically_normal() == folder.lexically_normal())
        for (folder = folder.parent_path(); !folder.empty() && !fs::exists(folder, ec);)
            folder = folder.parent_path();
    if (folder.empty()) folder = ".";
    // The write replaces the file by a rename: a device (/dev/null) or a pipe
    // would be replaced too, so only a regular file or a new name is accepted.
    if (fs::exists(file, ec) && !fs::is_regular_file(file, ec))
        throw std::invalid_argument(flag + ": '" + path + "' exists and is not a regular file");
    if (!fs::is_directory(folder, ec))
        throw std::invalid_argument(flag + ": cannot write '" + path + "': the folder '" +
                                    folder.string() + "' does not exist");
    if (::access(folder.c_str(), W_OK | X_OK) != 0)
        throw std::invalid_argument(flag + ": cannot write '" + path + "': folder '" +
                                    folder.string() + "': " + std::strerror(errno));
}
} // namespace

void prepare_outputs(const CommonOptions& opt) {
    std::signal(SIGXFSZ, SIG_IGN);
    check_output_file("--trace", opt.trace, opt.out);
    check_output_file("--graph-json", opt.graph_json, opt.out);
}

// --- snapshots ------------------------------------------------------------

template <int Dim>
void write_snapshot(const std::string& path, const engine::Simulation<Dim>& sim,
                    const std::map<std::string, std::string>& parameters) {
    io::write_snapshot(path, snapshot_data(sim, parameters));
}

// --- signals --------------------------------------------------------------

namespace {

volatile std::sig_atomic_t pending_signal = 0;

extern "C" void remember_signal(int signal) {
    if (pending_signal != 0) { // a second ^C: stop at once
        std::signal(signal, SIG_DFL);
        std::raise(signal);
    }
    pending_signal = signal;
}

// SIGINT, SIGTERM and SIGHUP ask the run loop to checkpoint and stop after
// the current step; the previous handlers come back afterwards.
class SignalGuard {
public:
    SignalGuard() {
        pending_signal = 0;
        struct sigaction action {};
        action.sa_handler = remember_signal;
        sigemptyset(&action.sa_mask);
        action.sa_flags = SA_RESTART;
        for (std::size_t k = 0; k < signals_.size(); ++k)
            sigaction(signals_[k], &action, &previous_[k]);
    }
    ~SignalGuard() {
        for (std::size_t k = 0; k < signals_.size(); ++k)
            sigaction(signals_[k], &previous_[k], nullptr);
    }
    SignalGuard(const SignalGuard&) = delete;
    SignalGuard& operator=(const SignalGuard&) = delete;

private:
    std::array<int, 3> signals_{SIGINT, SIGTERM, SIGHUP};
    std::array<struct sigaction, 3> previous_{};
};

const char* signal_name(int signal) {
    switch (signal) {
    case SIGINT:
        return "SIGINT";
    case SIGTERM:
        return "SIGTERM";
    case SIGHUP:
        return "SIGHUP";
    default:
        return "a signal";
    }
}

std::string snapshot_name(const std::string& dir, int index) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "/snapshot_%04d.hdf5", index);
    return dir + buf;
}

[[noreturn]] void io_fail(const std::string& path, const std::string& what) {
    throw io::WriteError(path + ": " + what + ": " + std::strerror(errno));
}

} // namespace

// --- output folders -------------------------------------------------------

namespace {

// The kernel support must fit twice into a periodic box: a resolution too
// coarse for --hfact is the user's input, named as such.
template <int Dim>
void check_support(const engine::Simulation<Dim>& sim, const CommonOptions& opt) {
    try {
        sim.check_support_fits_box();
    } catch (const engine::SupportExceedsBox& e) {
        const char axis[] = {'x', 'y', 'z'};
        throw std::invalid_argument(
            "--hfact " + short_number(hfact_from(opt)) + " with --n " + std::to_string(opt.n) +
            ": the kernel support radius (" + short_number(e.radius) +
            ") is not smaller than half the periodic box (" + short_number(e.length) + " along " +
            axis[e.axis] +
            "), so a particle would meet its own periodic image; lower --hfact or raise --n");
    }
}

void prepare_folder(const CommonOptions& opt, const std::string& app) {
    take_run_folder(opt, app);
    if (!opt.config_text.empty()) io::write_text_atomic(opt.out + "/config.toml", opt.config_text);
}

} // namespace

// --- the run loop ---------------------------------------------------------

double checkpoint_wait_seconds(double cadence_minutes, bool first) {
    if (!(cadence_minutes > 0)) return std::numeric_limits<double>::infinity();
    const double cadence = 60.0 * cadence_minutes;
    return first ? std::min(60.0, cadence) : cadence;
}

namespace {
template <int Dim>
bool all_finite(const engine::Particles<Dim>& p) {
    std::vector<std::uint32_t> all(p.size());
    std::iota(all.begin(), all.end(), 0u);
    return !engine::first_non_finite(p, p.allocated(), all).found();
}
} // namespace

template <int Dim>
std::vector<std::pair<double, double>> Run<Dim>::history(const std::string& column) const {
    for (const auto& c : columns_)
        if (c.name == column) {
            std::vector<std::pair<double, double>> out;
            for (std::size_t k = 0; k < c.values.size(); ++k)
                out.emplace_back(column_times_[k], c.values[k]);
            return out;
        }
    throw std::out_of_range("energy.csv has no app column '" + column + "'");
}

// A new energy.csv with its header, or (restart) the old one cut back to the
// rows the checkpoint had written; then appended row by row.
template <int Dim>
void Run<Dim>::open_energy_csv(const engine::Simulation<Dim>& sim, std::uint64_t keep_rows,
                               const std::string& previous) {
    const std::string path = opt_.out + "/energy.csv";
    std::string header = "time,step";
    for (const auto& name : sim.diagnostics().names())
        header += "," + name;
    for (const auto& column : columns_)
        header += "," + column.name;
    std::string text = header + "\n";
    if (keep_rows > 0) {
        std::ifstream old(previous);
        std::string line;
        std::getline(old, line); // the old header
        std::uint64_t kept = 0;
        while (kept < keep_rows && std::getline(old, line)) {
            text += line + "\n";
            ++kept;
        }
        if (kept < keep_rows)
            std::fprintf(stderr,
                         "note: %s holds %llu of the %llu rows before the checkpoint; the new "
                         "rows follow them\n",
                         previous.c_str(), static_cast<unsigned long long>(kept),
                         static_cast<unsigned long long>(keep_rows));
        energy_rows_ = kept;
    }
    io::write_text_atomic(path, text);
    energy_.reset(std::fopen(path.c_str(), "a"));
    if (!energy_) io_fail(path, "cannot open for appending");
}

template <int Dim>
void Run<Dim>::log_row(const engine::Simulation<Dim>& sim) {
    if (!columns_.empty()) column_times_.push_back(sim.time()); // only apps with columns need it
    for (auto& c : columns_)
        c.values.push_back(c.value(sim));
    if (!energy_) return;
    std::ostringstream os;
    // 17 digits: the values read back are the values computed.
    os << std::setprecision(17) << sim.time() << ',' << sim.steps();
    for (const double v : sim.diagnostics().values())
        os << ',' << v;
    for (const auto& c : columns_)
        os << ',' << c.values.back();
    os << '\n';
    const std::string row = os.str();
    const std::string path = opt_.out + "/energy.csv";
    if (std::fputs(row.c_str(), energy_.get()) < 0 || std::fflush(energy_.get()) != 0)
        io_fail(path, "cannot append a row");
    ++energy_rows_;
}

namespace {

using clock = std::chrono::steady_clock;

double seconds_between(clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

// When the next checkpoint is due: after `--checkpoint-every` wall minutes
// (the first sooner, checkpoint_wait_seconds) or at each multiple of
// `--checkpoint-dt` in simulated time, whichever comes first.
class CheckpointCadence {
public:
    CheckpointCadence(const CommonOptions& opt, double time)
        : every_minutes_(opt.checkpoint_every), dt_(opt.checkpoint_dt),
          wait_(checkpoint_wait_seconds(every_minutes_, true)), last_(clock::now()),
          next_time_(dt_ > 0 ? (std::floor(time / dt_ + 1e-9) + 1) * dt_ : 0) {}

    // Whether one is due at simulated `time`; moves the time cadence past it.
    bool due(double time, double eps, clock::time_point now) {
        const bool wall_due = seconds_between(last_, now) >= wait_;
        const bool time_due = dt_ > 0 && time >= next_time_ - eps;
        if (time_due)
            while (next_time_ <= time + eps)
                next_time_ += dt_;
        return wall_due || time_due;
    }
    void written() {
        last_ = clock::now();
        wait_ = checkpoint_wait_seconds(every_minutes_, false);
    }

private:
    double every_minutes_, dt_, wait_;
    clock::time_point last_;
    double next_time_;
};

// A progress line on stderr at most every two seconds, with an ETA from the
// simulated time this leg has covered (a restarted leg counts from its start).
class ProgressLine {
public:
    ProgressLine(bool quiet, double t_end, double leg_start_time)
        : quiet_(quiet), t_end_(t_end), leg_start_time_(leg_start_time), start_(clock::now()),
          last_(start_) {}

    template <int Dim>
    void update(const engine::Simulation<Dim>& sim, clock::time_point now) {
        if (quiet_ || seconds_between(last_, now) <= 2.0) return;
        last_ = now;
        const double elapsed = seconds_between(start_, now);
        const double eta =
            elapsed * (t_end_ - sim.time()) / std::max(sim.time() - leg_start_time_, 1e-30);
        std::fprintf(stderr, "step %6zu  t = %.5g  dt = %.3e  elapsed %.1f s  ETA %.1f s\n",
                     sim.steps(), sim.time(), sim.next_dt(), elapsed, eta);
    }

private:
    bool quiet_;
    double t_end_, leg_start_time_;
    clock::time_point start_, last_;
};

} // namespace

template <int Dim>
void Run<Dim>::describe(engine::Simulation<Dim>& sim) const {
    sim.initialise();
    std::cout << app_ << ": " << sim.particles().size() << " particles, effects:";
    for (const auto& e : sim.effects())
        std::cout << " [" << e.name << "]";
    std::cout << "\n\n" << engine::describe(sim);
    const auto dead = engine::dead_work(sim);
    std::cout << "\n";
    for (const auto& d : dead)
        std::cout << "dead work: " << d << "\n";
    if (dead.empty()) std::cout << "dead work: none\n";
    std::cout.flush();
    throw Described{dead.empty() ? exit_ok : 1};
}

template <int Dim>
void Run<Dim>::resume(engine::Simulation<Dim>& sim, StabilityMonitor<Dim>& monitor) {
    const Checkpoint cp = read_checkpoint(opt_.restart);
    if (cp.run.app != app_)
        throw std::invalid_argument("--restart: " + opt_.restart + " is a checkpoint of " +
                                    cp.run.app + ", not of " + app_);
    sim.restore_state(cp.engine);
    monitor.restore(cp.run.stability, sim);
    cursor_.snapshot_index = cp.run.snapshot_index;
    cursor_.next_output = cp.run.next_output;
    cursor_.kept_rows = cp.run.energy_rows;
    outputs_ = nlohmann::json::parse(cp.run.outputs);
    column_times_ = cp.run.column_times;
    for (auto& c : columns_)
        for (const auto& [name, values] : cp.run.columns)
            if (name == c.name) c.values = values;
    // A run extended past its old t_end: its last output time is behind it.
    while (cursor_.next_output <= sim.time() && cursor_.next_output < opt_.t_end)
        cursor_.next_output = std::min(cursor_.next_output + opt_.dt_out, opt_.t_end);
}

template <int Dim>
void Run<Dim>::output(const engine::Simulation<Dim>& sim, StabilityMonitor<Dim>& monitor,
                      const Diagnostics& on_output) {
    if (!opt_.no_snapshots)
        write_snapshot(snapshot_name(opt_.out, cursor_.snapshot_index), sim, parameters_);
    monitor.sample_separation(sim);
    nlohmann::json entry = {{"index", cursor_.snapshot_index}, {"time", sim.time()}};
    if (on_output) on_output(sim, entry);
    outputs_.push_back(entry);
    ++cursor_.snapshot_index;
}

template <int Dim>
void Run<Dim>::checkpoint(const engine::Simulation<Dim>& sim,
                          const StabilityMonitor<Dim>& monitor) const {
    if (opt_.no_snapshots) return;
    RunState state;
    state.app = app_;
    state.config = opt_.config_text;
    state.snapshot_index = cursor_.snapshot_index;
    state.next_output = cursor_.next_output;
    state.energy_rows = energy_rows_;
    state.outputs = outputs_.dump();
    state.column_times = column_times_;
    for (const auto& c : columns_)
        state.columns.emplace_back(c.name, c.values);
    state.stability = monitor.save();
    write_checkpoint(checkpoint_path(), sim, parameters_, state);
}

template <int Dim>
void Run<Dim>::report_stop(const engine::Simulation<Dim>& sim, RunResult& result) const {
    const std::string how_to_continue = opt_.no_snapshots
                                            ? " (no checkpoint was written: --no-snapshots)"
                                            : "; continue with --restart " + checkpoint_path();
    if (result.status == "interrupted") {
        result.exit_code = 128 + pending_signal;
        result.message = std::string("interrupted by ") + signal_name(pending_signal);
        std::cerr << "\n"
                  << app_ << ": " << result.message << " at step " << sim.steps()
                  << ", t = " << sim.time() << how_to_continue << "\n";
    } else if (result.status == "stopped") {
        result.message = "stopped after --max-steps " + std::to_string(opt_.max_steps);
        std::cerr << app_ << ": " << result.message << " at t = " << sim.time() << how_to_continue
                  << (opt_.no_snapshots ? "" : " (with --max-steps 0 to run on to t_end)") << "\n";
    }
}

template <int Dim>
void Run<Dim>::write_summary(const engine::Simulation<Dim>& sim, nlohmann::json summary,
                             RunResult& result, const Diagnostics& final_diagnostics,
                             std::size_t first_step) {
    const int threads = summary["threads"];
    // The graph time is what the table splits; prologue sweeps are in it too.
    const double wall = sim.timers().wall() + sim.timers().total_phase_wall();
    summary["timing"] = timing_table(sim, wall, threads, sim.steps() - first_step, true);
    summary["wall_seconds"] = result.wall_seconds;
    summary["steps"] = sim.steps();
    summary["t_end"] = sim.time();
    summary["neighbour_rebuilds"] = sim.stats().rebuilds;
    summary["graph_builds"] = sim.stats().graph_builds;
    const auto& st = sim.stats();
    summary["neighbour_rebuild_phases_seconds"] = {{"sort", st.sort},   {"permute", st.permute},
                                                   {"tree", st.tree},   {"query", st.query},
                                                   {"halos", st.halos}, {"graph", st.graph}};
    // Per particle step of this run (with individual timesteps a substep
    // steps only its active particles): the start's density solve included,
    // a restart's earlier legs not.
    const double n = static_cast<double>(sim.particles().size());
    summary["density_evaluations_per_particle_step"] =
        static_cast<double>(st.density_evaluations - evaluations_at_start_) /
        (st.particle_updates + (first_step == 0 ? n : 0.0));
    if (opt_.timestep_bins) summary["timestep_bins"] = timestep_bins_summary(sim, true);
    summary["particle_updates"] = st.particle_updates;
    summary["timesteps"] = opt_.timesteps;
    if (opt_.timesteps == "individual") {
        const auto occupancy = step_occupancy(sim.particles());
        summary["timestep_occupancy"] = occupancy;
        std::cout << "individual timesteps: " << sim.steps() - first_step << " substeps, "
                  << std::setprecision(4)
                  << st.particle_updates / static_cast<double>(sim.particles().size())
                  << " updates per particle (global steps update every particle every step; the "
                     "table's us per particle per step is per substep); particles per level of "
                     "their last step, longest first:";
        for (const auto c : occupancy)
            std::cout << " " << c;
        std::cout << "\n";
    }
    summary["outputs"] = outputs_;
    nlohmann::json diag = nlohmann::json::object();
    try { // the app's profiles and plots: a failed write still leaves summary.json
        if (result.status == "ok" && final_diagnostics) final_diagnostics(sim, diag);
    } catch (const io::WriteError& e) {
        result.exit_code = exit_io_error;
        result.status = "io_error";
        result.message = e.what();
        std::cerr << "error: " << e.what() << "\n";
    }
    summary["status"] = result.status;
    if (!result.message.empty()) summary["error"] = result.message;
    summary["diagnostics"] = diag;
    io::write_text_atomic(opt_.out + "/summary.json", summary.dump(2));
    if (!opt_.trace.empty()) write_trace(opt_.trace, sim.timers());
    if (!opt_.graph_json.empty()) io::write_text_atomic(opt_.graph_json, sim.graph().to_json());
}

template <int Dim>
RunResult Run<Dim>::execute(engine::Simulation<Dim>& sim, const Diagnostics& final_diagnostics,
                            const Diagnostics& on_output) {
    if (opt_.describe) describe(sim);
    if (!sim.scene().mhd && opt_.divb_limit != CommonOptions{}.divb_limit)
        throw std::invalid_argument("--divb-limit needs an MHD scene (this one has no magnetic "
                                    "field)");
    StabilityMonitor<Dim> monitor(opt_.divb_limit);
    cursor_ = {0, std::min(opt_.dt_out, opt_.t_end), 0};
    const bool restarting = !opt_.restart.empty();
    // Everything is read and checked before the folder is touched.
    if (restarting)
        resume(sim, monitor);
    else
        check_support(sim, opt_);
    // Continuing in the checkpoint's own folder keeps its files; another folder is a new one.
    prepare_folder(opt_, app_);
    sim.set_schedule(schedule_from(opt_));
    sim.enable_trace(!opt_.trace.empty());
    sim.track_timestep_bins(opt_.timestep_bins); // what individual steps would save
    nlohmann::json summary = {{"app", app_},
                              {"particles", sim.particles().size()},
                              {"dimension", Dim},
                              {"threads", engine::active_threads()},
                              {"schedule", opt_.schedule},
                              {"kernel", opt_.kernel},
                              {"parameters", parameters_}};
    if (restarting)
        summary["restarted_from"] = {
            {"file", opt_.restart}, {"step", sim.steps()}, {"time", sim.time()}};
    const auto t_start = clock::now();
    const std::size_t first_step = sim.steps();
    evaluations_at_start_ = sim.stats().density_evaluations;
    CheckpointCadence cadence(opt_, sim.time());
    ProgressLine progress(opt_.quiet, opt_.t_end, sim.time());

    RunResult result;
    SignalGuard signals;
    try {
        if (restarting) {
            const auto folder = std::filesystem::path(opt_.restart).parent_path();
            open_energy_csv(sim, cursor_.kept_rows, (folder / "energy.csv").string());
        } else {
            sim.initialise();
            monitor.start(sim);
            open_energy_csv(sim, 0, "");
            log_row(sim);
            output(sim, monitor, on_output);
        }
        // Stop a hair before t_end so round-off never adds a sliver step.
        const double eps = 1e-12 * opt_.t_end;
        result.status = "ok";
        while (sim.time() < opt_.t_end - eps) {
            if (pending_signal != 0) {
                result.status = "interrupted";
                break;
            }
            if (opt_.max_steps > 0 && sim.steps() >= opt_.max_steps) {
                result.status = "stopped";
                break;
            }
            sim.step(cursor_.next_output - sim.time());
            if (sim.synchronised()) log_row(sim); // diagnostics need every particle at t
            monitor.after_step(sim); // before the output: a runaway state is not written
            if (sim.time() >= cursor_.next_output - eps) {
                output(sim, monitor, on_output);
                cursor_.next_output = std::min(cursor_.next_output + opt_.dt_out, opt_.t_end);
            }
            const auto now = clock::now();
            if (cadence.due(sim.time(), eps, now)) {
                checkpoint(sim, monitor);
                cadence.written();
            }
            progress.update(sim, now);
        }
        if (pending_signal != 0 && result.status == "ok") result.status = "interrupted";
        checkpoint(sim, monitor);
        report_stop(sim, result);
    } catch (const engine::NumericalError& e) {
        result.exit_code = exit_unstable;
        result.status = "unstable";
        result.message = e.what();
        std::cerr << "error: run went unstable: " << e.what()
                  << "\n(the last good snapshot is kept: " << cursor_.snapshot_index
                  << " written)\n";
    } catch (const io::WriteError& e) { // disk full, permissions: summary.json is still tried
        result.exit_code = exit_io_error;
        result.status = "io_error";
        result.message = e.what();
        std::cerr << "error: " << e.what() << "\n(" << cursor_.snapshot_index
                  << " snapshots written)\n";
    }
    energy_.reset();
    summary["stability"] = monitor.report(sim, all_finite(sim.particles()));
    result.wall_seconds = seconds_between(t_start, clock::now());
    result.steps = sim.steps();
    write_summary(sim, std::move(summary), result, final_diagnostics, first_step);
    return result;
}

template nlohmann::json timing_table<1>(const engine::Simulation<1>&, double, int, std::size_t,
                                        bool);
template nlohmann::json timing_table<2>(const engine::Simulation<2>&, double, int, std::size_t,
                                        bool);
template nlohmann::json timing_table<3>(const engine::Simulation<3>&, double, int, std::size_t,
                                        bool);
template void write_snapshot<1>(const std::string&, const engine::Simulation<1>&,
                                const std::map<std::string, std::string>&);
template void write_snapshot<2>(const std::string&, const engine::Simulation<2>&,
                                const std::map<std::string, std::string>&);
template void write_snapshot<3>(const std::string&, const engine::Simulation<3>&,
                                const std::map<std::string, std::string>&);
template class Run<1>;
template class Run<2>;
template class Run<3>;

} // namespace apps
