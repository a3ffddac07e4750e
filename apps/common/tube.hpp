// One-dimensional Riemann-problem tubes with equal-mass particles, shared by
// the shock-tube apps (Sod, Brio-Wu, Ryu-Jones).
//
// The tube is periodic on x in [-0.5, 1.5): the left state fills [-0.5, 0)
// and [1, 1.5), the right state [0, 1). The waves from x = 0 are compared on
// [-0.5, 0.5] while their mirror images from x = 1 stay out of that window
// (the trick of SWIFT's periodic shock-tube boxes).
//
//   apps::TubeConfig cfg{.left = {1, 1, {}, {0.75, 1, 0}}, .right = {...}, .gamma = 2};
//   engine::Particles<1> p = apps::make_tube_1d(cfg, 800, 1.2, /*mhd=*/true);
#pragma once

#include "engine/neighbours.hpp"
#include "engine/particles.hpp"

#include <array>
#include <string>
#include <vector>

namespace apps {

struct TubeState {
    double rho = 1, P = 1;
    std::array<double, 3> v{}, B{};
};

struct TubeConfig {
    TubeState left, right;
    double gamma = 1.4;
};

inline engine::Box<1> tube_box_1d() {
    return {{-0.5}, {1.5}, {true}};
}

// n: particles per unit length in the left state. Throws std::invalid_argument
// naming --n or --gamma when the setup is impossible.
engine::Particles<1> make_tube_1d(const TubeConfig& cfg, int n, double hfact, bool mhd);

// Mean of a particle field over x in [x0, x1] (a plateau measurement).
struct Plateau {
    double x0, x1;
    double mean = 0;
    std::size_t count = 0;
};
Plateau plateau_mean(const engine::Particles<1>& p, engine::Field f, int component, double x0,
                     double x1);

// Writes x followed by the named columns for every particle in [-0.5, 0.5].
void write_tube_csv(const std::string& path, const engine::Particles<1>& p,
                    const std::vector<std::pair<std::string, std::pair<engine::Field, int>>>& cols);

} // namespace apps
