// The pairing test (Dehnen & Aly 2012; docs/references.md, "Stability cases"): a
// uniform gas at rest on a perturbed cubic lattice, periodic unit box, rho = 1,
// P = 1, gamma = 5/3. Beyond about 60 neighbours (hfact >~ 1.3) the cubic
// spline's pairing instability makes particles clump in twos; the Wendland
// kernels do not pair at any neighbour number.
//
//   engine::Simulation<3> sim(scene, apps::pairing::make_perturbed_lattice(16, 1.5, 0.2, 1));
//   ... step to t = 2 ...
//   double f = engine::paired_fraction(sim, 0.5);
#pragma once

#include "engine/simulation.hpp"

#include <cstdint>

namespace apps::pairing {

constexpr double gamma = 5.0 / 3.0;
constexpr double rho0 = 1.0, pressure = 1.0;
// A pair closer than half the local spacing has clumped: a lattice, even
// perturbed by 20 %, keeps every nearest neighbour beyond 0.6 of it.
constexpr double paired_below = 0.5;

engine::Box<3> box(); // [0, 1)^3, periodic

// n^3 equal masses, each displaced from its lattice site by a uniform random
// amount in [-amplitude/2, amplitude/2) spacings per axis (seeded), at rest.
engine::Particles<3> make_perturbed_lattice(int n, double hfact, double amplitude,
                                            std::uint64_t seed);

} // namespace apps::pairing
