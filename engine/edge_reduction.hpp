// The step graph's edges less those implied by others: u -> v is dropped when
// v also waits for some w that waits for u, directly or not. Each node then
// signals fewer successors per step (in the graph schedule each edge is a
// message; 12-26 per node in bench_step's boxes, half of them implied), while
// every node still waits for exactly the nodes it waited for before, so the
// results and the spans are the same.
//
//   const auto wired = engine::without_implied_edges(edges, stages, blocks);
#pragma once

#include "engine/critical_path.hpp"

#include <cstddef>
#include <vector>

namespace engine {

// `edges` go from an earlier stage to a later one (NodeEdge); nodes are
// (stage, block) with stage < stages and block < blocks. The kept edges come
// in the order of `edges`. Throws std::invalid_argument for an edge outside
// the nodes or not forward in stage order.
std::vector<NodeEdge> without_implied_edges(const std::vector<NodeEdge>& edges, std::size_t stages,
                                            std::size_t blocks);

} // namespace engine
