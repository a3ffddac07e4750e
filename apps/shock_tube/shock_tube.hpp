// A single shock of a chosen Mach number, hydro or with a transverse field of
// a chosen plasma beta: the scene of the stability map (bench/stability-map).
//
// The pre-shock gas (rho = 1, P = 1, gamma = 5/3, at rest, B = (0, B_y, 0)
// with beta = 2 P / B_y^2) fills x > 0; x < 0 holds the post-shock state of a
// shock moving right at M times the fast speed sqrt(c_s^2 + v_A^2), from the
// perpendicular-shock jump conditions (mass, momentum with B^2/2, energy with
// the Poynting flux, B / rho frozen). The exact solution is that one shock,
// at x = M c_f t. The tube is periodic on [-L, L) (L = 1); the reversed
// problem at the seam stays outside the window [-0.5, 0.5] until t_end =
// 0.4 / (M c_f). Particles sit on one spacing 1/n in both states, with masses
// rho dx^d (unequal), in 1D or as a 2D slab 16 spacings wide.
//
//   apps::shock_tube::ShockConfig cfg;  cfg.mach = 10;  cfg.beta = 1e-4;
//   const auto jump = apps::shock_tube::solve_jump(cfg);   // rho2 / rho1 = jump.compression
#pragma once

#include "engine/simulation.hpp"

#include <optional>

namespace apps::shock_tube {

constexpr double gamma = 5.0 / 3.0;
constexpr double half_length = 1.0;

struct ShockConfig {
    double mach = 10;           // shock speed over the pre-shock fast speed
    std::optional<double> beta; // the pre-shock plasma beta; none: hydro
    int n = 200;                // particles per unit length
    // 2D: random shifts in [-p/2, p/2) spacings, which break the slab's
    // symmetry in y so that div B errors can appear.
    double perturbation = 0;
};

struct Jump {
    double compression = 1; // rho2 / rho1
    double pressure = 1;    // P2 (P1 = 1)
    double velocity = 0;    // post-shock gas velocity in the lab
    double shock_speed = 0; // M c_f
    double b_upstream = 0, b_downstream = 0;
};

// Bisection on the energy flux residual for r in (1, (gamma + 1) / (gamma - 1));
// throws std::invalid_argument for mach <= 1.
Jump solve_jump(const ShockConfig& cfg);

template <int Dim>
engine::Box<Dim> box(const ShockConfig& cfg);

template <int Dim>
engine::Particles<Dim> make_shock(const ShockConfig& cfg, double hfact);

struct ShockFigures {
    double l1_density = 0;    // mean abs(rho - rho_exact) over x in [-0.5, 0.5], over rho2
    double plateau_error = 0; // mean rho over [x_s - 0.3, x_s - 0.1] against rho2 (relative)
    double overshoot = 0;     // max rho in the window over rho2, minus 1 (ringing)
};

template <int Dim>
ShockFigures measure(const engine::Particles<Dim>& p, double t, const ShockConfig& cfg);

} // namespace apps::shock_tube
