// A static overdense sphere in pressure equilibrium (docs/references.md,
// "Stability cases", density contrast): a sphere of radius 0.1 and density
// `contrast` (1000 by default) at rest in a rho = 1 periodic unit box, P = 1
// everywhere, gamma = 5/3, equal masses (the sphere's lattice is contrast^(1/3)
// times finer). Nothing should move: what the run measures is how well the
// h iteration and the pressure forces cope with a 1000:1 jump in one
// smoothing length.
//
//   engine::Simulation<3> sim(scene, apps::dense_sphere::make_sphere(cfg, 1.2));
//   const auto f = apps::dense_sphere::measure(sim);
#pragma once

#include "engine/simulation.hpp"

namespace apps::dense_sphere {

constexpr double gamma = 5.0 / 3.0;
constexpr double pressure = 1.0;

struct SphereConfig {
    int n = 16;             // background particles per side
    double contrast = 1000; // rho inside / rho outside; a perfect cube of an integer
    double radius = 0.1;
};

engine::Box<3> box(); // [-0.5, 0.5)^3, periodic

// Background cubic lattice with the sphere cut out, and a lattice
// contrast^(1/3) times finer inside the sphere; u = P / ((gamma - 1) rho).
// Throws std::invalid_argument when contrast^(1/3) is not an integer.
engine::Particles<3> make_sphere(const SphereConfig& cfg, double hfact);

struct SphereFigures {
    double pressure_error_max = 0;  // max abs(P / P0 - 1) over all particles
    double pressure_error_mean = 0; // mass-weighted mean of the same
    double velocity_max = 0;        // max abs(v), against the outside sound speed
    std::size_t neighbours_min = 0, neighbours_max = 0; // interacting pairs per particle
    double radius = 0; // mass-weighted rms radius of the dense particles, sqrt(5/3)-scaled
};

// After a step; the dense particles are those with initial density above
// the geometric mean, told apart by id (the first ids are the sphere's).
SphereFigures measure(const engine::Simulation<3>& sim, const SphereConfig& cfg);

} // namespace apps::dense_sphere
