// Sod shock tube (docs/references.md): setup and diagnostics against the exact
// Riemann solution, used by the sph-sod app and its tests.
//
// The 1D tube is the shared periodic tube of apps/common/tube.hpp on
// [-1, 1); the 3D tube is a lattice version of it on [-0.5, 1.5) x w x w.
#pragma once

#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace apps::sod {

struct SodConfig {
    double gamma = 1.4;
    int n = 800; // particles per unit length in the left (dense) state
    double rho_left = 1.0, p_left = 1.0, rho_right = 0.125, p_right = 0.1;
};

// Throws std::invalid_argument naming the parameter when the setup is impossible.
engine::Particles<1> make_tube_1d(const SodConfig& cfg, double hfact);
engine::Particles<3> make_tube_3d(const SodConfig& cfg, double hfact);
template <int Dim>
engine::Box<Dim> tube_box(const SodConfig& cfg);

struct SodErrors {
    double rho = 0, vx = 0, P = 0, u = 0;
    std::size_t particles = 0; // in the comparison window
};

// Mean absolute error over particles with x in [-0.5, 0.5] at the current time.
template <int Dim>
SodErrors l1_errors(const engine::Simulation<Dim>& sim, const SodConfig& cfg);

// Writes DIR/profiles.csv (particles) and DIR/exact.csv (fine grid).
template <int Dim>
void write_profiles(const std::string& dir, const engine::Simulation<Dim>& sim,
                    const SodConfig& cfg);

} // namespace apps::sod
