// sph-gresho: the Gresho-Chan vortex in 2D, L1 of v_phi against the
// stationary profile (docs/references.md, "Stability cases"); compare the
// viscosity switches with --viscosity-switch.
//
//   sph-gresho --out out/gresho                      # 64^2, t = 1
//   sph-gresho --n 128 --viscosity-switch cd10       # the larger variant
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/gresho/gresho.hpp"

#include <cstdio>

namespace {
namespace gresho = apps::gresho;
}

int main(int argc, char** argv) {
    CLI::App app{"sph-gresho: 2D Gresho-Chan vortex, L1 of v_phi against the stationary profile "
                 "(docs/references.md)"};
    apps::CommonOptions opt;
    opt.n = 64;
    opt.t_end = 1.0;
    opt.dt_out = 0.25;
    opt.out = "out/gresho";
    apps::add_common_options(app, opt, "particles per side of the periodic unit box (n^2 in all)");
    app.callback([&] {
        if (opt.n < 16)
            throw std::invalid_argument("--n: " + std::to_string(opt.n) +
                                        " is too small; use at least 16");
        apps::check_memory(static_cast<double>(opt.n) * opt.n, 2, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        auto scene = apps::adiabatic_scene<2>(opt, gresho::box(), gresho::gamma);
        engine::Simulation<2> sim(scene, gresho::make_vortex(opt.n, apps::hfact_from(opt)));
        apps::Run<2> driver(opt, "sph-gresho", params);
        driver.add_column("l1_vphi", [](const engine::Simulation<2>& s) {
            return gresho::l1_vphi(s.particles());
        });
        const auto result = driver.execute(
            sim,
            [&](const auto& s, nlohmann::json& diag) {
                const double l1 = gresho::l1_vphi(s.particles());
                diag["l1_vphi"] = l1;
                diag["viscosity_switch"] = opt.viscosity_switch;
                std::printf("Gresho-Chan vortex at t = %.4g (%d^2, viscosity %s): L1(v_phi) = "
                            "%.4e\n",
                            s.time(), opt.n, opt.viscosity_switch.c_str(), l1);
                gresho::write_profile(opt.out, s.particles());
                if (!opt.no_plot)
                    apps::plot({"plot_radial.py", "--particles", opt.out + "/profile.csv",
                                "--exact", opt.out + "/exact.csv", "--column", "v_phi", "--xmax",
                                "0.5", "--out", opt.out + "/gresho.png", "--title",
                                "Gresho-Chan vortex, " + std::to_string(opt.n) + "^2, visc " +
                                    opt.viscosity_switch +
                                    ", t = " + apps::title_number(s.time())});
            },
            [](const auto& s, nlohmann::json& entry) {
                entry["l1_vphi"] = gresho::l1_vphi(s.particles());
            });
        return result.exit_code;
    });
}
