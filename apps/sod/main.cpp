// sph-sod: the Sod shock tube in 1D (default) or as a 3D lattice tube.
//
//   sph-sod --n 800 --out out/sod            # 400 particles in the left half
//   sph-sod --dim 3 --n 64 --gamma 1.6666667
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/tube.hpp"
#include "apps/sod/sod.hpp"

#include <cstdio>
#include <iostream>

namespace {

template <int Dim>
int run(const apps::CommonOptions& opt, const apps::sod::SodConfig& cfg,
        const std::map<std::string, std::string>& params) {
    auto scene = apps::adiabatic_scene<Dim>(opt, apps::sod::tube_box<Dim>(cfg), cfg.gamma);
    const double hfact = apps::hfact_from(opt);
    engine::Particles<Dim> ic;
    if constexpr (Dim == 1)
        ic = apps::sod::make_tube_1d(cfg, hfact);
    else
        ic = apps::sod::make_tube_3d(cfg, hfact);
    engine::Simulation<Dim> sim(scene, std::move(ic));

    apps::Run<Dim> driver(opt, "sph-sod", params);
    const auto result = driver.execute(sim, [&](const auto& s, nlohmann::json& diag) {
        const auto e = apps::sod::l1_errors<Dim>(s, cfg);
        diag["l1_density"] = e.rho;
        diag["l1_velocity"] = e.vx;
        diag["l1_pressure"] = e.P;
        diag["l1_internal_energy"] = e.u;
        diag["particles_compared"] = e.particles;
        std::printf("L1 errors at t = %.4g on [-0.5, 0.5] (%zu particles): rho %.4e  vx %.4e  "
                    "P %.4e  u %.4e\n",
                    s.time(), e.particles, e.rho, e.vx, e.P, e.u);
        apps::sod::write_profiles<Dim>(opt.out, s, cfg);
        if (!opt.no_plot)
            apps::plot({"plot_profiles.py", "--particles", opt.out + "/profiles.csv", "--exact",
                        opt.out + "/exact.csv", "--out", opt.out + "/sod.png", "--title",
                        "Sod shock tube, t = " + apps::title_number(s.time()), "--xlim", "-0.5",
                        "0.5"});
    });
    return result.exit_code;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph-sod: Sod shock tube against the exact Riemann solution (docs/references.md)"};
    apps::CommonOptions opt;
    opt.n = 800;
    opt.t_end = 0.2;
    opt.dt_out = 0.05;
    opt.out = "out/sod";
    apps::add_common_options(app, opt,
                             "particles per unit length in the left (dense) state; the left half "
                             "[-0.5, 0] holds n/2 of them (default 800: 400 in the left half)");
    apps::sod::SodConfig cfg;
    int dim = 1;
    app.add_option("--dim", dim, "dimension: 1 (line) or 3 (lattice tube, 16 x 16 cells across)")
        ->check(apps::int_range(1, 3))
        ->check(CLI::IsMember({1, 3}))
        ->capture_default_str();
    app.add_option("--gamma", cfg.gamma,
                   "adiabatic index (docs/references.md tabulates 1.4 and 5/3)")
        ->check(apps::finite_range(1, apps::no_limit, apps::open_low))
        ->capture_default_str();
    // Before any output is written: an n that does not fit the lattice, or a
    // tube too large for the memory.
    app.callback([&] {
        cfg.n = opt.n;
        if (dim == 1) {
            apps::TubeConfig tube;
            tube.left.rho = cfg.rho_left;
            tube.right.rho = cfg.rho_right;
            apps::check_tube_n(tube, opt.n);
            apps::check_memory(opt.n * (1 + cfg.rho_right / cfg.rho_left), 1, opt);
        } else {
            // 16 x 16 left-state cells across and at least 16 along a unit
            // length, so that the tube is wider than the kernel.
            if (opt.n < 16 || opt.n % 4 != 0)
                throw std::invalid_argument("--n: " + std::to_string(opt.n) +
                                            " is not allowed with --dim 3; the 3D tube needs a "
                                            "multiple of 4 (equal masses on the two lattices), "
                                            "at least 16");
            apps::check_memory(288.0 * opt.n, 3, opt); // 256 n left, 32 n right
        }
    });
    return apps::app_main(app, argc, argv, opt, [&](const auto& params) {
        cfg.n = opt.n;
        return dim == 1 ? run<1>(opt, cfg, params) : run<3>(opt, cfg, params);
    });
}
