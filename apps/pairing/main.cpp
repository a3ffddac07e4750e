// sph-pairing: the pairing test (Dehnen & Aly 2012): a perturbed lattice at
// rest; at high neighbour number the cubic spline pairs, Wendland kernels
// must not (docs/references.md, "Stability cases").
//
//   sph-pairing --kernel cubic --hfact 1.5           # ~113 neighbours: pairs
//   sph-pairing --kernel wendland-c4 --hfact 1.5     # the same neighbour number: no pairs
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/pairing/pairing.hpp"
#include "engine/separation.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace {
namespace pairing = apps::pairing;
}

int main(int argc, char** argv) {
    CLI::App app{"sph-pairing: the pairing instability on a perturbed lattice at rest (Dehnen & "
                 "Aly 2012; docs/references.md)"};
    apps::CommonOptions opt;
    opt.n = 16;
    opt.t_end = 2.0;
    opt.dt_out = 0.5;
    opt.out = "out/pairing";
    opt.hfact = 1.5;
    apps::add_common_options(app, opt, "particles per side of the periodic unit box (n^3 in all)");
    double amplitude = 0.2;
    std::uint64_t seed = 1;
    app.add_option("--perturbation", amplitude,
                   "random displacement of each lattice site, in [-p/2, p/2) spacings per axis")
        ->check(apps::finite_range(0, 1, apps::open_high))
        ->capture_default_str();
    app.add_option("--seed", seed, "seed of the displacements")->capture_default_str();
    app.callback([&] {
        if (opt.n < 8)
            throw std::invalid_argument("--n: " + std::to_string(opt.n) +
                                        " is too small; use at least 8");
        apps::check_memory(std::pow(static_cast<double>(opt.n), 3), 3, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        const double hfact = apps::hfact_from(opt);
        auto scene = apps::adiabatic_scene<3>(opt, pairing::box(), pairing::gamma);
        engine::Simulation<3> sim(scene,
                                  pairing::make_perturbed_lattice(opt.n, hfact, amplitude, seed));
        const double radius = physics::kernel_radius(scene.numerics.kernel);
        const double neighbours = 4.0 / 3.0 * std::numbers::pi * std::pow(radius * hfact, 3);
        apps::Run<3> driver(opt, "sph-pairing", params);
        driver.add_column("paired_fraction", [](const engine::Simulation<3>& s) {
            return engine::paired_fraction(s, pairing::paired_below);
        });
        const auto result = driver.execute(
            sim,
            [&](const auto& s, nlohmann::json& diag) {
                const double f = engine::paired_fraction(s, pairing::paired_below);
                const auto c = engine::closest_pair(s);
                diag["paired_fraction"] = f;
                diag["paired_below"] = pairing::paired_below;
                diag["neighbours_nominal"] = neighbours;
                diag["closest_pair_over_spacing"] = c.ratio;
                std::printf("pairing (%s, hfact %.3g, ~%.0f neighbours, %d^3) at t = %.3g: "
                            "%.2f %% of the particles paired (closer than %.2g spacings), "
                            "closest pair %.3f spacings\n",
                            opt.kernel.c_str(), hfact, neighbours, opt.n, s.time(), 100 * f,
                            pairing::paired_below, c.ratio);
            },
            [](const auto& s, nlohmann::json& entry) {
                entry["paired_fraction"] = engine::paired_fraction(s, pairing::paired_below);
            });
        return result.exit_code;
    });
}
