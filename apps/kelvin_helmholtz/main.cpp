// sph-kelvin-helmholtz: the 2D Kelvin-Helmholtz instability of McNally, Lyra &
// Passy (2012), with the growth of the seeded mode as its diagnostic.
//
//   sph-kelvin-helmholtz --n 128 --out out/kelvin-helmholtz
//   sph-kelvin-helmholtz --n 128 --mhd --bx 0.1        # magnetised, uniform B_x
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/dissipation_options.hpp"
#include "apps/common/mhd_options.hpp"
#include "apps/kelvin_helmholtz/kelvin_helmholtz.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace kh = apps::kelvin_helmholtz;

std::string parameter(const apps::Parameters& params, const std::string& key,
                      const std::string& fallback) {
    const auto it = params.find(key);
    return it == params.end() || it->second.empty() ? fallback : it->second;
}

// "0.5", "1", "1.5": the summary's keys for the times M is reported at.
std::string time_key(double t) {
    char key[16];
    std::snprintf(key, sizeof key, "%g", t);
    return key;
}

// M at time t from the per-step history (linear between the steps around t;
// output times are hit exactly).
double interpolate(const std::vector<std::pair<double, double>>& history, double t) {
    for (std::size_t k = 0; k < history.size(); ++k) {
        if (history[k].first < t - 1e-9) continue;
        if (k == 0 || history[k].first <= t + 1e-9) return history[k].second;
        const auto [t0, m0] = history[k - 1];
        const auto [t1, m1] = history[k];
        return m0 + (m1 - m0) * (t - t0) / (t1 - t0);
    }
    return history.back().second;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"sph-kelvin-helmholtz: 2D Kelvin-Helmholtz instability (McNally, Lyra & Passy "
                 "2012; docs/references.md), t = 2"};
    apps::CommonOptions opt;
    opt.n = 64;
    opt.t_end = 2.0;
    opt.dt_out = 0.1;
    opt.out = "out/kelvin-helmholtz";
    // The M6 quintic: with the cubic spline's larger E0 error (lattice noise)
    // the seeded mode barely grows at 64-128 across (M(1.5) = 0.011 against
    // 0.061 at n = 64 with the tp switches).
    opt.kernel = "quintic";
    apps::add_common_options(app, opt,
                             "particles across the box in the rho = 1 layers (equal masses, "
                             "about 1.5 n^2 in all)");
    bool mhd = false;
    double bx = 0.1;
    app.add_flag("--mhd", mhd, "magnetised run: uniform B = (bx, 0, 0), the MHD flags apply");
    app.add_option("--bx", bx, "B_x of the magnetised run (--mhd)")
        ->check(apps::finite_number())
        ->capture_default_str();
    apps::MhdOptions mopt;
    apps::add_mhd_options(app, mopt);
    apps::DissipationOptions dopt;
    apps::add_dissipation_options(app, dopt);
    app.callback([&] {
        apps::check_mhd_variant(app, mopt, mhd, "--bx");
        apps::check_dissipation(app, mhd);
        apps::check_memory(1.5 * opt.n * opt.n, 2, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        auto scene = apps::adiabatic_scene<2>(opt, kh::box(), kh::gamma);
        if (mhd) scene.mhd = apps::mhd_config_from(mopt);
        apps::apply_dissipation(scene, dopt);
        const double hfact = apps::hfact_from(opt);
        auto layers = kh::make_layers(opt.n, hfact, mhd ? std::optional<double>(bx) : std::nullopt);
        kh::equalise_pressure(layers, scene);
        engine::Simulation<2> sim(scene, std::move(layers));
        const std::string visc = opt.viscosity_switch;
        const std::string cond = scene.conductivity ? opt.conductivity_switch : "off";
        std::string label = "n = " + std::to_string(opt.n) + ", visc " + visc + ", cond " + cond;
        if (mhd)
            label += ", B_x = " + parameter(params, "bx", "") + ", resistivity " +
                     mopt.resistivity_switch;

        apps::Run<2> driver(opt, "sph-kelvin-helmholtz", params);
        driver.add_column("mode_amplitude", [](const engine::Simulation<2>& s) {
            return kh::mode_amplitude(s.particles());
        });
        // (t, M) at every step and at every output, from the driver so that
        // a restarted run has the whole history.
        auto history = [&driver] { return driver.history("mode_amplitude"); };
        auto at_outputs = [&driver] {
            nlohmann::json out = nlohmann::json::array();
            for (const auto& entry : driver.outputs())
                out.push_back({entry["time"], entry["mode_amplitude"]});
            return out;
        };
        const std::vector<double> targets{0.5, 1.0, 1.5, 2.0};
        std::vector<std::pair<double, double>> reached;
        const auto result = driver.execute(
            sim,
            [&](const auto& s, nlohmann::json& diag) {
                diag["viscosity_switch"] = visc;
                diag["conductivity_switch"] = cond;
                diag["mhd"] = mhd;
                if (mhd) {
                    diag["bx"] = bx;
                    diag["resistivity_switch"] = mopt.resistivity_switch;
                }
                diag["particle_mass"] = s.particles().col(engine::Field::mass)[0];
                const auto M_t = history();
                diag["mode_amplitude"] = at_outputs(); // [t, M] at each output
                diag["mode_amplitude_initial"] = M_t.front().second;
                nlohmann::json at = nlohmann::json::object();
                for (double t : targets)
                    if (t <= s.time() + 1e-9) {
                        const double M = interpolate(M_t, t);
                        reached.emplace_back(t, M);
                        at[time_key(t)] = M;
                    }
                diag["mode_amplitude_at"] = at;
                if (!mhd) { // |M(t) / M_McNally(t) - 1| where the run got that far
                    nlohmann::json err = nlohmann::json::object(), ref_M = err;
                    for (const auto& ref : kh::mcnally_reference)
                        if (const auto key = time_key(ref.time); at.contains(key)) {
                            err[key] = std::fabs(at[key].get<double>() / ref.M - 1.0);
                            ref_M[key] = ref.M;
                        }
                    diag["mode_amplitude_error_mcnally"] = err;
                    diag["mode_amplitude_mcnally"] = ref_M;
                    if (err.contains("1.5"))
                        diag["mode_amplitude_error_1.5"] = err["1.5"].get<double>();
                }
            },
            [&](const auto& s, nlohmann::json& entry) {
                const double M = kh::mode_amplitude(s.particles());
                entry["mode_amplitude"] = M;
            });
        if (result.exit_code != apps::exit_ok) return result.exit_code;
        std::string line;
        auto add = [&](double t, double M) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%sM(%g) = %.4g", line.empty() ? "" : ", ", t, M);
            line += buf;
        };
        const auto M_t = history();
        add(0.0, M_t.front().second);
        for (const auto& [t, M] : reached)
            add(t, M);
        if (reached.empty() || reached.back().first < sim.time() - 1e-9)
            add(sim.time(), M_t.back().second);
        std::printf("Kelvin-Helmholtz (%s): %s; wall %.1f s\n", label.c_str(), line.c_str(),
                    result.wall_seconds);
        if (!mhd && !reached.empty()) {
            std::string ref;
            for (const auto& r : kh::mcnally_reference)
                if (r.time <= reached.back().first + 1e-9) {
                    char buf[64];
                    std::snprintf(buf, sizeof buf, "%sM(%g) = %.4g", ref.empty() ? "" : ", ",
                                  r.time, r.M);
                    ref += buf;
                }
            if (!ref.empty())
                std::printf("McNally et al. (2012) reference, Pencil Code 4096^2: %s\n",
                            ref.c_str());
        }
        if (!opt.no_plot) {
            std::vector<std::string> args{"plot_kelvin_helmholtz.py",
                                          "--dir",
                                          opt.out,
                                          "--title",
                                          "Kelvin-Helmholtz, " + label,
                                          "--mode-png",
                                          opt.out + "/kh_mode_amplitude.png"};
            if (!mhd) { // the reference is for the hydro problem
                args.push_back("--reference");
                for (const auto& r : kh::mcnally_reference) {
                    char buf[64];
                    std::snprintf(buf, sizeof buf, "%g:%.5g", r.time, r.M);
                    args.push_back(buf);
                }
                args.insert(args.end(),
                            {"--reference-label", "McNally et al. 2012, Pencil Code 4096^2"});
            }
            args.insert(args.end(), {"--", opt.out});
            apps::plot(args);
        }
        return result.exit_code;
    });
}
