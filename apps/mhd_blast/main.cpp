// sph-mhd-blast: the 2D MHD blast wave at low plasma beta (Londrillo & Del
// Zanna 2000), with and without the Borve tensile-instability correction
// (docs/references.md, "Stability cases").
//
//   sph-mhd-blast --out out/mhd-blast                         # beta 0.02, 64^2, t = 0.02
//   sph-mhd-blast --plasma-beta 2e-4 --t-end 0.002            # B0 = 100
//   sph-mhd-blast --plasma-beta 2e-4 --no-tensile-correction  # the tensile instability
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/mhd_options.hpp"
#include "apps/mhd_blast/mhd_blast.hpp"
#include "engine/separation.hpp"

#include <cstdio>

namespace {
namespace blast = apps::mhd_blast;
}

int main(int argc, char** argv) {
    CLI::App app{"sph-mhd-blast: 2D MHD blast wave at low plasma beta (Londrillo & Del Zanna "
                 "2000; docs/references.md)"};
    apps::CommonOptions opt;
    // Individual steps: 0.95x the wall time of global ones, 1.3x fewer updates (default run).
    opt.timesteps = "individual";
    opt.n = 64;
    opt.t_end = 0.02;
    opt.dt_out = 0.005;
    opt.out = "out/mhd-blast";
    apps::add_common_options(app, opt, "particles per side of the periodic unit box (even)");
    blast::BlastConfig cfg;
    app.add_option("--plasma-beta", cfg.beta,
                   "plasma beta 2 P / B0^2 outside the disc (0.02: B0 = 10; 2e-4: B0 = 100)")
        ->check(apps::finite_range(1e-12, 1e12))
        ->capture_default_str();
    apps::MhdOptions mopt;
    apps::add_mhd_options(app, mopt);
    app.callback([&] {
        apps::check_mhd(app, mopt);
        if (opt.n < 16 || opt.n % 2 != 0)
            throw std::invalid_argument("--n: " + std::to_string(opt.n) +
                                        " is not allowed; use an even number, at least 16");
        apps::check_memory(static_cast<double>(opt.n) * opt.n, 2, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        auto scene = apps::adiabatic_scene<2>(opt, blast::box(), blast::gamma);
        scene.mhd = apps::mhd_config_from(mopt);
        engine::Simulation<2> sim(scene, blast::make_blast(cfg, opt.n, apps::hfact_from(opt)));
        apps::Run<2> driver(opt, "sph-mhd-blast", params);
        // The share paired at every row, so that a clump that persists (the
        // tensile instability) can be told from a pair that passes.
        driver.add_column("paired_fraction", [](const engine::Simulation<2>& s) {
            return engine::paired_fraction(s, 0.5);
        });
        const auto result = driver.execute(
            sim,
            [&](const auto& s, nlohmann::json& diag) {
                const double asym = blast::asymmetry(s.particles());
                const double paired = engine::paired_fraction(s, 0.5);
                diag["asymmetry"] = asym;
                diag["paired_fraction"] = paired;
                diag["b0"] = cfg.b0();
                diag["tensile_correction"] = !mopt.no_tensile_correction;
                std::printf("MHD blast (beta %.3g, B0 = %.4g, %d^2, %s, tensile correction %s) "
                            "at t = %.3g: asymmetry %.3e, %.2f %% of particles paired\n",
                            cfg.beta, cfg.b0(), opt.n, mopt.resistivity_switch.c_str(),
                            mopt.no_tensile_correction ? "off" : "on", s.time(), asym,
                            100 * paired);
                if (!opt.no_plot && !opt.no_snapshots) {
                    char last[32];
                    std::snprintf(last, sizeof last, "/snapshot_%04d.hdf5",
                                  driver.outputs().back()["index"].template get<int>());
                    apps::plot({"plot_map2d.py", "--snapshot", opt.out + last, "--out",
                                opt.out + "/mhd_blast.png", "--title",
                                "MHD blast, beta " + apps::title_number(cfg.beta) +
                                    ", tensile correction " +
                                    (mopt.no_tensile_correction ? "off" : "on")});
                }
            },
            [](const auto& s, nlohmann::json& entry) {
                entry["paired_fraction"] = engine::paired_fraction(s, 0.5);
            });
        return result.exit_code;
    });
}
