#include "apps/common/driver.hpp"

#include "apps/common/mhd_options.hpp"
#include "engine/audit.hpp"
#include "io/atomic_file.hpp"
#include "io/snapshot.hpp"

#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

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
    app.add_flag("--quiet", opt.quiet, "no progress line");
    app.add_flag("--no-plot", opt.no_plot, "skip the PNG plots");
    app.add_flag("--no-snapshots", opt.no_snapshots, "write no HDF5 snapshots");
    app.add_option("--body-force", opt.body_force,
                   "a constant external acceleration g: three numbers gx gy gz")
        ->expected(3)
        ->check(finite_number())
        ->capture_default_str();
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
    return opt.schedule == "barrier" ? engine::Schedule::barrier : engine::Schedule::graph;
}

engine::NumericsConfig numerics_from(const CommonOptions& opt) {
    engine::NumericsConfig num;
    num.kernel = physics::kernel_from_name(opt.kernel);
    num.hfact = opt.hfact;
    num.courant = opt.courant;
    num.force_factor = opt.force_factor;
    num.beta = opt.beta;
    num.block_size = opt.block_size;
    return num;
}

double hfact_from(const CommonOptions& opt) {
    return opt.hfact > 0 ? opt.hfact
                         : physics::kernel_default_hfact(physics::kernel_from_name(opt.kernel));
}

// --- timing table and trace -----------------------------------------------

template <int Dim>
nlohmann::json timing_table(const engine::Simulation<Dim>& sim, double wall, int threads,
                            bool print) {
    const auto& t = sim.timers();
    const double busy_total = t.total_busy();
    const double per = 1e6 / (static_cast<double>(sim.particles().size()) *
                              static_cast<double>(std::max<std::size_t>(sim.steps(), 1)));
    nlohmann::json stages = nlohmann::json::array();
    std::ostringstream os;
    os << "\n"
       << std::left << std::setw(14) << "stage" << std::right << std::setw(12) << "busy [s]"
       << std::setw(9) << "share" << std::setw(14) << "us/part/step\n";
    for (const auto& name : t.order()) {
        const double b = t.busy(name);
        const double share = busy_total > 0 ? b / busy_total : 0;
        // Busy seconds over the thread count: the stage's share of wall time.
        const double us = b / threads * per;
        os << std::left << std::setw(14) << name << std::right << std::fixed << std::setprecision(3)
           << std::setw(12) << b << std::setw(8) << std::setprecision(1) << 100 * share << "%"
           << std::setw(13) << std::setprecision(3) << us << "\n";
        stages.push_back(
            {{"stage", name}, {"busy_seconds", b}, {"share", share}, {"us_per_particle_step", us}});
    }
    const double idle = std::max(0.0, wall * threads - busy_total);
    os << std::left << std::setw(14) << "idle+overhead" << std::right << std::setw(12)
       << std::setprecision(3) << idle << "\n"
       << "wall " << std::setprecision(3) << wall << " s, " << sim.steps() << " steps, "
       << sim.particles().size() << " particles, " << threads
       << " threads: " << std::setprecision(3) << wall * per << " us per particle per step\n";
    if (print) std::cout << os.str();
    return {
        {"stages", stages}, {"idle_thread_seconds", idle}, {"us_per_particle_step", wall * per}};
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

// --- snapshots ------------------------------------------------------------

template <int Dim>
void write_snapshot(const std::string& path, const engine::Simulation<Dim>& sim,
                    const std::map<std::string, std::string>& parameters) {
    using engine::Field;
    const auto& p = sim.particles();
    const std::size_t n = p.size();
    io::SnapshotData snap;
    snap.dimension = Dim;
    const auto& box = sim.scene().box;
    for (int d = 0; d < Dim; ++d) {
        snap.box_size[d] = box.length(d);
        snap.periodic[d] = box.periodic[d];
    }
    snap.time = sim.time();
    snap.run_name = "spmhd";
    snap.code_version = "0.1.0";
    snap.parameters = parameters;
    snap.hydro_scheme = {{"Kernel function", physics::kernel_name(sim.scene().numerics.kernel)},
                         {"hfact", std::to_string(sim.hfact())}};
    // Every other dataset and scheme attribute comes from the effects' declarations.
    std::vector<double> coords(3 * n, 0.0);
    for (int d = 0; d < Dim; ++d) {
        const double* x = p.col(Field::position, d);
        for (std::size_t i = 0; i < n; ++i) // relative to the box corner, as SWIFT writes them
            coords[3 * i + d] = x[i] - box.lo[d];
    }
    snap.add("Coordinates", 3, std::move(coords));
    for (const auto& effect : sim.effects()) {
        for (const auto& [key, value] : effect.scheme)
            snap.hydro_scheme[key] = value;
        for (const auto& out : effect.outputs) {
            const int comps = p.components(out.field);
            const int columns = comps == 1 ? 1 : 3; // vectors are N x 3 in every dimension
            std::vector<double> values(static_cast<std::size_t>(columns) * n, 0.0);
            const double* scale = out.times == Field::count ? nullptr : p.col(out.times);
            for (int c = 0; c < comps; ++c) {
                const double* x = p.col(out.field, c);
                for (std::size_t i = 0; i < n; ++i)
                    values[static_cast<std::size_t>(columns) * i + c] =
                        scale ? scale[i] * x[i] : x[i];
            }
            snap.add(out.dataset, columns, std::move(values));
        }
    }
    snap.add_ids("ParticleIDs", p.ids());
    io::write_snapshot(path, snap);
}

// --- the run loop ---------------------------------------------------------

template <int Dim>
void Run<Dim>::log_row(const engine::Simulation<Dim>& sim) {
    const auto& table = sim.diagnostics();
    std::ostringstream os;
    os << std::setprecision(12) << sim.time() << ',' << sim.steps();
    for (const double v : table.values())
        os << ',' << v;
    for (const auto& [name, value] : columns_)
        os << ',' << value(sim);
    energy_rows_.push_back(os.str());
    header_ = "time,step";
    for (const auto& name : table.names())
        header_ += "," + name;
}

template <int Dim>
void Run<Dim>::write_energy_csv() const {
    std::string text = header_;
    for (const auto& column : columns_)
        text += "," + column.first;
    text += "\n";
    for (const auto& r : energy_rows_)
        text += r + "\n";
    io::write_text_atomic(opt_.out + "/energy.csv", text);
}

namespace {
std::string snapshot_name(const std::string& dir, int index) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "/snapshot_%04d.hdf5", index);
    return dir + buf;
}
} // namespace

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
    const int threads = engine::active_threads();
    std::filesystem::create_directories(opt_.out);
    sim.set_schedule(schedule_from(opt_));
    sim.enable_trace(!opt_.trace.empty());
    nlohmann::json summary = {{"app", app_},
                              {"particles", sim.particles().size()},
                              {"dimension", Dim},
                              {"threads", threads},
                              {"schedule", opt_.schedule},
                              {"kernel", opt_.kernel},
                              {"parameters", parameters_}};
    nlohmann::json outputs = nlohmann::json::array();
    int snap_index = 0;
    const auto t_start = clock::now();
    auto last_progress = t_start;

    auto output = [&]() {
        if (!opt_.no_snapshots)
            write_snapshot(snapshot_name(opt_.out, snap_index), sim, parameters_);
        nlohmann::json entry = {{"index", snap_index}, {"time", sim.time()}};
        if (on_output) on_output(sim, entry);
        outputs.push_back(entry);
        ++snap_index;
        write_energy_csv();
    };

    try {
        sim.initialise();
        log_row(sim);
        output();
        double next_out = std::min(opt_.dt_out, opt_.t_end);
        // Stop a hair before t_end so round-off never adds a sliver step.
        const double eps = 1e-12 * opt_.t_end;
        while (sim.time() < opt_.t_end - eps) {
            sim.step(next_out - sim.time());
            log_row(sim);
            if (sim.time() >= next_out - eps) {
                output();
                next_out = std::min(next_out + opt_.dt_out, opt_.t_end);
            }
            const auto now = clock::now();
            if (!opt_.quiet && std::chrono::duration<double>(now - last_progress).count() > 2.0) {
                last_progress = now;
                const double elapsed = std::chrono::duration<double>(now - t_start).count();
                const double eta =
                    elapsed * (opt_.t_end - sim.time()) / std::max(sim.time(), 1e-30);
                std::fprintf(stderr, "step %6zu  t = %.5g  dt = %.3e  elapsed %.1f s  ETA %.1f s\n",
                             sim.steps(), sim.time(), sim.next_dt(), elapsed, eta);
            }
        }
    } catch (const engine::NumericalError& e) {
        result.exit_code = exit_unstable;
        result.message = e.what();
        std::cerr << "error: run went unstable: " << e.what()
                  << "\n(the last good snapshot is kept: " << snap_index << " written)\n";
    }
    result.wall_seconds = std::chrono::duration<double>(clock::now() - t_start).count();
    result.steps = sim.steps();
    // The graph time is what the table splits; prologue sweeps are in it too.
    const double wall = sim.timers().wall() + sim.timers().busy("drift") / threads +
                        sim.timers().busy("neighbours") / threads;
    summary["timing"] = timing_table(sim, wall, threads, true);
    summary["wall_seconds"] = result.wall_seconds;
    summary["steps"] = sim.steps();
    summary["t_end"] = sim.time();
    summary["neighbour_rebuilds"] = sim.stats().rebuilds;
    summary["density_evaluations_per_particle_step"] =
        static_cast<double>(sim.stats().density_evaluations) /
        (static_cast<double>(sim.particles().size()) * static_cast<double>(sim.steps() + 1));
    summary["outputs"] = outputs;
    summary["status"] = result.exit_code == exit_ok ? "ok" : "unstable";
    if (!result.message.empty()) summary["error"] = result.message;
    nlohmann::json diag = nlohmann::json::object();
    if (result.exit_code == exit_ok && final_diagnostics) final_diagnostics(sim, diag);
    summary["diagnostics"] = diag;
    write_energy_csv();
    io::write_text_atomic(opt_.out + "/summary.json", summary.dump(2));
    if (!opt_.trace.empty()) write_trace(opt_.trace, sim.timers());
    if (!opt_.graph_json.empty()) io::write_text_atomic(opt_.graph_json, sim.graph().to_json());
    return result;
}

template nlohmann::json timing_table<1>(const engine::Simulation<1>&, double, int, bool);
template nlohmann::json timing_table<2>(const engine::Simulation<2>&, double, int, bool);
template nlohmann::json timing_table<3>(const engine::Simulation<3>&, double, int, bool);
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
