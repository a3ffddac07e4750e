// One-dimensional Riemann-problem tubes with equal-mass particles, shared by
// the shock-tube apps (Sod, Brio-Wu, Ryu-Jones).
//
// The tube is periodic on x in [-L, L): the left state fills [-L, 0), the
// right state [0, L). The waves from x = 0 are compared on [-0.5, 0.5] while
// those of the reversed problem at the periodic seam x = +-L stay out of that
// window (the trick of SWIFT's periodic shock-tube boxes); L = 1 suits Sod and
// Brio-Wu, faster tubes take L = 2.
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
    double half_length = 1.0; // L
};

inline engine::Box<1> tube_box_1d(double half_length = 1.0) {
    return {{-half_length}, {half_length}, {true}};
}

// n: particles per unit length in the left state; the right state gets
// n rho_R / rho_L per unit length (equal masses). Both n L and
// n (rho_R / rho_L) L must be whole numbers, so that both densities are
// exact: a rounded count would change the problem (Sod at n = 100 would run
// rho_R = 0.130, not 0.125). Throws std::invalid_argument naming --n (with the
// nearest valid values) or --gamma when the setup is impossible.
engine::Particles<1> make_tube_1d(const TubeConfig& cfg, int n, double hfact, bool mhd);

// Whether n fits the tube exactly, and the particle counts of each half.
struct TubeFit {
    bool ok = false;
    int n_left = 0, n_right = 0;
};
TubeFit tube_fit(const TubeConfig& cfg, long long n);
// Throws the message make_tube_1d gives for an n that does not fit.
void check_tube_n(const TubeConfig& cfg, int n);
// The nearest valid n below and above n (either may be missing).
std::vector<int> valid_tube_n(const TubeConfig& cfg, int n);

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
