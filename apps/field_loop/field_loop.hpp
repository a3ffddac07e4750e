// Field-loop advection in 2D (Gardiner & Stone 2005; docs/references.md,
// "Stability cases"): a weak loop of field, |B| = A0 = 1e-3 for r < R = 0.3
// and exactly 0 outside, carried by a uniform flow v = (2, 1) through the
// periodic box [-1, 1] x [-0.5, 0.5] (one crossing per unit time), rho = 1,
// P = 1, gamma = 5/3. Ideally the loop returns unchanged after each
// crossing; what is lost is numerical. The field spans |B| = 1e-3 to exactly
// 0, the case a switch that divides by |B| (tp13) must survive.
//
//   engine::Simulation<2> sim(scene, apps::field_loop::make_loop(64, 1.2));
//   ... step to t = 2 ...
//   double kept = sim.diagnostics()["magnetic"] / e_mag0;
#pragma once

#include "engine/simulation.hpp"

namespace apps::field_loop {

constexpr double gamma = 5.0 / 3.0;
constexpr double rho0 = 1.0, pressure = 1.0;
constexpr double vx = 2.0, vy = 1.0;
constexpr double a0 = 1e-3, radius = 0.3;

engine::Box<2> box(); // [-1, 1) x [-0.5, 0.5), periodic

// B = curl(A_z z_hat) with A_z = a0 (R - r) for r < R, 0 beyond.
std::array<double, 2> field(double x, double y);

// 2n x n equal masses on a cell-centred square lattice (spacing 1/n), the
// uniform flow with v_z = 0, u = P / ((gamma - 1) rho0), B from field().
engine::Particles<2> make_loop(int n, double hfact);

// E_mag of the analytic loop: pi R^2 a0^2 / 2.
double magnetic_energy_exact();

} // namespace apps::field_loop
