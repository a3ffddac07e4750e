// sph-orszag-tang: the 2D Orszag-Tang vortex, the project's demo.
//
//   sph-orszag-tang --n 128 --resistivity-switch tp13 --out out/orszag-tang
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/dissipation_options.hpp"
#include "apps/common/mhd_options.hpp"
#include "apps/orszag_tang/orszag_tang.hpp"
#include "engine/separation.hpp"

#include <cstdio>

int main(int argc, char** argv) {
    CLI::App app{"sph-orszag-tang: 2D Orszag-Tang vortex (docs/references.md), t = 1"};
    apps::CommonOptions opt;
    opt.n = 128;
    opt.t_end = 1.0;
    opt.dt_out = 0.05;
    opt.out = "out/orszag-tang";
    apps::add_common_options(app, opt, "particles across the unit box (n x n on a square lattice)");
    apps::MhdOptions mopt;
    // c_h = 3 v_fast: at 128^2 with tp13 the peak mean h|div B|/|B| falls from
    // 1.19e-2 (f = 1) to 5.9e-3, for twice the steps, 1.5x the wall time and
    // E_mag(0.5) within 0.2 % (docs/results/orszag_tang.md).
    mopt.clean_factor = 3.0;
    apps::add_mhd_options(app, mopt);
    apps::DissipationOptions dopt;
    apps::add_dissipation_options(app, dopt);
    double beta = apps::orszag_tang::standard_plasma_beta;
    app.add_option("--plasma-beta", beta,
                   "2 P0 / B0^2: 10/3 is the standard vortex; other values scale the field "
                   "(below 1 the field dominates, where the tensile instability can appear)")
        ->check(apps::finite_range(1e-12, 1e12));
    // 10/3 in full, so that config.toml replays the standard field bit for bit.
    apps::record_default(app, "--plasma-beta", beta);
    bool pair_series = false;
    app.add_flag("--pair-series", pair_series,
                 "write the share of particles closer than half a local spacing at every row "
                 "of energy.csv (about 4 % of the step time at 64^2)");
    app.callback([&] {
        apps::check_mhd(app, mopt);
        apps::check_memory(static_cast<double>(opt.n) * opt.n, 2, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        auto scene =
            apps::adiabatic_scene<2>(opt, apps::orszag_tang::box(), apps::orszag_tang::gamma);
        scene.mhd = apps::mhd_config_from(mopt);
        apps::apply_dissipation(scene, dopt);
        const double hfact = apps::hfact_from(opt);
        engine::Simulation<2> sim(scene, apps::orszag_tang::make_vortex(opt.n, hfact, beta));
        apps::Run<2> driver(opt, "sph-orszag-tang", params);
        // The share paired at every row: the stability map tells a clump that
        // persists (the tensile instability) from a pair that passes.
        if (pair_series)
            driver.add_column("paired_fraction", [](const engine::Simulation<2>& s) {
                return engine::paired_fraction(s, 0.5);
            });
        const auto result = driver.execute(
            sim,
            [&](const auto& s, nlohmann::json& diag) {
                const auto e0 = apps::orszag_tang::analytic_initial_energies(beta);
                diag["initial_energies_analytic"] = {
                    {"kinetic", e0.kinetic}, {"magnetic", e0.magnetic}, {"thermal", e0.thermal}};
                nlohmann::json emag = nlohmann::json::array();
                for (const auto& entry : driver.outputs()) // restarts included
                    emag.push_back({entry["time"], entry["magnetic_energy"]});
                diag["magnetic_energy"] = emag;
                diag["resistivity_switch"] = mopt.resistivity_switch;
                diag["plasma_beta"] = beta;
                std::printf("Orszag-Tang (%s): E_mag at t = %.3g is %.5f\n",
                            mopt.resistivity_switch.c_str(), s.time(), s.diagnostics()["magnetic"]);
                if (!opt.no_plot)
                    apps::plot({"plot_orszag_tang.py", "--dir", opt.out, "--title",
                                "Orszag-Tang, " + std::to_string(opt.n) + "^2, " +
                                    mopt.resistivity_switch + apps::dissipation_title(dopt)});
            },
            [&](const auto& s, nlohmann::json& entry) {
                const auto& g = s.diagnostics();
                entry["magnetic_energy"] = g["magnetic"];
                entry["kinetic_energy"] = g["kinetic"];
                entry["thermal_energy"] = g["thermal"];
                entry["divb_error_mean"] = g["divb_error_mean"];
            });
        return result.exit_code;
    });
}
