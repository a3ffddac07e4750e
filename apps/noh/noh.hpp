// The Noh (1987) implosion in 2D (docs/references.md, "Stability cases"): a cold
// disc of unit density flowing in at unit speed, v = -r_hat, gamma = 5/3.
// A shock moves out at 1/3; behind it the gas is at rest at density
// rho0 ((gamma + 1) / (gamma - 1))^2 = 16, ahead of it the infall compresses
// the gas to rho0 (1 + t / r). SPH heats the gas at the centre (wall heating),
// which shows as a density dip there.
//
//   apps::noh::NohConfig cfg;  cfg.n = 50;
//   engine::Simulation<2> sim(scene, apps::noh::make_disc(cfg, 1.2));
//   ... step to t ...
//   const auto f = apps::noh::measure(sim.particles(), sim.time(), cfg);
#pragma once

#include "engine/simulation.hpp"

#include <optional>
#include <string>

namespace apps::noh {

constexpr double gamma = 5.0 / 3.0;
constexpr double rho0 = 1.0;
constexpr double shock_speed = 1.0 / 3.0;
constexpr double post_shock_density = rho0 * 16.0; // ((gamma + 1) / (gamma - 1))^2

struct NohConfig {
    int n = 50;               // particles per unit length (square lattice)
    double radius = 1.0;      // of the initial disc
    double u0 = 1e-6;         // internal energy of the cold gas ("P ~ 0")
    std::optional<double> bx; // a uniform B_x (the weak-field variant), or none
};

// Not periodic: the disc's edge is free (it falls in at unit speed, so it
// stays inside the box); the box leaves a margin of 10 %.
engine::Box<2> box(const NohConfig& cfg);

// A square lattice of spacing 1/n clipped to r < radius (no particle at r = 0),
// equal masses rho0 / n^2, v = -r_hat.
engine::Particles<2> make_disc(const NohConfig& cfg, double hfact);

// The exact density at radius r and time t.
double exact_density(double r, double t);

struct ImplosionFigures {
    double shock_radius = 0;       // outermost bin with rho above (16 + 4) / 2
    double shock_radius_exact = 0; // t / 3
    double post_shock_density = 0; // mass-weighted mean over 0.5 R_s < r < 0.8 R_s
    // mean |rho / (1 + t/r) - 1| over 1.25 R_s < r < edge - 4 / n (the free
    // edge, at 1 - t, lacks neighbours outside: about two smoothing lengths
    // of the compressed infall are left out)
    double pre_shock_error = 0;
    double centre_density = 0; // mass-weighted mean over r < R_s / 4 (wall heating)
    double dip_width = 0;      // radius of the first bin with rho >= 0.9 x 16
};

ImplosionFigures measure(const engine::Particles<2>& p, double t, const NohConfig& cfg);

// DIR/profile.csv (r, rho, P, v_r per particle) and DIR/exact.csv.
void write_profile(const std::string& dir, const engine::Particles<2>& p, double t,
                   const NohConfig& cfg);

} // namespace apps::noh
