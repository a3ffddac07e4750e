// sph-alfven-wave: circularly polarised Alfven wave in 2D (30 degrees) or 3D.
//
//   sph-alfven-wave --n 64 --periods 1             # 2D
//   sph-alfven-wave --dim 3 --n 32 --kernel quintic
#include "apps/alfven_wave/alfven_wave.hpp"
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/dissipation_options.hpp"
#include "apps/common/mhd_options.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace {

template <int Dim>
int run(const apps::CommonOptions& opt, const apps::MhdOptions& mopt,
        const apps::DissipationOptions& dopt, const apps::Parameters& params) {
    auto scene = apps::adiabatic_scene<Dim>(opt, apps::alfven::box<Dim>(), apps::alfven::gamma);
    scene.mhd = apps::mhd_config_from(mopt);
    apps::apply_dissipation(scene, dopt);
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
    apps::DissipationOptions dopt;
    apps::add_dissipation_options(app, dopt);
    int dim = 2;
    double periods = 1.0;
    app.add_option("--dim", dim, "dimension: 2 or 3")
        ->check(apps::int_range(2, 3))
        ->capture_default_str();
    app.add_option("--periods", periods,
                   "run time in wave periods; the period is 1, so --t-end T is the same as "
                   "--periods T (give either, or both equal)")
        ->check(apps::finite_range(0, apps::no_limit, apps::open_low))
        ->capture_default_str();
    app.get_option("--t-end")->description("end time: the same as --periods (the period is 1)");
    // --t-end and --periods are one time: resolve it and record both, so that
    // config.toml (which lists both) reruns the same.
    app.callback([&] {
        const bool t_given = app.count("--t-end") > 0, p_given = app.count("--periods") > 0;
        if (t_given && p_given && opt.t_end != periods)
            throw std::invalid_argument("--t-end " + apps::short_number(opt.t_end) +
                                        " and --periods " + apps::short_number(periods) +
                                        " disagree; the wave period is 1, so they set the same "
                                        "end time: give one of them");
        if (t_given)
            periods = opt.t_end;
        else
            opt.t_end = periods;
        apps::record_default(app, "--t-end", opt.t_end);
        apps::record_default(app, "--periods", periods);
        apps::check_mhd(app, mopt);
        const double n = opt.n;
        apps::check_memory(dim == 2 ? n * std::round(n * 2 * std::cos(std::numbers::pi / 6))
                                    : n * n * n / 4,
                           dim, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        apps::CommonOptions o = opt;
        o.dt_out = std::min(o.dt_out, o.t_end);
        return dim == 2 ? run<2>(o, mopt, dopt, params) : run<3>(o, mopt, dopt, params);
    });
}
