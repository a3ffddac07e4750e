// Orszag-Tang vortex in 2D (docs/references.md): gamma = 5/3, B0 = 1/sqrt(4 pi),
// rho0 = 25/(36 pi), P0 = 5/(12 pi), periodic box [-0.5, 0.5]^2,
// v = (-sin 2 pi y, sin 2 pi x), B = B0 (-sin 2 pi y, sin 4 pi x) with x, y
// measured from the box corner.
#pragma once

#include "engine/simulation.hpp"

namespace apps::orszag_tang {

constexpr double gamma = 5.0 / 3.0;
// 2 P0 / B0^2 of the standard vortex; other values scale B0 (the stability map's
// field axis: the tensile instability sets in where the field dominates).
constexpr double standard_plasma_beta = 10.0 / 3.0;

engine::Box<2> box();
// n x n particles on a square lattice (equal masses, uniform density), with the
// field amplitude B0 = sqrt(2 P0 / plasma_beta).
engine::Particles<2> make_vortex(int n, double hfact, double plasma_beta = standard_plasma_beta);

// Initial energies per unit area from the analytic fields (docs/references.md).
struct Energies {
    double kinetic, magnetic, thermal;
};
Energies analytic_initial_energies(double plasma_beta = standard_plasma_beta);

// The fast speed sqrt(c_s^2 + B0^2 / rho0) of the initial state.
double fast_speed(double plasma_beta = standard_plasma_beta);

} // namespace apps::orszag_tang
