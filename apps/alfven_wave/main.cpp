// sph-alfven-wave: circularly polarised Alfven wave in 2D (30 degrees) or 3D.
//
//   sph-alfven-wave --n 64 --periods 1             # 2D
//   sph-alfven-wave --dim 3 --n 32 --kernel quintic
#include "apps/alfven_wave/alfven_wave.hpp"
#include "apps/common/app_main.hpp"
#include "apps/common/mhd_options.hpp"

#include <cstdio>

namespace {

template <int Dim>
int run(const apps::CommonOptions& opt, const apps::MhdOptions& mopt,
        const apps::Parameters& params) {
    auto scene = apps::adiabatic_scene<Dim>(opt, apps::alfven::box<Dim>(), apps::alfven::gamma);
    scene.mhd = apps::mhd_config_from(mopt);
    const double hfact = apps::hfact_from(opt);
    engine::Simulation<Dim> sim(scene, apps::alfven::make_wave<Dim>(opt.n, hfact));
    apps::Run<Dim> driver(opt, "sph-alfven-wave", params);
    const auto result = driver.execute(sim, [&](const auto& s, nlohmann::json& diag) {
        const auto e = apps::alfven::l1_errors<Dim>(s);
        diag["l1_B_perp"] = e.l1_B;
        diag["l1_v_perp"] = e.l1_v;
        diag["n"] = opt.n;
        std::printf("Alfven wave %dD, n = %d, t = %.4g: L1(B_perp) = %.4e  L1(v_perp) = %.4e\n",
                    Dim, opt.n, s.time(), e.l1_B, e.l1_v);
    });
    return result.exit_code;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph-alfven-wave: circularly polarised Alfven wave (Toth 2000), L1 error after "
                 "--periods wave periods"};
    apps::CommonOptions opt;
    opt.n = 32;
    opt.out = "out/alfven-wave";
    opt.alpha = 0.0;   // no shocks: no artificial viscosity by default
    opt.alpha_u = 0.0; // nor conductivity
    opt.dt_out = 0.5;
    apps::add_common_options(app, opt,
                             "particles along x (2D: the box is 1/cos30 long and 2 high; 3D: "
                             "Phantom's [-1.5,1.5] x [-0.75,0.75]^2)");
    apps::MhdOptions mopt;
    apps::add_mhd_options(app, mopt);
    int dim = 2;
    double periods = 1.0;
    app.add_option("--dim", dim, "dimension: 2 or 3")
        ->check(CLI::IsMember({2, 3}))
        ->capture_default_str();
    app.add_option("--periods", periods, "run time in wave periods (overrides --t-end)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        apps::CommonOptions o = opt;
        o.t_end = periods;
        o.dt_out = std::min(o.dt_out, o.t_end);
        return dim == 2 ? run<2>(o, mopt, params) : run<3>(o, mopt, params);
    });
}
