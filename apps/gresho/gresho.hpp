// The Gresho-Chan vortex in 2D (docs/references.md, "Stability cases"): a
// stationary vortex in which pressure balances the centrifugal force, so any
// change of v_phi is numerical: the viscosity a switch fails to turn off, and
// the noise of a disordering lattice. rho = 1, gamma = 5/3, periodic unit box.
//
//   engine::Simulation<2> sim(scene, apps::gresho::make_vortex(64, 1.2));
//   ... step to t = 1 ...
//   double l1 = apps::gresho::l1_vphi(sim.particles());
#pragma once

#include "engine/simulation.hpp"

#include <string>

namespace apps::gresho {

constexpr double gamma = 5.0 / 3.0;
constexpr double rho0 = 1.0;

engine::Box<2> box(); // [-0.5, 0.5)^2, periodic

// The exact (initial and for all time) profiles.
double v_phi(double r);
double pressure(double r);

// n x n equal masses on a square lattice (cell-centred), v = v_phi(r) phi_hat,
// u = P(r) / ((gamma - 1) rho0).
engine::Particles<2> make_vortex(int n, double hfact);

// Mass-weighted mean |v_phi,i - v_phi(r_i)| over the particles with r < 0.5
// (the vortex and a ring of the still gas around it).
double l1_vphi(const engine::Particles<2>& p);

// DIR/profile.csv (r, v_phi, P per particle) and DIR/exact.csv.
void write_profile(const std::string& dir, const engine::Particles<2>& p);

} // namespace apps::gresho
