// The flags every app shares (apps/common/options.hpp) and the scene parts
// they configure: numerics and the viscosity and conductivity switches.
#include "apps/common/options.hpp"

#include "apps/common/mhd_options.hpp"

#include <stdexcept>
#include <string>

namespace apps {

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
    app.add_option("--timesteps", opt.timesteps,
                   "global: every particle takes the shortest particle's step; individual: each "
                   "particle takes the longest power-of-two step its limits allow (within a "
                   "factor 4 of its neighbours'), and a substep updates only the particles whose "
                   "step ends there (not with cleaning subcycles). May change on --restart where "
                   "every particle is at the same time")
        ->check(CLI::IsMember({"global", "individual"}))
        ->capture_default_str();
    app.add_option("--timestep-levels", opt.timestep_levels,
                   "with --timesteps individual: at most this many levels of steps, each half "
                   "the one above (1: every particle takes the shortest step, as with global "
                   "steps)")
        ->check(int_range(1, 31))
        ->capture_default_str();
    app.add_flag("--timestep-bins", opt.timestep_bins,
                 "sort the particles into power-of-two timestep bins after every step and report "
                 "how many fewer particle updates individual timesteps would take (the run "
                 "still steps globally; costs 1 to 10 % of a step, shown in the timing table)");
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
                   "--divb-limit, --quiet, --no-plot, --no-snapshots, --timestep-bins, --trace, "
                   "--graph-json, and --timesteps and --timestep-levels where every particle is "
                   "at the same time. The "
                   "steps are bitwise those of the run never stopped, whatever --threads and "
                   "--schedule, unless --dt-out, --t-end or the timesteps change: steps end on "
                   "output times, so other output times change the steps after the restart");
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
    num.individual_timesteps = opt.timesteps == "individual";
    num.timestep_levels = opt.timestep_levels;
    return num;
}

double hfact_from(const CommonOptions& opt) {
    return numerics_from(opt).resolved_hfact();
}

} // namespace apps
