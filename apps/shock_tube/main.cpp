// sph-shock-tube: one shock of Mach number --mach into gas at rest, hydro or
// (--mhd) with a transverse field of plasma beta --plasma-beta; the scene of
// the stability map (bench/stability-map).
//
//   sph-shock-tube --mach 50                            # the Mach 50 tube, 1D
//   sph-shock-tube --mach 50 --mhd --plasma-beta 1e10   # the same with a weak field
//   sph-shock-tube --dim 2 --mhd --plasma-beta 1e-4 --mach 10 --no-cleaning
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/mhd_options.hpp"
#include "apps/shock_tube/shock_tube.hpp"

#include <cstdio>

namespace {

namespace tube = apps::shock_tube;

template <int Dim>
int run(const apps::CommonOptions& opt, const apps::MhdOptions& mopt, const tube::ShockConfig& cfg,
        bool mhd, const apps::Parameters& params) {
    auto scene = apps::adiabatic_scene<Dim>(opt, tube::box<Dim>(cfg), tube::gamma);
    if (mhd) scene.mhd = apps::mhd_config_from(mopt);
    engine::Simulation<Dim> sim(scene, tube::make_shock<Dim>(cfg, apps::hfact_from(opt)));
    apps::Run<Dim> driver(opt, "sph-shock-tube", params);
    const auto jump = tube::solve_jump(cfg);
    const auto result = driver.execute(sim, [&](const auto& s, nlohmann::json& diag) {
        const auto f = tube::measure<Dim>(s.particles(), s.time(), cfg);
        diag["l1_density"] = f.l1_density;
        diag["plateau_error"] = f.plateau_error;
        diag["overshoot"] = f.overshoot;
        diag["compression_exact"] = jump.compression;
        diag["shock_speed"] = jump.shock_speed;
        std::printf("shock tube (%dD, Mach %.3g%s) at t = %.4g: L1(rho) / rho2 = %.4f, plateau "
                    "off by %.4f, overshoot %.4f (exact compression %.4f)\n",
                    Dim, cfg.mach, mhd ? (", beta " + apps::title_number(*cfg.beta)).c_str() : "",
                    s.time(), f.l1_density, f.plateau_error, f.overshoot, jump.compression);
    });
    return result.exit_code;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph-shock-tube: a single shock of a chosen Mach number, hydro or with a "
                 "transverse field of a chosen plasma beta"};
    apps::CommonOptions opt;
    // Individual steps: 0.71x the wall time of global ones, 7.3x fewer updates (default run).
    opt.timesteps = "individual";
    opt.n = 200;
    opt.out = "out/shock-tube";
    apps::add_common_options(app, opt, "particles per unit length (one spacing for both states)");
    app.get_option("--t-end")
        ->description("end time (default: 0.4 / shock speed)")
        ->default_str("");
    app.get_option("--dt-out")
        ->description("time between snapshots (default: t-end / 2)")
        ->default_str("");
    tube::ShockConfig cfg;
    int dim = 1;
    bool mhd = false;
    double beta = 1.0;
    app.add_option("--dim", dim, "1 (line) or 2 (a periodic slab 16 spacings wide)")
        ->check(CLI::IsMember({1, 2}))
        ->capture_default_str();
    app.add_option("--mach", cfg.mach, "shock speed over the pre-shock fast speed")
        ->check(apps::finite_range(1, 1e4, apps::open_low))
        ->capture_default_str();
    app.add_option("--perturbation", cfg.perturbation,
                   "2D: random shifts of the lattice sites in [-p/2, p/2) spacings")
        ->check(apps::finite_range(0, 0.5))
        ->capture_default_str();
    app.add_flag("--mhd", mhd, "a transverse field B_y of plasma beta --plasma-beta");
    app.add_option("--plasma-beta", beta, "pre-shock plasma beta 2 P / B^2 (--mhd)")
        ->check(apps::finite_range(1e-12, 1e12))
        ->capture_default_str();
    apps::MhdOptions mopt;
    apps::add_mhd_options(app, mopt);
    app.callback([&] {
        apps::check_mhd_variant(app, mopt, mhd, "--plasma-beta");
        if (dim == 1)
            apps::refuse_if_set(app, "--perturbation",
                                "with --dim 1 (a line has no slab to perturb)");
        cfg.n = opt.n;
        if (mhd) cfg.beta = beta;
        const auto jump = tube::solve_jump(cfg);
        if (app.count("--t-end") == 0) {
            opt.t_end = 0.4 / jump.shock_speed;
            apps::record_default(app, "--t-end", opt.t_end);
        }
        if (app.count("--dt-out") == 0) {
            opt.dt_out = opt.t_end / 2;
            apps::record_default(app, "--dt-out", opt.dt_out);
        }
        if (opt.n < 20)
            throw std::invalid_argument("--n: " + std::to_string(opt.n) +
                                        " is too small; use at least 20");
        apps::check_memory(2.0 * opt.n * (dim == 2 ? 16 : 1), dim, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        cfg.n = opt.n;
        if (mhd) cfg.beta = beta;
        return dim == 1 ? run<1>(opt, mopt, cfg, mhd, params) : run<2>(opt, mopt, cfg, mhd, params);
    });
}
