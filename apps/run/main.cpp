// sph-run: any problem, from an initial-conditions file in the snapshot layout
// (apps/run/initial_conditions.hpp); a snapshot of any app is a valid input.
//
//   sph-run --ics ics.hdf5 --t-end 0.2 --gamma 1.4 --out out/mine
//   sph-run --ics out/orszag-tang/snapshot_0000.hdf5 --mhd --t-end 0.1
//   sph-run --ics ics.hdf5 --eos isothermal --sound-speed 1
//
// The box, its periodicity and the dimension come from the file; the scene
// (EOS, switches, kernel, MHD) from the flags. MHD is on only with --mhd: a
// file's MagneticFluxDensities is ignored without it (with a note), and the
// MHD flags are refused without it. The run starts at t = 0 whatever the
// file's Header/Time: it is a new run, not a restart (switch values, psi and
// the like start afresh).
#include "apps/common/app_main.hpp"
#include "apps/common/dissipation_options.hpp"
#include "apps/common/mhd_options.hpp"
#include "apps/run/initial_conditions.hpp"

#include <cstdio>
#include <iostream>
#include <stdexcept>

namespace {

struct RunSettings {
    std::string ics;
    std::string eos = "adiabatic";
    double gamma = 5.0 / 3.0;
    double sound_speed = 1.0;
    std::string periodic = "file"; // file | on | off
    bool mhd = false;
};

bool same(const apps::MhdOptions& a, const apps::MhdOptions& b) {
    return a.resistivity_switch == b.resistivity_switch && a.alpha_b == b.alpha_b &&
           a.alpha_b_min == b.alpha_b_min && a.alpha_b_max == b.alpha_b_max &&
           a.resistive_signal == b.resistive_signal && a.no_cleaning == b.no_cleaning &&
           a.sigma == b.sigma && a.clean_factor == b.clean_factor &&
           a.clean_subcycles == b.clean_subcycles &&
           a.no_tensile_correction == b.no_tensile_correction;
}

// Flags that mean nothing for the chosen scene are refused rather than
// ignored. They are compared with their defaults, not counted, so that the
// config.toml a run writes (every option, defaults included) runs again.
void check_flags(const RunSettings& s, const apps::CommonOptions& opt,
                 const apps::MhdOptions& mopt) {
    const RunSettings defaults;
    const apps::CommonOptions common;
    if (!s.mhd && !same(mopt, apps::MhdOptions{}))
        throw std::invalid_argument("the MHD flags (--resistivity-switch, --alpha-b*, "
                                    "--resistive-signal, --no-cleaning, --sigma, --clean-factor, "
                                    "--clean-subcycles, "
                                    "--no-tensile-correction) need --mhd");
    if (s.eos == "adiabatic") {
        if (s.sound_speed != defaults.sound_speed)
            throw std::invalid_argument("--sound-speed needs --eos isothermal (an adiabatic gas "
                                        "takes its sound speed from u and --gamma)");
    } else {
        if (s.gamma != defaults.gamma) throw std::invalid_argument("--gamma needs --eos adiabatic");
        if (opt.conductivity_switch != common.conductivity_switch ||
            (opt.alpha_u != common.alpha_u && opt.alpha_u != 0))
            throw std::invalid_argument("--conductivity-switch / --alpha-u: artificial "
                                        "conductivity needs --eos adiabatic");
    }
}

template <int Dim>
int run(const apps::CommonOptions& opt, const apps::MhdOptions& mopt,
        const apps::DissipationOptions& dopt, const RunSettings& s,
        const apps::run::IcsHeader& header, const apps::run::IcsRequest& request,
        const apps::Parameters& params) {
    const double hfact = apps::hfact_from(opt);
    auto ics = apps::run::read_initial_conditions<Dim>(header, request, hfact);
    auto scene = apps::adiabatic_scene<Dim>(opt, ics.box, s.gamma);
    if (s.eos == "isothermal") {
        scene.eos = engine::Isothermal{s.sound_speed};
        scene.conductivity.reset(); // no u to conduct
    }
    if (s.mhd) scene.mhd = apps::mhd_config_from(mopt);
    apps::apply_dissipation(scene, dopt);
    const bool guessed = !ics.smoothing_lengths_from_file;
    engine::Simulation<Dim> sim(scene, std::move(ics.particles));

    apps::Run<Dim> driver(opt, "sph-run", params);
    const auto result = driver.execute(sim, [&](const auto& sm, nlohmann::json& diag) {
        diag["ics"] = s.ics;
        diag["smoothing_lengths"] = guessed ? "guessed" : "file";
        diag["mhd"] = s.mhd;
        diag["eos"] = s.eos;
        const auto& g = sm.diagnostics();
        std::printf("sph-run: %s, %dD, %zu particles, t = %.4g: E_kin %.6g, E_total %.6g\n",
                    s.ics.c_str(), Dim, sm.particles().size(), sm.time(), g["kinetic"], g["total"]);
    });
    return result.exit_code;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph-run: run initial conditions from an HDF5 file in the snapshot layout "
                 "(README.md, 'Your own initial conditions: sph-run')"};
    apps::CommonOptions opt;
    // Individual steps: a scene read from a file may spread its steps widely.
    opt.timesteps = "individual";
    opt.t_end = 0.1;
    opt.dt_out = 0.05;
    opt.out = "out/run";
    apps::add_common_options(app, opt, "unused");
    app.remove_option(app.get_option("--n")); // the file says how many particles
    RunSettings s;
    app.add_option("--ics", s.ics,
                   "initial conditions: HDF5 in the snapshot layout (PartType0/Coordinates, "
                   "Velocities, Masses, optional SmoothingLengths, InternalEnergies, "
                   "MagneticFluxDensities; Header BoxSize, Dimension)")
        ->required();
    app.add_option("--eos", s.eos, "equation of state")
        ->check(CLI::IsMember({"adiabatic", "isothermal"}))
        ->capture_default_str();
    app.add_option("--gamma", s.gamma, "adiabatic index (--eos adiabatic)")
        ->check(apps::finite_range(1, apps::no_limit, apps::open_low))
        ->capture_default_str();
    app.add_option("--sound-speed", s.sound_speed, "sound speed (--eos isothermal)")
        ->check(apps::finite_range(0, apps::no_limit, apps::open_low))
        ->capture_default_str();
    app.add_option("--periodic", s.periodic,
                   "periodicity: file (RuntimePars/PeriodicBoundariesOn), on or off (every axis)")
        ->check(CLI::IsMember({"file", "on", "off"}))
        ->capture_default_str();
    app.add_flag("--mhd", s.mhd,
                 "magnetised run: reads PartType0/MagneticFluxDensities; the MHD flags apply");
    apps::MhdOptions mopt;
    apps::add_mhd_options(app, mopt);
    apps::DissipationOptions dopt;
    apps::add_dissipation_options(app, dopt);
    // With the parse: the flags are checked before the output folder is, and
    // the --ics file is never removed or replaced by this run.
    app.callback([&] {
        check_flags(s, opt, mopt);
        apps::check_dissipation(app, s.mhd);
        opt.inputs.push_back(s.ics);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        apps::run::IcsRequest request;
        request.adiabatic = s.eos == "adiabatic";
        request.mhd = s.mhd;
        request.kernel = physics::kernel_from_name(opt.kernel);
        if (s.periodic != "file") request.periodic = s.periodic == "on";
        const auto header = apps::run::read_ics_header(s.ics, request);
        if (header.has_magnetic_field && !s.mhd)
            std::cerr << "note: " << s.ics
                      << " has PartType0/MagneticFluxDensities; without --mhd it is ignored and "
                         "the run is hydrodynamic\n";
        switch (header.dimension) {
        case 1:
            return run<1>(opt, mopt, dopt, s, header, request, params);
        case 2:
            return run<2>(opt, mopt, dopt, s, header, request, params);
        default:
            return run<3>(opt, mopt, dopt, s, header, request, params);
        }
    });
}
