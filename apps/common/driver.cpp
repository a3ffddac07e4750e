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

// --- options --------------------------------------------------------------

void add_common_options(CLI::App& app, CommonOptions& opt, const std::string& n_meaning) {
    app.set_config("--config", "", "read options from a CLI11 (TOML/INI) config file");
    app.add_option("--out", opt.out, "output folder (snapshots, energy.csv, summary.json)")
        ->capture_default_str();
    app.add_option("--threads", opt.threads, "worker threads (0: all cores)")
        ->check(int_range(0, 4096))
        ->capture_default_str();
    app.add_option("--t-end", opt.t_end, "end time")
        ->check(finite_range(0, no_limit, open_low))
        ->capture_default_str();
    app.add_option("--dt-out", opt.dt_out, "time between snapshots")
        ->check(finite_range(0, no_limit, open_low))
        ->capture_default_str();
    app.add_option("--max-snapshots", opt.max_snapshots,
                   "refuse a --dt-out that would write more snapshots than this")
        ->check(int_range(1, 1000000000))
        ->capture_default_str();
    app.add_option("--kernel", opt.kernel, "smoothing kernel")
        ->check(CLI::IsMember(
            {"cubic", "quartic", "quintic", "wendland-c2", "wendland-c4", "wendland-c6"}))
        ->capture_default_str();
    app.add_option("--schedule", opt.schedule,
                   "graph: per-block task graph; barrier: parallel_for sweeps per stage")
        ->check(CLI::IsMember({"graph", "barrier"}))
        ->capture_default_str();
    app.add_option("--trace", opt.trace, "write the task execution as Chrome trace JSON");
    app.add_option("--graph-json", opt.graph_json,
                   "write the step graph (stages, their fields, nodes and edges) as JSON");
    app.add_option("--n", opt.n, "resolution: " + n_meaning)
        ->check(int_range(1, 1000000000))
        ->capture_default_str();
    // Above hfact ~ 3 the neighbour count (~ (2 R hfact)^d, R the kernel's
    // radius) runs into the hundreds in 2D and the thousands in 3D, and h
    // outgrows the tubes' comparison windows: no use for any of these problems.
    app.add_option("--hfact", opt.hfact,
                   "h = hfact (m/rho)^(1/d), in [0, 3]; 0: the kernel's default (1.2 cubic, "
                   "1.0 quintic); above 3 the neighbour count explodes")
        ->check(finite_range(0, 3, closed,
                             " (0: the kernel's default; above 3 a particle has hundreds of "
                             "neighbours in 2D, thousands in 3D)"))
        ->capture_default_str();
    add_bounded(app, "--courant", opt.courant, "Courant factor C_cour", 1e-6, 1.0);
    add_bounded(app, "--force-factor", opt.force_factor, "force timestep factor C_force", 1e-6,
                1.0);
    app.add_option("--viscosity-switch", opt.viscosity_switch,
                   "artificial viscosity: const (alpha = --alpha), mm97 (Morris & Monaghan 1997), "
                   "cd10 (Cullen & Dehnen 2010), tp (-h div v / c_s, the seed's gradient form)")
        ->check(CLI::IsMember({"const", "mm97", "cd10", "tp"}))
        ->capture_default_str();
    add_bounded(app, "--alpha", opt.alpha, "alpha of the constant viscosity switch", 0.0, 10.0);
    add_bounded(app, "--alpha-min", opt.alpha_min,
                "lower clip of the evolved viscosity switches (-1: the switch's default, "
                "0.1 for mm97 and 0 for cd10 and tp)",
                -1.0, 10.0);
    add_bounded(app, "--alpha-max", opt.alpha_max, "upper clip of the evolved viscosity switches",
                0.0, 10.0);
    add_bounded(app, "--decay-sigma", opt.decay_sigma,
                "decay constant of the evolved switches: tau = h / (sigma v_sig)", 1e-6, 10.0);
    add_bounded(app, "--beta", opt.beta, "artificial viscosity beta", 0.0, 10.0);
    app.add_option("--conductivity-switch", opt.conductivity_switch,
                   "artificial conductivity: const (alpha_u = --alpha-u), price08 (Price 2008, "
                   "Laplacian of u), tp (h |grad u| / |u|, the seed's gradient form)")
        ->check(CLI::IsMember({"const", "price08", "tp"}))
        ->capture_default_str();
    add_bounded(app, "--alpha-u", opt.alpha_u,
                "alpha_u of the constant conductivity switch (0: no conduction)", 0.0, 10.0);
    add_bounded(app, "--alpha-u-min", opt.alpha_u_min,
                "lower clip of the evolved conduction switches", 0.0, 10.0);
    add_bounded(app, "--alpha-u-max", opt.alpha_u_max,
                "upper clip of the evolved conduction switches", 0.0, 10.0);
    app.add_option("--block-size", opt.block_size,
                   "particles per graph block (0: chosen from N, independent of threads)")
        ->check(int_range(0, 1000000000))
        ->capture_default_str();
    add_bounded(app, "--skin", opt.skin,
                "neighbour skin: lists hold every b within R h (1 + skin); a larger skin "
                "rebuilds less often and costs only the density solve more",
                0.0, 2.0);
    app.add_flag("--quiet", opt.quiet, "no progress line");
    app.add_flag("--no-plot", opt.no_plot, "skip the PNG plots");
    app.add_flag("--no-snapshots", opt.no_snapshots, "write no HDF5 snapshots");
    app.add_option("--body-force", opt.body_force,
                   "a constant external acceleration g: three numbers gx gy gz")
        ->expected(3)
        ->check(finite_number())
        ->capture_default_str();
    app.add_option("--restart", opt.restart,
                   "continue the run recorded in this checkpoint (OUT/checkpoint.hdf5), in the "
                   "folder that holds it unless --out says otherwise; its configuration is used, "
                   "and only run controls may change: --out, --threads, --schedule, --t-end, "
                   "--dt-out, --max-snapshots, --max-steps, --checkpoint-every, --checkpoint-dt, "
                   "--divb-limit, --quiet, --no-plot, --no-snapshots, --trace, --graph-json. The "
                   "steps are bitwise those of the run never stopped, whatever --threads and "
                   "--schedule, unless --dt-out or --t-end changes: steps end on output times, so "
                   "other output times change the steps after the restart");
    app.add_option("--checkpoint-every", opt.checkpoint_every,
                   "wall-clock minutes between checkpoints (0: only at the end and on SIGINT, "
                   "SIGTERM or SIGHUP)")
        ->check(CLI::Range(0.0, 1e6))
        ->capture_default_str();
    app.add_option("--checkpoint-dt", opt.checkpoint_dt,
                   "simulated time between checkpoints (0: off)")
        ->check(CLI::Range(0.0, 1e300))
        ->capture_default_str();
    app.add_option("--max-steps", opt.max_steps,
                   "stop after this many steps in all (restarts included), with a checkpoint; 0: "
                   "no limit")
        ->capture_default_str();
    app.add_option("--divb-limit", opt.divb_limit,
                   "MHD scenes: stop the run (exit 3, last good snapshot kept) when the "
                   "|B|^2-weighted mean h|div B|/|B| exceeds this; 0: never")
        ->check(finite_range(0.0, 1e300))
        ->capture_default_str();
    app.add_flag("--overwrite", opt.overwrite,
                 "replace the files of another run already in --out (they are removed first)");
    app.add_flag("--describe", opt.describe,
                 "print the stages this scene runs with every effect's declared reads and writes, "
                 "and any dead work (a field written and never read); then exit (1 if dead work)");
}

namespace {
physics::SwitchLimits limits_from(const std::string& flag, double lo, double hi, double sigma) {
    if (lo > hi)
        throw std::invalid_argument("--" + flag + "-min (" + short_number(lo) +
                                    ") must not exceed --" + flag + "-max (" + short_number(hi) +
                                    ")");
    return {lo, hi, sigma};
}
} // namespace

engine::ViscositySwitch viscosity_from(const CommonOptions& opt) {
    const std::string& s = opt.viscosity_switch;
    if (s == "const") return engine::ViscosityConst{opt.alpha};
    const double lo = opt.alpha_min >= 0 ? opt.alpha_min : s == "mm97" ? 0.1 : 0.0;
    const auto lim = limits_from("alpha", lo, opt.alpha_max, opt.decay_sigma);
    if (s == "mm97") return engine::ViscosityMM97{lim};
    if (s == "cd10") return engine::ViscosityCD10{lim};
    if (s == "tp") return engine::ViscosityGradient{lim};
    throw std::invalid_argument("--viscosity-switch: unknown switch '" + s +
                                "' (allowed: const, mm97, cd10, tp)");
}

std::optional<engine::ConductivitySwitch> conductivity_from(const CommonOptions& opt) {
    const std::string& s = opt.conductivity_switch;
    if (s == "const") {
        if (opt.alpha_u > 0) return engine::ConductivityConst{opt.alpha_u};
        return std::nullopt;
    }
    const auto lim = limits_from("alpha-u", opt.alpha_u_min, opt.alpha_u_max, opt.decay_sigma);
    if (s == "price08") return engine::ConductivityPrice08{lim};
    if (s == "tp") return engine::ConductivityGradient{lim};
    throw std::invalid_argument("--conductivity-switch: unknown switch '" + s +
                                "' (allowed: const, price08, tp)");
}

engine::Schedule schedule_from(const CommonOptions& opt) {
    return engine::schedule_named(opt.schedule);
}

engine::NumericsConfig numerics_from(const CommonOptions& opt) {
    engine::NumericsConfig num;
    num.kernel = physics::kernel_from_name(opt.kernel);
    num.hfact = opt.hfact;
    num.courant = opt.courant;
    num.force_factor = opt.force_factor;
    num.beta = opt.beta;
    num.block_size = opt.block_size;
    num.skin = opt.skin;
    return num;
}

double hfact_from(const CommonOptions& opt) {
    return numerics_from(opt).resolved_hfact();
}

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

template <int Dim>
RunResult Run<Dim>::execute(engine::Simulation<Dim>& sim, const Diagnostics& final_diagnostics,
                            const Diagnostics& on_output) {
    using clock = std::chrono::steady_clock;
    RunResult result;
    if (opt_.describe) {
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
    if (!sim.scene().mhd && opt_.divb_limit != CommonOptions{}.divb_limit)
        throw std::invalid_argument("--divb-limit needs an MHD scene (this one has no magnetic "
                                    "field)");
    const int threads = engine::active_threads();
    StabilityMonitor<Dim> monitor(opt_.divb_limit);
    int snap_index = 0;
    double next_out = std::min(opt_.dt_out, opt_.t_end);
    std::uint64_t keep_rows = 0;
    const bool restarting = !opt_.restart.empty();
    if (restarting) { // everything is read and checked before the folder is touched
        const Checkpoint cp = read_checkpoint(opt_.restart);
        if (cp.run.app != app_)
            throw std::invalid_argument("--restart: " + opt_.restart + " is a checkpoint of " +
                                        cp.run.app + ", not of " + app_);
        sim.restore_state(cp.engine);
        monitor.restore(cp.run.stability, sim);
        snap_index = cp.run.snapshot_index;
        next_out = cp.run.next_output;
        keep_rows = cp.run.energy_rows;
        outputs_ = nlohmann::json::parse(cp.run.outputs);
        column_times_ = cp.run.column_times;
        for (auto& c : columns_)
            for (const auto& [name, values] : cp.run.columns)
                if (name == c.name) c.values = values;
        // A run extended past its old t_end: its last output time is behind it.
        while (next_out <= sim.time() && next_out < opt_.t_end)
            next_out = std::min(next_out + opt_.dt_out, opt_.t_end);
    }
    const std::filesystem::path checkpoint_in =
        restarting ? std::filesystem::path(opt_.restart).parent_path() : "";
    if (!restarting) check_support(sim, opt_); // bad input, refused before the folder is touched
    // Continuing in the checkpoint's own folder keeps its files; another folder is a new one.
    prepare_folder(opt_, app_);
    sim.set_schedule(schedule_from(opt_));
    sim.enable_trace(!opt_.trace.empty());
    nlohmann::json summary = {{"app", app_},
                              {"particles", sim.particles().size()},
                              {"dimension", Dim},
                              {"threads", threads},
                              {"schedule", opt_.schedule},
                              {"kernel", opt_.kernel},
                              {"parameters", parameters_}};
    if (restarting)
        summary["restarted_from"] = {
            {"file", opt_.restart}, {"step", sim.steps()}, {"time", sim.time()}};
    const auto t_start = clock::now();
    const std::size_t first_step = sim.steps();
    const double leg_start_time = sim.time(); // a restarted leg's ETA counts from here
    auto last_progress = t_start;
    auto last_checkpoint = t_start;
    double checkpoint_wait = checkpoint_wait_seconds(opt_.checkpoint_every, true);
    const std::string checkpoint_path = opt_.out + "/checkpoint.hdf5";
    const double dt_cp = opt_.checkpoint_dt;
    double next_checkpoint_time =
        dt_cp > 0 ? (std::floor(sim.time() / dt_cp + 1e-9) + 1) * dt_cp : 0;

    auto output = [&]() {
        if (!opt_.no_snapshots)
            write_snapshot(snapshot_name(opt_.out, snap_index), sim, parameters_);
        monitor.sample_separation(sim);
        nlohmann::json entry = {{"index", snap_index}, {"time", sim.time()}};
        if (on_output) on_output(sim, entry);
        outputs_.push_back(entry);
        ++snap_index;
    };
    auto checkpoint = [&]() {
        if (opt_.no_snapshots) return;
        RunState state;
        state.app = app_;
        state.config = opt_.config_text;
        state.snapshot_index = snap_index;
        state.next_output = next_out;
        state.energy_rows = energy_rows_;
        state.outputs = outputs_.dump();
        state.column_times = column_times_;
        for (const auto& c : columns_)
            state.columns.emplace_back(c.name, c.values);
        state.stability = monitor.save();
        write_checkpoint(checkpoint_path, sim, parameters_, state);
        last_checkpoint = clock::now();
        checkpoint_wait = checkpoint_wait_seconds(opt_.checkpoint_every, false);
    };

    SignalGuard signals;
    try {
        if (restarting) {
            open_energy_csv(sim, keep_rows, (checkpoint_in / "energy.csv").string());
        } else {
            sim.initialise();
            monitor.start(sim);
            open_energy_csv(sim, 0, "");
            log_row(sim);
            output();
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
            sim.step(next_out - sim.time());
            log_row(sim);
            monitor.after_step(sim); // before the output: a runaway state is not written
            if (sim.time() >= next_out - eps) {
                output();
                next_out = std::min(next_out + opt_.dt_out, opt_.t_end);
            }
            const auto now = clock::now();
            const bool wall_due =
                std::chrono::duration<double>(now - last_checkpoint).count() >= checkpoint_wait;
            const bool time_due = dt_cp > 0 && sim.time() >= next_checkpoint_time - eps;
            if (time_due)
                while (next_checkpoint_time <= sim.time() + eps)
                    next_checkpoint_time += dt_cp;
            if (wall_due || time_due) checkpoint();
            if (!opt_.quiet && std::chrono::duration<double>(now - last_progress).count() > 2.0) {
                last_progress = now;
                const double elapsed = std::chrono::duration<double>(now - t_start).count();
                const double eta = elapsed * (opt_.t_end - sim.time()) /
                                   std::max(sim.time() - leg_start_time, 1e-30);
                std::fprintf(stderr, "step %6zu  t = %.5g  dt = %.3e  elapsed %.1f s  ETA %.1f s\n",
                             sim.steps(), sim.time(), sim.next_dt(), elapsed, eta);
            }
        }
        if (pending_signal != 0 && result.status == "ok") result.status = "interrupted";
        checkpoint();
        const std::string how_to_continue = opt_.no_snapshots
                                                ? " (no checkpoint was written: --no-snapshots)"
                                                : "; continue with --restart " + checkpoint_path;
        if (result.status == "interrupted") {
            result.exit_code = 128 + pending_signal;
            result.message = std::string("interrupted by ") + signal_name(pending_signal);
            std::cerr << "\n"
                      << app_ << ": " << result.message << " at step " << sim.steps()
                      << ", t = " << sim.time() << how_to_continue << "\n";
        } else if (result.status == "stopped") {
            result.message = "stopped after --max-steps " + std::to_string(opt_.max_steps);
            std::cerr << app_ << ": " << result.message << " at t = " << sim.time()
                      << how_to_continue
                      << (opt_.no_snapshots ? "" : " (with --max-steps 0 to run on to t_end)")
                      << "\n";
        }
    } catch (const engine::NumericalError& e) {
        result.exit_code = exit_unstable;
        result.status = "unstable";
        result.message = e.what();
        std::cerr << "error: run went unstable: " << e.what()
                  << "\n(the last good snapshot is kept: " << snap_index << " written)\n";
    } catch (const io::WriteError& e) { // disk full, permissions: summary.json is still tried
        result.exit_code = exit_io_error;
        result.status = "io_error";
        result.message = e.what();
        std::cerr << "error: " << e.what() << "\n(" << snap_index << " snapshots written)\n";
    }
    energy_.reset();
    summary["stability"] = monitor.report(sim, all_finite(sim.particles()));
    result.wall_seconds = std::chrono::duration<double>(clock::now() - t_start).count();
    result.steps = sim.steps();
    // The graph time is what the table splits; prologue sweeps are in it too.
    const double wall = sim.timers().wall() + sim.timers().total_phase_wall();
    summary["timing"] = timing_table(sim, wall, threads, sim.steps() - first_step, true);
    summary["wall_seconds"] = result.wall_seconds;
    summary["steps"] = sim.steps();
    summary["t_end"] = sim.time();
    summary["neighbour_rebuilds"] = sim.stats().rebuilds;
    summary["graph_builds"] = sim.stats().graph_builds;
    {
        const auto& st = sim.stats();
        summary["neighbour_rebuild_phases_seconds"] = {{"sort", st.sort},   {"permute", st.permute},
                                                       {"tree", st.tree},   {"query", st.query},
                                                       {"halos", st.halos}, {"graph", st.graph}};
    }
    summary["density_evaluations_per_particle_step"] =
        static_cast<double>(sim.stats().density_evaluations) /
        (static_cast<double>(sim.particles().size()) * static_cast<double>(sim.steps() + 1));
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
