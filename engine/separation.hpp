// The closest pair of particles relative to their local spacing: the pairing
// (clumping) check of the stability suite. A lattice gives 1 in 1D and close
// to 1 in 2D and 3D; particles that pair (the cubic spline at high neighbour
// number, Dehnen & Aly 2012) drive it towards 0.
//
//   const auto c = engine::closest_pair(sim);    // after a step
//   if (c.ratio < 0.3) std::printf("ids %lld and %lld pair\n", c.id_a, c.id_b);
#pragma once

#include "engine/simulation.hpp"

#include <cstdint>
#include <limits>

namespace engine {

struct ClosestPair {
    // min over interacting pairs of r_ab / s_ab, with the local spacing
    // s_ab = (s_a + s_b) / 2 and s = h / hfact = (m / rho)^(1/d).
    double ratio = std::numeric_limits<double>::infinity();
    std::uint64_t id_a = 0, id_b = 0; // id_a < id_b when found()
    bool found() const { return ratio < std::numeric_limits<double>::infinity(); }
};

// Over the interaction lists of the last step (the same positions and h the
// forces used). The minimum is exact, so any thread count gives the same
// answer; ties go to the lower ids.
template <int Dim>
ClosestPair closest_pair(const Simulation<Dim>& sim);

// The fraction of particles whose nearest interacting neighbour is closer than
// `threshold` local spacings (the same measure as ClosestPair::ratio).
template <int Dim>
double paired_fraction(const Simulation<Dim>& sim, double threshold);

extern template double paired_fraction<1>(const Simulation<1>&, double);
extern template double paired_fraction<2>(const Simulation<2>&, double);
extern template double paired_fraction<3>(const Simulation<3>&, double);
extern template ClosestPair closest_pair<1>(const Simulation<1>&);
extern template ClosestPair closest_pair<2>(const Simulation<2>&);
extern template ClosestPair closest_pair<3>(const Simulation<3>&);

} // namespace engine
