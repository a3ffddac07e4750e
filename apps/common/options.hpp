// Flags every app shares, parsed with CLI11 (config files included).
//
//   CLI::App app{"Sod shock tube"};
//   apps::CommonOptions opt;
//   opt.n = 800; opt.t_end = 0.2;                  // app defaults
//   apps::add_common_options(app, opt, "particles per unit length in the left state");
//   CLI11_PARSE(app, argc, argv);
#pragma once

#include "apps/common/validators.hpp"
#include "engine/scene.hpp"
#include "engine/step_graph.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace apps {

struct CommonOptions {
    std::string out = "out";
    int threads = 0; // 0: all cores
    double t_end = 1.0;
    double dt_out = 0.1;
    std::string kernel = "cubic";
    std::string schedule = "graph";
    std::string trace;
    std::string graph_json; // nodes and edges of the step graph, for debugging
    int n = 64;
    double hfact = 0; // 0: the kernel's default
    double courant = 0.3;
    double force_factor = 0.25;
    std::string viscosity_switch = "const"; // const | mm97 | cd10 | tp
    double alpha = 1.0;                     // the constant switch's alpha
    double alpha_min = -1;                  // < 0: the switch's default (mm97 0.1, others 0)
    double alpha_max = 1.0;
    double decay_sigma = 0.1; // tau = h / (decay_sigma v_sig)
    double beta = 2.0;
    std::string conductivity_switch = "const"; // const | price08 | tp
    double alpha_u = 1.0;                      // the constant switch's alpha_u; 0 turns it off
    double alpha_u_min = 0.0, alpha_u_max = 1.0;
    std::size_t block_size = 0;
    double skin = 0.3; // neighbour search radius R h (1 + skin)
    bool quiet = false;
    bool no_plot = false;
    bool no_snapshots = false;
    bool timestep_bins = false;              // report what individual timesteps would save
    std::string timesteps = "global";        // global | individual (apps set their own default)
    int timestep_levels = 31;                // at most this many power-of-two levels of steps
    bool describe = false;                   // print the stages and declared fields, then exit
    std::vector<double> body_force{0, 0, 0}; // gx gy gz: a constant external acceleration
    int max_snapshots = 1000;                // refuse a --dt-out that writes more
    double divb_limit = 1.0; // MHD: stop when the |B|^2-weighted h|div B|/|B| exceeds it
    // Runs that lose nothing (checkpoints, restarts, output folders).
    std::string restart;          // a checkpoint to continue from
    double checkpoint_every = 30; // wall minutes between checkpoints; 0: only at the end
    double checkpoint_dt = 0;     // simulated time between checkpoints; 0: off
    std::size_t max_steps = 0;    // stop (with a checkpoint) after this many steps; 0: no limit
    bool overwrite = false;       // replace another run's files in --out
    // Not flags: the files this run reads (--config, --restart, an app's own
    // such as sph-run's --ics), which it never removes or replaces; app_main
    // adds the common ones, an app its own (in its parse callback).
    std::vector<std::string> inputs;
    std::string config_text; // not a flag: the resolved config.toml (set by app_main)
};

void add_common_options(CLI::App& app, CommonOptions& opt, const std::string& n_meaning);

// A numeric flag limited to finite values in [lo, hi] (NaN and Inf refused),
// with its default shown in --help and config.toml.
template <class T>
CLI::Option* add_bounded(CLI::App& app, const std::string& flag, T& value, const std::string& help,
                         double lo, double hi) {
    return app.add_option(flag, value, help)->check(finite_range(lo, hi))->capture_default_str();
}

engine::Schedule schedule_from(const CommonOptions& opt);
engine::NumericsConfig numerics_from(const CommonOptions& opt);
// --hfact, or the kernel's default when it is 0.
double hfact_from(const CommonOptions& opt);

// --viscosity-switch and its parameters; throws std::invalid_argument naming
// the flag when min > max.
engine::ViscositySwitch viscosity_from(const CommonOptions& opt);
// --conductivity-switch; empty for the constant switch with --alpha-u 0.
std::optional<engine::ConductivitySwitch> conductivity_from(const CommonOptions& opt);
// Short names for snapshots and summaries ("mm97", "price08", ...).
using physics::switch_name;

// What every app's scene takes from the common flags: the box, an adiabatic
// gas, the numerics, the viscosity switch and (unless off) the conductivity switch.
template <int Dim>
engine::Scene<Dim> adiabatic_scene(const CommonOptions& opt, const engine::Box<Dim>& box,
                                   double gamma) {
    engine::Scene<Dim> scene;
    scene.box = box;
    scene.eos = engine::Adiabatic{gamma};
    scene.numerics = numerics_from(opt);
    scene.viscosity = viscosity_from(opt);
    scene.conductivity = conductivity_from(opt);
    if (opt.body_force != std::vector<double>{0, 0, 0})
        scene.body_force =
            engine::BodyForce{{opt.body_force[0], opt.body_force[1], opt.body_force[2]}};
    return scene;
}

} // namespace apps
