// Neighbour maintenance: Morton sort into blocks, cached lists with a skin,
// the block halos the step graph is wired from, and the validity test that
// decides when to rebuild.
//
//   engine::NeighbourMaintenance<3> nm(box, kernel_radius, skin, block_size);
//   nm.rebuild(particles);               // sorts particles, builds lists and halos
//   if (!nm.valid(particles)) nm.rebuild(particles);
//   nm.compact(first, last, x, h, wrap); // after the density solve: the interacting pairs
//
// Two lists per particle: the candidates (every b within the search radius,
// skin included), which the density solve walks because h is still moving,
// and the interactions, the candidates with r_ab < R max(h_a, h_b) once h is
// known, which every later walk uses. A larger skin then costs the density
// solve alone, not every loop.
#pragma once

#include "engine/neighbours.hpp"
#include "engine/particles.hpp"
#include "engine/step_graph.hpp"
#include "physics/periodic.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace engine {

// Wall seconds of each phase of the last rebuild, for benchmarks and the
// timing table.
struct RebuildProfile {
    double sort = 0, permute = 0, search = 0, halos = 0;
    SearchProfile search_phases; // tree and query inside `search`
    double total() const { return sort + permute + search + halos; }
};

// A view of the interaction lists (NeighbourMaintenance::interactions()).
struct InteractionLists {
    const std::uint64_t* offset;
    const std::uint32_t* index;
    const std::uint32_t* count;
    std::span<const std::uint32_t> of(std::size_t i) const { return {index + offset[i], count[i]}; }
};

template <int Dim>
class NeighbourMaintenance {
public:
    NeighbourMaintenance(Box<Dim> box, double kernel_radius, double skin, std::size_t block_size);

    // Sorts p along the space-filling curve (ties by id), then builds the
    // lists with search radius R h (1 + skin) and each block's halo.
    void rebuild(Particles<Dim>& p);
    // Rebuilds the lists a checkpoint recorded, from the positions and search
    // radii of their last build (no sort: the store is already in that order),
    // so that a restarted run walks exactly the same neighbours.
    void restore(const Particles<Dim>& p, const std::array<std::vector<double>, Dim>& x_build,
                 std::vector<double> search_radius);
    const std::array<std::vector<double>, Dim>& build_positions() const { return x_build_; }
    const std::vector<double>& search_radii() const { return search_radius_; }

    // False when some h or drift may have moved a neighbour outside the lists;
    // also updates dmax, the largest drift since the build. Reads only the
    // blocks touched since the last call (every block after a build); lag[b]
    // (empty: none) bounds how far block b's particles have moved since their
    // positions were written (engine/lazy_drift.hpp), so that the test sees
    // every particle at the present time.
    bool valid(const Particles<Dim>& p, std::span<const double> lag = {});
    // These blocks' positions or smoothing lengths changed: the next valid() reads them.
    void touch(std::span<const std::uint32_t> blocks);
    void touch_all() { std::fill(stale_.begin(), stale_.end(), 1); }

    const NeighbourLists& lists() const { return lists_; }
    // Compacts the candidate lists of particles [first, last) to the pairs
    // with r_ab^2 < (R max(h_a, h_b))^2, slightly widened so that every walk's
    // own support test (q < R or r^2 < R^2 h^2) sees a superset of its pairs.
    void compact(std::size_t first, std::size_t last, const std::array<const double*, Dim>& x,
                 const double* h, const physics::PeriodicWrap<Dim>& wrap);
    // The same for the listed particles (ascending) alone: the other rows keep
    // what they held (individual timesteps compact the active particles only).
    void compact(std::span<const std::uint32_t> particles, const std::array<const double*, Dim>& x,
                 const double* h, const physics::PeriodicWrap<Dim>& wrap);
    // Every particle, at its present position and h (after a restore).
    void compact_all(const Particles<Dim>& p);
    // Interaction list of particle i: interaction_index() + lists().offset[i],
    // interaction_count()[i] entries, sorted. Valid after compact() for i
    // (empty after a rebuild until then; with individual timesteps an
    // inactive particle's may be from its last step, so only the active
    // particles' lists are read within a cycle).
    const std::uint32_t* interaction_index() const { return interaction_index_.data(); }
    const std::uint32_t* interaction_count() const { return interaction_count_.data(); }
    // The same as lists: the kernel neighbours, symmetric (b in a's list
    // exactly when a is in b's).
    InteractionLists interactions() const {
        return {lists_.offset.data(), interaction_index_.data(), interaction_count_.data()};
    }
    const RebuildProfile& last_profile() const { return profile_; }
    const BlockHalos& halos() const { return halos_; }
    const double* search_radius() const { return search_radius_.data(); }
    double dmax() const { return dmax_; }
    bool built() const { return !lists_.offset.empty(); }
    std::size_t block_size() const { return block_size_; }
    std::size_t block_count(std::size_t n) const { return (n + block_size_ - 1) / block_size_; }

private:
    void build_lists(std::size_t n); // from x_build_ and search_radius_

    Box<Dim> box_;
    double kernel_radius_, skin_;
    std::size_t block_size_;
    NeighbourSearch<Dim> search_;
    NeighbourLists lists_;
    UninitialisedVector<std::uint32_t> interaction_index_; // written by compact() in parallel
    std::vector<std::uint32_t> interaction_count_;
    std::vector<std::uint64_t> sort_key_; // scratch kept between rebuilds
    std::vector<std::uint32_t> sort_order_;
    BlockHalos halos_;
    std::vector<double> search_radius_;
    std::array<std::vector<double>, Dim> x_build_;
    double dmax_ = 0;
    // Per block, as the last valid() found them: the largest squared drift
    // since the build, the largest R h 1.03 - search radius, and whether
    // they must be read again.
    std::vector<double> block_drift2_, block_need_;
    std::vector<char> stale_;
    RebuildProfile profile_;
};

extern template class NeighbourMaintenance<1>;
extern template class NeighbourMaintenance<2>;
extern template class NeighbourMaintenance<3>;

} // namespace engine
