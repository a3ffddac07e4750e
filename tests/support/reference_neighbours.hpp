// Reference neighbour searches, outside the engine: nanoflann's KD-tree with
// periodic images (the engine's first search, kept for the tests and the
// rebuild benchmark) and an O(n^2) scan, with engine::NeighbourSearch's semantics.
//
//   auto ref = testing_support::brute_force_neighbours<3>(box, x, radius, n);
//   EXPECT_EQ(lists.index, ref.index);
#pragma once

#include "engine/neighbours.hpp"

#include <array>
#include <cstddef>

namespace testing_support {

template <int Dim>
engine::NeighbourLists
kdtree_neighbours(const engine::Box<Dim>& box, const std::array<const double*, Dim>& x,
                  const double* radius, std::size_t n, engine::SearchProfile* profile = nullptr);

template <int Dim>
engine::NeighbourLists brute_force_neighbours(const engine::Box<Dim>& box,
                                              const std::array<const double*, Dim>& x,
                                              const double* radius, std::size_t n);

} // namespace testing_support
