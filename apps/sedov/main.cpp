// sph-sedov: the Sedov-Taylor blast in 3D, shock radius and density profile
// against the similarity solution (docs/references.md, "Stability cases").
//
//   sph-sedov --n 32 --out out/sedov                 # 32^3, t = 0.05, about a minute
//   sph-sedov --n 64 --viscosity-switch cd10         # the larger variant
//   sph-sedov --mhd --plasma-beta 1e10                      # weak transverse field (tp13 by
//   default)
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/mhd_options.hpp"
#include "apps/sedov/sedov.hpp"

#include <cmath>
#include <cstdio>

namespace {
namespace sedov = apps::sedov;
}

int main(int argc, char** argv) {
    CLI::App app{"sph-sedov: 3D Sedov-Taylor blast against the similarity solution "
                 "R = 1.1517 (E t^2 / rho0)^(1/5) (docs/references.md)"};
    apps::CommonOptions opt;
    // Individual steps: 0.48x the wall time of global ones, 4.2x fewer updates (32^3, 2 threads).
    opt.timesteps = "individual";
    opt.n = 32;
    opt.t_end = 0.05;
    opt.dt_out = 0.01;
    opt.out = "out/sedov";
    apps::add_common_options(app, opt,
                             "particles per side of the periodic unit box (cubic lattice, even)");
    sedov::SedovConfig cfg;
    app.add_option("--energy", cfg.energy, "blast energy E")
        ->check(apps::finite_range(0, 1e10, apps::open_low))
        ->capture_default_str();
    app.add_option("--p0", cfg.p0, "ambient pressure (cold gas: the blast is a strong shock)")
        ->check(apps::finite_range(0, 1e10, apps::open_low))
        ->capture_default_str();
    bool mhd = false;
    double beta = 1e10;
    app.add_flag("--mhd", mhd, "weak-field variant: uniform B_x with plasma beta --plasma-beta");
    app.add_option("--plasma-beta", beta, "ambient plasma beta 2 p0 / B^2 of the --mhd variant")
        ->check(apps::finite_range(0, 1e300, apps::open_low))
        ->capture_default_str();
    apps::MhdOptions mopt;
    apps::add_mhd_options(app, mopt);
    app.callback([&] {
        cfg.n = opt.n;
        apps::check_mhd_variant(app, mopt, mhd, "--plasma-beta");
        if (opt.n < 8 || opt.n % 2 != 0)
            throw std::invalid_argument("--n: " + std::to_string(opt.n) +
                                        " is not allowed; use an even number, at least 8");
        apps::check_memory(std::pow(static_cast<double>(opt.n), 3), 3, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        cfg.n = opt.n;
        if (mhd) cfg.bx = std::sqrt(2 * cfg.p0 / beta);
        auto scene = apps::adiabatic_scene<3>(opt, sedov::box(), sedov::gamma);
        if (mhd) scene.mhd = apps::mhd_config_from(mopt);
        engine::Simulation<3> sim(scene, sedov::make_blast(cfg, apps::hfact_from(opt)));
        apps::Run<3> driver(opt, "sph-sedov", params);
        auto record = [](const auto& f, nlohmann::json& entry) {
            entry["shock_radius"] = f.shock_radius;
            entry["shock_radius_exact"] = f.shock_radius_exact;
            entry["peak_density"] = f.peak_density;
            entry["density_l1"] = f.density_l1;
        };
        auto figures = [&](const engine::Simulation<3>& s, nlohmann::json& entry) {
            record(sedov::measure(s.particles(), s.time(), cfg), entry);
        };
        const auto result = driver.execute(
            sim,
            [&](const auto& s, nlohmann::json& diag) {
                const auto f = sedov::measure(s.particles(), s.time(), cfg);
                record(f, diag);
                const double h0 = apps::hfact_from(opt) / opt.n;
                diag["shock_radius_error_over_h0"] =
                    std::fabs(f.shock_radius - f.shock_radius_exact) / h0;
                diag["bin_width"] = f.bin_width;
                std::printf("Sedov at t = %.4g: shock radius %.4f (similarity solution %.4f, "
                            "off by %.2f h0), peak density %.3f (strong-shock limit %.0f), "
                            "L1(rho) against the similarity profile %.4f\n",
                            s.time(), f.shock_radius, f.shock_radius_exact,
                            std::fabs(f.shock_radius - f.shock_radius_exact) / h0, f.peak_density,
                            sedov::density_jump, f.density_l1);
                sedov::write_profile(opt.out, s.particles(), s.time(), cfg);
                if (!opt.no_plot)
                    apps::plot({"plot_radial.py", "--particles", opt.out + "/profile.csv",
                                "--exact", opt.out + "/exact.csv", "--out", opt.out + "/sedov.png",
                                "--title",
                                "Sedov-Taylor blast, " + std::to_string(opt.n) +
                                    "^3, t = " + apps::title_number(s.time())});
            },
            figures);
        return result.exit_code;
    });
}
