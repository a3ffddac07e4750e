// Cached neighbour lists, periodic images included, from a tree over runs of
// consecutive particles (fast when the store is sorted along a space-filling
// curve, correct in any order).
//
//   engine::NeighbourSearch<3> search(box);
//   engine::NeighbourLists lists = search.build(x, search_radius, n);
//   for (auto j : lists.of(i)) ...   // sorted, self excluded, symmetric
//
// A list holds every b with r_ab < max(r_s,a, r_s,b) (r_s the search radius,
// R h times a skin), so gather-form force loops that need both h_a and h_b
// see every interacting pair. Lists are sorted by index: a fixed summation
// order makes results bitwise independent of thread count.
#pragma once

#include "engine/uninitialised_vector.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace engine {

// A periodic box not longer than twice a particle's neighbour search radius
// (its kernel support at least): the initial conditions are too coarse for
// the smoothing length asked for. Bad input, not a numerical failure.
struct SupportExceedsBox : std::invalid_argument {
    SupportExceedsBox(int axis, double length, double radius);
    int axis;
    double length, radius;
};

template <int Dim>
struct Box {
    std::array<double, Dim> lo{}, hi{};
    std::array<bool, Dim> periodic{};
    double length(int d) const { return hi[d] - lo[d]; }
    std::array<double, Dim> periods() const {
        std::array<double, Dim> p{};
        for (int d = 0; d < Dim; ++d)
            p[d] = periodic[d] ? length(d) : 0.0;
        return p;
    }
};

// Throws SupportExceedsBox unless every periodic length exceeds 2 max(radius).
template <int Dim>
void check_box(const Box<Dim>& box, const double* radius, std::size_t n);

struct NeighbourLists {
    std::vector<std::uint64_t> offset;        // size n + 1
    UninitialisedVector<std::uint32_t> index; // filled in parallel: never zero-filled first
    std::span<const std::uint32_t> of(std::size_t i) const {
        return {index.data() + offset[i], index.data() + offset[i + 1]};
    }
    std::size_t count(std::size_t i) const { return offset[i + 1] - offset[i]; }
    std::size_t total() const { return index.size(); }
};

// Wall seconds of the phases of one search, and its number of leaves (more
// than n / 16 when the store is sorted along the curve: cells, not runs).
// merge: the KD-tree's symmetrisation; the chunk tree writes its lists in
// place and has none.
struct SearchProfile {
    double tree = 0, query = 0, merge = 0;
    std::size_t leaves = 0;
};

template <int Dim>
class NeighbourSearch {
public:
    explicit NeighbourSearch(Box<Dim> box) : box_(box) {}
    // x[d] points at n coordinates; radius[i] is particle i's search radius.
    // Parallel over leaves, and the same lists for any thread count.
    // Throws std::runtime_error when a periodic box is shorter than twice the
    // largest radius (the minimum image would be ambiguous).
    NeighbourLists build(const std::array<const double*, Dim>& x, const double* radius,
                         std::size_t n, SearchProfile* profile = nullptr) const;
    // The same into `out`, reusing its storage and this search's scratch
    // (one build at a time per NeighbourSearch).
    void build(const std::array<const double*, Dim>& x, const double* radius, std::size_t n,
               NeighbourLists& out, SearchProfile* profile = nullptr) const;

private:
    // Per leaf of a build: the leaves from it on (itself included) that hold
    // a neighbour of one of its particles, and for each one mask per own
    // particle (kLeafSize of them: bit k for that leaf's particle k).
    struct LeafTiles {
        UninitialisedVector<std::uint32_t> leaf, pairs; // pairs: set bits of the tile
        UninitialisedVector<std::uint16_t> rows;
    };
    Box<Dim> box_;
    // Scratch kept between builds, one build at a time:
    mutable std::vector<LeafTiles> tiles_;
    // An earlier leaf's tile with a later leaf: its masks, its first particle
    // and its number of pairs.
    struct LowerTile {
        const std::uint16_t* rows;
        std::uint32_t first, pairs;
    };
    mutable std::vector<std::uint64_t> lower_offset_; // per leaf: its range of lower_
    mutable UninitialisedVector<LowerTile> lower_;
    mutable std::vector<std::uint64_t> leaf_start_;  // per leaf: its lists' first entry
    mutable std::vector<std::uint64_t> key_scratch_; // Morton keys of the positions
};

} // namespace engine
