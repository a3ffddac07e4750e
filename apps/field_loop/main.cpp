// sph-field-loop: field-loop advection in 2D (Gardiner & Stone 2005): the
// magnetic energy kept after two crossings, for each resistivity switch
// (docs/references.md, "Stability cases").
//
//   sph-field-loop --out out/field-loop                     # 128 x 64, t = 2, tp13
//   sph-field-loop --resistivity-switch const --alpha-b 1   # against a constant alpha_B
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/mhd_options.hpp"
#include "apps/field_loop/field_loop.hpp"

#include <cstdio>

namespace {
namespace loop = apps::field_loop;
}

int main(int argc, char** argv) {
    CLI::App app{
        "sph-field-loop: 2D field-loop advection (Gardiner & Stone 2005; docs/references.md): "
        "|B| = 1e-3 inside, exactly 0 outside, two crossings by t = 2"};
    apps::CommonOptions opt;
    opt.n = 64;
    opt.t_end = 2.0;
    opt.dt_out = 0.5;
    opt.out = "out/field-loop";
    apps::add_common_options(app, opt,
                             "particles per unit length (even): 2n x n on the square lattice");
    apps::MhdOptions mopt;
    apps::add_mhd_options(app, mopt);
    app.callback([&] {
        apps::check_mhd(app, mopt);
        if (opt.n < 16 || opt.n % 2 != 0)
            throw std::invalid_argument("--n: " + std::to_string(opt.n) +
                                        " is not allowed; use an even number, at least 16");
        apps::check_memory(2.0 * opt.n * opt.n, 2, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        auto scene = apps::adiabatic_scene<2>(opt, loop::box(), loop::gamma);
        scene.mhd = apps::mhd_config_from(mopt);
        engine::Simulation<2> sim(scene, loop::make_loop(opt.n, apps::hfact_from(opt)));
        apps::Run<2> driver(opt, "sph-field-loop", params);
        const auto result = driver.execute(
            sim,
            [&](const auto& s, nlohmann::json& diag) {
                const double e0 =
                    driver.outputs().front()["magnetic_energy"].template get<double>();
                const double e = s.diagnostics()["magnetic"];
                diag["magnetic_energy_initial"] = e0;
                diag["magnetic_energy_analytic"] = loop::magnetic_energy_exact();
                diag["magnetic_energy_kept"] = e / e0;
                diag["resistivity_switch"] = mopt.resistivity_switch;
                std::printf("field loop (%d x %d, resistivity %s): E_mag(%.3g) / E_mag(0) = "
                            "%.4f (E_mag(0) = %.4e; the analytic loop %.4e)\n",
                            2 * opt.n, opt.n, mopt.resistivity_switch.c_str(), s.time(), e / e0, e0,
                            loop::magnetic_energy_exact());
                if (!opt.no_plot)
                    apps::plot({"plot_field_loop.py", "--dir", opt.out, "--out",
                                opt.out + "/field_loop.png", "--title",
                                "Field loop, " + std::to_string(2 * opt.n) + " x " +
                                    std::to_string(opt.n) + ", " + mopt.resistivity_switch});
            },
            [](const auto& s, nlohmann::json& entry) {
                entry["magnetic_energy"] = s.diagnostics()["magnetic"];
            });
        return result.exit_code;
    });
}
