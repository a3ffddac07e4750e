#include "engine/edge_reduction.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace engine {

std::vector<NodeEdge> without_implied_edges(const std::vector<NodeEdge>& edges, std::size_t stages,
                                            std::size_t blocks) {
    const std::size_t nodes = stages * blocks;
    auto node = [&](std::uint32_t s, std::uint32_t b) { return std::size_t(s) * blocks + b; };
    std::vector<std::vector<std::size_t>> into(nodes); // edge indices into each node
    for (std::size_t k = 0; k < edges.size(); ++k) {
        const NodeEdge& e = edges[k];
        if (e.from_stage >= e.to_stage || e.to_stage >= stages || e.from_block >= blocks ||
            e.to_block >= blocks)
            throw std::invalid_argument("step graph edge " + std::to_string(k) +
                                        " is outside the nodes or not forward in stage order");
        into[node(e.to_stage, e.to_block)].push_back(k);
    }
    // Ancestors of every node as bit rows, filled in stage order (a topological
    // order: edges only go forward). An edge u -> v is implied when u is an
    // ancestor of one of v's direct predecessors.
    const std::size_t words = (nodes + 63) / 64;
    std::vector<std::uint64_t> ancestors(nodes * words, 0);
    auto row = [&](std::size_t n) { return ancestors.data() + n * words; };
    auto has = [&](std::size_t n, std::size_t a) { return (row(n)[a / 64] >> (a % 64)) & 1u; };
    std::vector<char> keep(edges.size(), 0);
    for (std::size_t v = 0; v < nodes; ++v) {
        std::uint64_t* mine = row(v);
        for (std::size_t k : into[v]) { // the ancestors through each predecessor
            const std::uint64_t* theirs = row(node(edges[k].from_stage, edges[k].from_block));
            for (std::size_t w = 0; w < words; ++w)
                mine[w] |= theirs[w];
        }
        for (std::size_t k : into[v]) {
            const std::size_t u = node(edges[k].from_stage, edges[k].from_block);
            keep[k] = !has(v, u);
        }
        for (std::size_t k : into[v]) {
            const std::size_t u = node(edges[k].from_stage, edges[k].from_block);
            mine[u / 64] |= std::uint64_t(1) << (u % 64);
        }
    }
    std::vector<NodeEdge> kept;
    for (std::size_t k = 0; k < edges.size(); ++k)
        if (keep[k]) kept.push_back(edges[k]);
    return kept;
}

} // namespace engine
