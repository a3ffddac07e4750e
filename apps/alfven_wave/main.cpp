// sph-alfven-wave: circularly polarised Alfven wave in 2D (30 degrees) or 3D.
//
//   sph-alfven-wave --n 64 --periods 1             # 2D
//   sph-alfven-wave --dim 3 --n 32 --kernel quintic
//   sph-alfven-wave --n 64 --modes 2 --periods 4 --alpha-b 0 --eta 1e-3   # decay rate
#include "apps/alfven_wave/alfven_wave.hpp"
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/dissipation_options.hpp"
#include "apps/common/exponential_fit.hpp"
#include "apps/common/mhd_options.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace {

template <int Dim>
int run(const apps::CommonOptions& opt, const apps::MhdOptions& mopt,
        const apps::DissipationOptions& dopt, int modes, const apps::Parameters& params) {
    auto scene = apps::adiabatic_scene<Dim>(opt, apps::alfven::box<Dim>(), apps::alfven::gamma);
    scene.mhd = apps::mhd_config_from(mopt);
    apps::apply_dissipation(scene, dopt);
    const double hfact = apps::hfact_from(opt);
    engine::Simulation<Dim> sim(scene, apps::alfven::make_wave<Dim>(opt.n, hfact, modes));
    apps::Run<Dim> driver(opt, "sph-alfven-wave", params);
    // Both columns come from one pass over the particles per row: the second
    // reads what the first computed at the same time.
    auto latest = std::make_shared<std::pair<double, apps::alfven::ModeAmplitudes>>(
        -1.0, apps::alfven::ModeAmplitudes{});
    auto amplitudes = [modes, latest](const engine::Simulation<Dim>& s) {
        if (latest->first != s.time())
            *latest = {s.time(), apps::alfven::mode_amplitudes<Dim>(s, modes)};
        return latest->second;
    };
    driver.add_column("B_perp_amplitude", [amplitudes](const auto& s) { return amplitudes(s).B; });
    driver.add_column("v_perp_amplitude", [amplitudes](const auto& s) { return amplitudes(s).v; });
    const auto result = driver.execute(sim, [&](const auto& s, nlohmann::json& diag) {
        const auto e = apps::alfven::l1_errors<Dim>(s, modes);
        diag["l1_B_perp"] = e.l1_B;
        diag["l1_v_perp"] = e.l1_v;
        diag["n"] = opt.n;
        diag["modes"] = modes;
        std::printf("Alfven wave %dD, n = %d, t = %.4g: L1(B_perp) = %.4e  L1(v_perp) = %.4e\n",
                    Dim, opt.n, s.time(), e.l1_B, e.l1_v);
        // The decay of the wave: rate Gamma of exp(-Gamma t) fitted to the
        // amplitudes at every step, and the total diffusivity nu + eta =
        // 2 Gamma / k^2 it implies (the damping of an Alfven wave). "wave" is
        // sqrt((|B|^2 + |v|^2) / 2): B and v trade energy with a small
        // counter-propagating wave, which the wave's energy does not see.
        const auto B = driver.history("B_perp_amplitude"), v = driver.history("v_perp_amplitude");
        auto wave = B;
        for (std::size_t i = 0; i < wave.size(); ++i)
            wave[i].second =
                std::sqrt(0.5 * (B[i].second * B[i].second + v[i].second * v[i].second));
        const double k = 2 * std::numbers::pi * modes;
        for (const auto& [name, series] : {std::pair{"B", B}, {"v", v}, {"wave", wave}}) {
            const auto fit = apps::fit_exponential(series);
            if (!fit) continue;
            const std::string suffix = std::string(name) == "wave" ? "" : std::string("_") + name;
            diag["decay_rate" + suffix] = -fit->rate;
            diag["decay_rate_error" + suffix] = fit->rate_error;
            diag["diffusivity" + suffix] = -2 * fit->rate / (k * k);
            diag["diffusivity_error" + suffix] = 2 * fit->rate_error / (k * k);
            std::printf("  %-4s amplitude decays at %.4e +- %.1e per unit time: nu + eta = %.4e\n",
                        name, -fit->rate, fit->rate_error, -2 * fit->rate / (k * k));
        }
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
    int modes = 1;
    app.add_option("--dim", dim, "dimension: 2 or 3")
        ->check(apps::int_range(2, 3))
        ->capture_default_str();
    app.add_option("--modes", modes,
                   "wavelengths per unit length along the wave (lambda = 1/m, k = 2 pi m, "
                   "period 1/m), so that decay rates can be measured at several k")
        ->check(apps::int_range(1, 64))
        ->capture_default_str();
    app.add_option("--periods", periods,
                   "run time in wave periods; the period is 1/--modes, so --t-end T is the "
                   "same as --periods T * modes (give either, or both agreeing)")
        ->check(apps::finite_range(0, apps::no_limit, apps::open_low))
        ->capture_default_str();
    app.get_option("--t-end")->description("end time: --periods / --modes (the period is 1/modes)");
    // --t-end and --periods are one time: resolve it and record both, so that
    // config.toml (which lists both) reruns the same.
    app.callback([&] {
        const bool t_given = app.count("--t-end") > 0, p_given = app.count("--periods") > 0;
        if (t_given && p_given && opt.t_end != periods / modes)
            throw std::invalid_argument(
                "--t-end " + apps::short_number(opt.t_end) + " and --periods " +
                apps::short_number(periods) + " disagree; the wave period is 1/--modes (" +
                std::to_string(modes) + "), so they set the same end time: give one of them");
        if (t_given)
            periods = opt.t_end * modes;
        else
            opt.t_end = periods / modes;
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
        return dim == 2 ? run<2>(o, mopt, dopt, modes, params)
                        : run<3>(o, mopt, dopt, modes, params);
    });
}
