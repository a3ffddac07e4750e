// engine::without_implied_edges: the kept edges must make every node wait for
// exactly the nodes it waited for (the same transitive closure), and none of
// them may be implied by the others (else nothing was gained). Checked on
// random forward DAGs and on the halo pattern of the step graph, where the
// forces' waits on the density are implied through the gradients.
#include "engine/edge_reduction.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <stdexcept>
#include <vector>

namespace {

using engine::NodeEdge;
using Node = std::pair<std::uint32_t, std::uint32_t>;

// Every node each node waits for, directly or not.
std::vector<std::set<Node>> closure(const std::vector<NodeEdge>& edges, std::size_t stages,
                                    std::size_t blocks) {
    std::vector<std::set<Node>> up(stages * blocks);
    auto at = [&](std::uint32_t s, std::uint32_t b) -> std::set<Node>& {
        return up[s * blocks + b];
    };
    for (std::uint32_t s = 0; s < stages; ++s) // stage order is topological
        for (const NodeEdge& e : edges)
            if (e.to_stage == s) {
                auto& mine = at(e.to_stage, e.to_block);
                mine.insert({e.from_stage, e.from_block});
                const auto& theirs = at(e.from_stage, e.from_block);
                mine.insert(theirs.begin(), theirs.end());
            }
    return up;
}

void expect_same_waits_and_minimal(const std::vector<NodeEdge>& edges, std::size_t stages,
                                   std::size_t blocks) {
    const auto kept = engine::without_implied_edges(edges, stages, blocks);
    EXPECT_EQ(closure(kept, stages, blocks), closure(edges, stages, blocks));
    for (std::size_t k = 0; k < kept.size(); ++k) { // dropping any kept edge loses a wait
        auto fewer = kept;
        fewer.erase(fewer.begin() + static_cast<long>(k));
        EXPECT_NE(closure(fewer, stages, blocks), closure(kept, stages, blocks))
            << "kept edge " << k << " is implied by the others";
    }
}

TEST(EdgeReduction, DropsTheEdgeAChainImplies) {
    // 0 -> 1 -> 2 on block 0, and 0 -> 2 directly.
    const std::vector<NodeEdge> edges = {{0, 0, 1, 0}, {1, 0, 2, 0}, {0, 0, 2, 0}};
    const auto kept = engine::without_implied_edges(edges, 3, 1);
    ASSERT_EQ(kept.size(), 2u);
    EXPECT_EQ(kept[0].to_stage, 1u);
    EXPECT_EQ(kept[1].from_stage, 1u);
}

TEST(EdgeReduction, KeepsEveryWaitOnRandomForwardGraphs) {
    std::mt19937 rng(3);
    for (int trial = 0; trial < 20; ++trial) {
        const std::size_t stages = 2 + rng() % 5, blocks = 1 + rng() % 9;
        std::vector<NodeEdge> edges;
        for (std::uint32_t t = 0; t < stages; ++t)
            for (std::uint32_t s = t + 1; s < stages; ++s)
                for (std::uint32_t a = 0; a < blocks; ++a)
                    for (std::uint32_t b = 0; b < blocks; ++b)
                        if (rng() % 4 == 0) edges.push_back({t, a, s, b});
        expect_same_waits_and_minimal(edges, stages, blocks);
    }
}

TEST(EdgeReduction, ForcesStopWaitingDirectlyOnTheDensityThroughTheGradients) {
    // Stages: density, gradients (read the halo's density), forces (read the
    // halo's density and gradients). Halo of b: b - 1, b, b + 1 on a ring.
    const std::uint32_t blocks = 8;
    std::vector<NodeEdge> edges;
    for (std::uint32_t b = 0; b < blocks; ++b)
        for (std::uint32_t c : {(b + blocks - 1) % blocks, b, (b + 1) % blocks}) {
            edges.push_back({0, c, 1, b});
            edges.push_back({0, c, 2, b});
            edges.push_back({1, c, 2, b});
        }
    const auto kept = engine::without_implied_edges(edges, 3, blocks);
    for (const NodeEdge& e : kept)
        EXPECT_FALSE(e.from_stage == 0 && e.to_stage == 2)
            << "forces " << e.to_block << " still waits on density " << e.from_block << " directly";
    EXPECT_EQ(kept.size(), 2u * 3u * blocks);
    expect_same_waits_and_minimal(edges, 3, blocks);
}

TEST(EdgeReduction, RejectsAnEdgeThatIsNotForward) {
    EXPECT_THROW(engine::without_implied_edges({{1, 0, 1, 0}}, 2, 1), std::invalid_argument);
    EXPECT_THROW(engine::without_implied_edges({{0, 0, 2, 0}}, 2, 1), std::invalid_argument);
    EXPECT_THROW(engine::without_implied_edges({{0, 3, 1, 0}}, 2, 1), std::invalid_argument);
}

} // namespace
