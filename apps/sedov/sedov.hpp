// The Sedov-Taylor blast in 3D (docs/references.md, "Stability cases"): energy E
// deposited with the kernel around the origin of a cold uniform gas in a
// periodic unit box, gamma = 5/3. The shock follows the similarity solution
// R(t) = xi0 (E t^2 / rho0)^(1/5), xi0 = 1.1517, with the strong-shock density
// jump (gamma + 1) / (gamma - 1) = 4 behind it and the similarity profile
// inside (physics/exact/sedov_taylor.hpp).
//
//   apps::sedov::SedovConfig cfg;  cfg.n = 32;
//   engine::Simulation<3> sim(scene, apps::sedov::make_blast(cfg, 1.2));
//   ... step to t ...
//   const auto f = apps::sedov::measure(sim.particles(), sim.time(), cfg);
#pragma once

#include "engine/simulation.hpp"
#include "physics/exact/sedov_taylor.hpp"

#include <optional>
#include <string>

namespace apps::sedov {

constexpr double gamma = 5.0 / 3.0;
constexpr double rho0 = 1.0;
constexpr double xi0 = 1.1517; // gamma = 5/3, 3D (docs/references.md)
constexpr double density_jump = (gamma + 1) / (gamma - 1);

struct SedovConfig {
    int n = 32;          // particles per side of the unit box (cubic lattice)
    double energy = 1.0; // E, deposited at t = 0
    double p0 = 1e-5;    // ambient pressure ("P ~ 0": the shock Mach number is ~ 700 at t = 0.05)
    std::optional<double> bx; // a uniform B_x (the weak-field variant), or none
};

engine::Box<3> box(); // [-0.5, 0.5)^3, periodic

// n^3 equal masses on a cubic lattice (the origin on a cell corner) at rest,
// u = p0 / ((gamma - 1) rho0), plus E shared as m_i u_i = E W(r_i, h0) / sum_j
// W(r_j, h0) with h0 = hfact / n and the cubic spline's shape (support 2 h0:
// about 60 particles hold the energy, not one).
engine::Particles<3> make_blast(const SedovConfig& cfg, double hfact);

// The similarity solution for gamma = 5/3 (tabulated once).
const physics::exact::SedovTaylor& similarity_solution();

// R(t) of the similarity solution.
double shock_radius(double t, double energy);

struct BlastFigures {
    double shock_radius = 0;       // where the binned density peaks
    double shock_radius_exact = 0; // R(t)
    double peak_density = 0;       // the binned peak (the strong-shock limit is 4)
    double bin_width = 0;          // half the initial spacing
    // The whole profile: int |rho - rho_exact(r)| dV / int rho_exact dV over
    // the sphere r < 0.5 (the particle volumes m / rho), rho_exact the
    // similarity solution (rho0 ahead of the shock).
    double density_l1 = 0;
};

// Mass-weighted radial density bins of width dx / 2; the shock is the bin of
// highest density.
BlastFigures measure(const engine::Particles<3>& p, double t, const SedovConfig& cfg);

// DIR/profile.csv (r, rho, P, v_r per particle) and DIR/exact.csv (the
// similarity solution's rho, P and v_r on a fine radial grid).
void write_profile(const std::string& dir, const engine::Particles<3>& p, double t,
                   const SedovConfig& cfg);

} // namespace apps::sedov
