// Power-of-two timestep bins: what individual timesteps make of one step's
// per-particle limits. Particle i's bin is its level L_i, the largest with
// dt_min 2^L_i <= dt_i (dt_min the smallest dt_i), lowered until no
// particle's step is more than 2^gap above a neighbour's (the limiter of
// Saitoh & Makino 2009, gap 2: a factor 4), so that a particle is never
// asleep while a neighbour's state changes on a much shorter clock.
//
//   auto bins = engine::timestep_bins(plan.particle_dt(), maintenance.interactions());
//   bins.histogram();       // particles per level, level 0 the smallest step
//   bins.update_fraction(); // updates with individual steps / with global ones
//
// With global steps, these bins say what individual steps would save
// (--timestep-bins); with individual steps, each cycle of the hierarchy takes
// its particles' first steps from them (engine/timestep_hierarchy.hpp,
// docs/design.md section 3.1).
#pragma once

#include "engine/neighbour_maintenance.hpp"
#include "engine/neighbours.hpp"
#include "engine/step_graph.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace engine {

struct TimestepBins {
    static constexpr int max_level = 30; // a spread of 2^30 in dt is clipped here
    static constexpr int limiter_gap = 2;
    double dt_min = 0; // the step of level 0
    std::vector<std::uint8_t> level;

    // Particles per level, from level 0 to the highest present.
    std::vector<std::size_t> histogram() const;
    // Particle updates per unit time with individual steps over those with
    // one global step dt_min: sum_i 2^-L_i / N (1: nothing to gain).
    double update_fraction() const;
};

// Blocks of `size` consecutive particles and the blocks holding each one's
// neighbours (engine/step_graph.hpp): the limiter then skips the particles
// no neighbour can lower. No halos: every particle is looked at.
struct BlockLayout {
    std::size_t size = 0;
    const BlockHalos* halos = nullptr;
};

// dt: each particle's largest allowed step (finite or infinite, > 0);
// lists: its neighbours, symmetric (j in i's list exactly when i is in j's).
// The result is the same for any thread count.
TimestepBins timestep_bins(std::span<const double> dt, const NeighbourLists& lists,
                           const BlockLayout& blocks = {});
TimestepBins timestep_bins(std::span<const double> dt, const InteractionLists& lists,
                           const BlockLayout& blocks = {});
// The limiter alone, on levels where one more is twice the step: lowers
// each until no particle is more than limiter_gap levels above a neighbour.
void limit_levels(std::vector<std::uint8_t>& level, const InteractionLists& lists,
                  const BlockLayout& blocks = {});

} // namespace engine
