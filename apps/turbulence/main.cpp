// sph-turbulence: Mach 10 driven isothermal (magnetised) turbulence in a 3D
// periodic box, and the small-scale dynamo of a 1e-10 seed field.
//
//   sph-turbulence --n 32 --t-end 10 --out out/turbulence        # times in turnover times T
//   sph-turbulence --n 32 --resistivity-switch pm05 --out out/turbulence-pm05
//   sph-turbulence --n 32 --mhd off                                # hydro: no magnetic arrays
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/dissipation_options.hpp"
#include "apps/common/mhd_options.hpp"
#include "apps/turbulence/turbulence.hpp"

#include <cstdio>
#include <fstream>
#include <string>

namespace {

namespace turb = apps::turbulence;

struct TurbulenceOptions {
    double mach = 10.0;
    double sound_speed = 1.0;
    double b0 = 1.4142e-5; // E_mag = B^2/2 = 1e-10 per unit volume
    std::string mhd = "on";
    double drive_rms = 0; // 0: the default for the Mach number
    double solenoidal_weight = 1.0;
    double drive_update = 0.05; // in T
    long long drive_seed = 1;
};

// Mean of an app column over t >= t_from (the steady state).
// The mean over t >= t_from; null (JSON) when the run ended before t_from.
nlohmann::json mean_from(const std::vector<std::pair<double, double>>& history, double t_from) {
    double sum = 0;
    std::size_t n = 0;
    for (const auto& [t, v] : history)
        if (t >= t_from) sum += v, ++n;
    if (n == 0) return nullptr;
    return sum / static_cast<double>(n);
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph-turbulence: driven isothermal (MHD) turbulence in a periodic unit box "
                 "(Price & Federrath 2010; Tricco, Price & Federrath 2016); times in turnover "
                 "times T = L / (2 M c_s)"};
    apps::CommonOptions opt;
    // Individual steps: 0.53x the wall time of global ones per T at 32^3 (T = 1 to 2).
    opt.timesteps = "individual";
    opt.n = 64;
    opt.t_end = 10.0; // in T
    opt.dt_out = 0.5; // in T
    opt.out = "out/turbulence";
    opt.viscosity_switch = "cd10"; // Phantom's default for this problem
    opt.alpha_u = 0.0;             // isothermal: no energy equation, no conductivity
    apps::add_common_options(app, opt,
                             "particles per side of the unit box (n^3 on a cubic lattice)");
    app.get_option("--t-end")->description("end time in turnover times T = L / (2 M c_s)");
    app.get_option("--dt-out")->description("time between snapshots in turnover times T");
    app.get_option("--checkpoint-dt")
        ->description("turnover times T between checkpoints (besides --checkpoint-every); 0: off");
    apps::MhdOptions mopt;
    mopt.clean_factor = turb::default_clean_factor;
    apps::add_mhd_options(app, mopt);
    apps::DissipationOptions dopt;
    apps::add_dissipation_options(app, dopt);
    TurbulenceOptions topt;
    apps::add_bounded(app, "--mach", topt.mach,
                      "target rms Mach number: sets T = L / (2 M c_s) and the default driving", 0.1,
                      100.0);
    apps::add_bounded(app, "--sound-speed", topt.sound_speed, "isothermal sound speed c_s", 1e-3,
                      1e3);
    app.add_option("--mhd", topt.mhd, "magnetised run (on) or hydro (off: no magnetic arrays)")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    apps::add_bounded(app, "--b0", topt.b0,
                      "uniform seed field B_z (--mhd on); 1.4142e-5 gives E_mag = 1e-10", 0.0, 1e3);
    apps::add_bounded(app, "--drive-rms", topt.drive_rms,
                      "rms driving acceleration; 0: the default that saturates the rms Mach "
                      "number near --mach",
                      0.0, 1e9);
    apps::add_bounded(app, "--solenoidal-weight", topt.solenoidal_weight,
                      "zeta: 1 solenoidal, 0 compressive (Federrath et al. 2010)", 0.0, 1.0);
    apps::add_bounded(app, "--drive-update", topt.drive_update,
                      "interval between driving pattern updates, in T", 1e-4, 1.0);
    app.add_option("--drive-seed", topt.drive_seed, "seed of the driving's random numbers")
        ->check(apps::int_range(0, 1LL << 62))
        ->capture_default_str();
    app.callback([&] {
        const std::string isothermal = "(the gas is isothermal: no energy equation)";
        for (const char* f :
             {"--conductivity-switch", "--alpha-u", "--alpha-u-min", "--alpha-u-max"})
            apps::refuse_if_set(app, f, isothermal);
        if (topt.mhd == "on") {
            apps::check_mhd(app, mopt);
        } else {
            apps::refuse_if_set(app, "--b0", "with --mhd off (the run is not magnetised)");
            for (const auto& f : apps::mhd_flags())
                apps::refuse_if_set(app, f, "with --mhd off (the run is not magnetised)");
        }
        apps::check_dissipation(app, topt.mhd == "on");
        const double n = opt.n;
        apps::check_memory(n * n * n, 3, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        const bool mhd = topt.mhd == "on";
        const double T = turb::turnover_time(topt.mach, topt.sound_speed);
        apps::CommonOptions o = opt; // the run loop counts in code time
        o.t_end = opt.t_end * T;
        o.dt_out = std::min(opt.dt_out, opt.t_end) * T;
        o.checkpoint_dt = opt.checkpoint_dt * T;

        engine::Scene<3> scene;
        scene.box = turb::box();
        scene.eos = engine::Isothermal{topt.sound_speed};
        scene.numerics = apps::numerics_from(opt);
        scene.viscosity = apps::viscosity_from(opt);
        if (mhd) scene.mhd = apps::mhd_config_from(mopt);
        apps::apply_dissipation(scene, dopt);
        auto forcing = turb::forcing_for(topt.mach, topt.sound_speed);
        if (topt.drive_rms > 0) forcing.rms_acceleration = topt.drive_rms;
        forcing.solenoidal_weight = topt.solenoidal_weight;
        forcing.update_interval = topt.drive_update * T;
        forcing.seed = static_cast<std::uint64_t>(topt.drive_seed);
        scene.driving = forcing;
        const double hfact = apps::hfact_from(opt);
        engine::Simulation<3> sim(
            scene, turb::make_lattice(opt.n, hfact, mhd ? std::optional(topt.b0) : std::nullopt));

        apps::Run<3> driver(o, "sph-turbulence", params);
        const double cs = topt.sound_speed;
        // One sweep over the particles per step for the four columns.
        struct {
            double time = -1;
            std::size_t step = 0;
            turb::FlowStatistics value;
        } cached;
        auto stats = [&cached, cs](const engine::Simulation<3>& s) {
            if (s.time() != cached.time || s.steps() != cached.step) {
                cached.value = turb::flow_statistics(s.particles(), cs);
                cached.time = s.time();
                cached.step = s.steps();
            }
            return cached.value;
        };
        driver.add_column("mach_rms", [stats](const auto& s) { return stats(s).mach_rms_mass; });
        driver.add_column("mach_rms_volume",
                          [stats](const auto& s) { return stats(s).mach_rms_volume; });
        driver.add_column("density_max", [stats](const auto& s) { return stats(s).density_max; });
        driver.add_column("momentum_total", [stats](const auto& s) { return stats(s).momentum; });
        if (mhd)
            driver.add_column("emag_over_ekin", [](const engine::Simulation<3>& s) {
                const auto& g = s.diagnostics();
                return g["kinetic"] > 0 ? g["magnetic"] / g["kinetic"] : 0.0;
            });
        const auto result = driver.execute(
            sim,
            [&](const auto& s, nlohmann::json& diag) {
                const auto mach = driver.history("mach_rms");
                diag["turnover_time"] = T;
                diag["time_in_turnover_times"] = s.time() / T;
                diag["mach_target"] = topt.mach;
                diag["mach_rms_final"] = mach.empty() ? 0 : mach.back().second;
                diag["mach_rms_mean_after_2T"] = mean_from(mach, 2 * T);
                diag["mach_rms_volume_mean_after_2T"] =
                    mean_from(driver.history("mach_rms_volume"), 2 * T);
                diag["drive_rms_acceleration"] = forcing.rms_acceleration;
                diag["viscosity_switch"] = opt.viscosity_switch;
                diag["mhd"] = mhd;
                std::vector<std::string> plot{"plot_turbulence.py", "--dir", o.out, "--turnover",
                                              std::to_string(T)};
                std::string title = "turbulence " + std::to_string(opt.n) + "^3, Mach " +
                                    apps::title_number(topt.mach);
                if (mhd) {
                    diag["resistivity_switch"] = mopt.resistivity_switch;
                    diag["b0"] = topt.b0;
                    diag["alpha_b_mean_densest_5_percent"] =
                        turb::mean_alpha_b_in_densest(s.particles(), 0.05);
                    const auto ratio = driver.history("emag_over_ekin");
                    diag["emag_over_ekin_final"] = ratio.empty() ? 0 : ratio.back().second;
                    // The dynamo's exponential phase: from the steady state (2 T)
                    // until E_mag / E_kin passes 1e-3, where saturation begins.
                    if (const auto fit = turb::fit_growth(ratio, T, 2.0, 1e-3)) {
                        diag["growth_rate_per_T"] = fit->rate;
                        diag["growth_fit"] = {{"t_start_T", fit->t_start},
                                              {"t_end_T", fit->t_end},
                                              {"log_amplitude", fit->log_amplitude},
                                              {"samples", fit->samples}};
                        std::printf("E_mag/E_kin grows at %.4g per T (fit over %.3g-%.3g T)\n",
                                    fit->rate, fit->t_start, fit->t_end);
                        for (const double v :
                             {fit->rate, fit->t_start, fit->t_end, fit->log_amplitude})
                            plot.push_back(std::to_string(v));
                        plot.insert(plot.end() - 4, "--fit");
                    } else {
                        diag["growth_rate_per_T"] = nullptr;
                    }
                    title += ", " + mopt.resistivity_switch;
                }
                title += apps::dissipation_title(dopt);
                const auto& steady = diag["mach_rms_mean_after_2T"];
                const std::string steady_text = steady.is_null()
                                                    ? "none: the run ended before 2 T"
                                                    : apps::title_number(steady.get<double>());
                std::printf("turbulence %d^3: t = %.3g T, rms Mach %.3g (mean over t >= 2T: %s)\n",
                            opt.n, s.time() / T, diag["mach_rms_final"].get<double>(),
                            steady_text.c_str());
                if (!opt.no_plot && !opt.no_snapshots) {
                    plot.insert(plot.end(), {"--title", title});
                    apps::plot(plot);
                    std::ifstream pdf(o.out + "/density_pdf.json");
                    if (pdf) diag["density_pdf"] = nlohmann::json::parse(pdf, nullptr, false);
                }
            },
            [&](const auto& s, nlohmann::json& entry) {
                const auto& g = s.diagnostics();
                entry["time_in_turnover_times"] = s.time() / T;
                entry["kinetic_energy"] = g["kinetic"];
                if (mhd) entry["magnetic_energy"] = g["magnetic"];
                entry["mach_rms"] = stats(s).mach_rms_mass;
            });
        return result.exit_code;
    });
}
