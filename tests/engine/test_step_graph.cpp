// The step graph with inactive blocks (individual timesteps): only the active
// blocks' nodes and the global ones run, in either schedule, and each still
// waits for every active node it conflicts with.
#include "engine/simulation.hpp"
#include "engine/step_graph.hpp"
#include "support/lattice.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

namespace {

using engine::Field;

// Eight blocks in a ring, each block's halo itself and its two neighbours;
// "a" writes A, "sum" (global) reads A and writes S, "b" reads A in its halo
// and S, writes B. Every body checks that what it waits for has finished.
struct RingGraph {
    static constexpr std::size_t blocks = 8;
    engine::StepGraph graph;
    std::array<std::atomic<int>, blocks> a_done{}, b_done{};
    std::atomic<int> sum_done{0}, violations{0}, a_runs{0}, b_runs{0}, sum_runs{0};

    RingGraph() {
        engine::BlockHalos halos(blocks);
        for (std::size_t b = 0; b < blocks; ++b)
            halos[b] = {static_cast<std::uint32_t>((b + blocks - 1) % blocks),
                        static_cast<std::uint32_t>(b),
                        static_cast<std::uint32_t>((b + 1) % blocks)};
        for (auto& h : halos)
            std::sort(h.begin(), h.end());
        std::vector<engine::Stage> stages;
        stages.push_back({"a", {}, {}, {Field::density}, [this](std::size_t b) {
                              if (b == 3) // the slow one: its neighbours' "b" must wait
                                  std::this_thread::sleep_for(std::chrono::milliseconds(5));
                              ++a_runs;
                              a_done[b] = 1;
                          }});
        engine::Stage sum{"sum", {Field::density}, {}, {Field::pressure}, [this](std::size_t) {
                              ++sum_runs;
                              sum_done = 1;
                          }};
        sum.global = true;
        stages.push_back(std::move(sum));
        stages.push_back(
            {"b", {Field::pressure}, {Field::density}, {Field::omega}, [this](std::size_t b) {
                 ++b_runs;
                 for (std::size_t c : {(b + blocks - 1) % blocks, b, (b + 1) % blocks})
                     if (graph.active()[c] && !a_done[c]) ++violations;
                 if (!sum_done) ++violations;
                 b_done[b] = 1;
             }});
        graph.build(std::move(stages), halos);
    }
    void reset() {
        for (std::size_t b = 0; b < blocks; ++b)
            a_done[b] = b_done[b] = 0;
        sum_done = violations = a_runs = b_runs = sum_runs = 0;
    }
};

TEST(StepGraph, OnlyTheActiveBlocksNodesRunInEitherSchedule) {
    tbb::task_arena arena(2);
    for (const auto schedule : {engine::Schedule::graph, engine::Schedule::barrier}) {
        RingGraph g;
        std::fill(g.graph.active().begin(), g.graph.active().end(), 0);
        g.graph.active()[2] = g.graph.active()[4] = 1; // both beside the slow block 3
        g.graph.active()[3] = 1;
        arena.execute([&] { g.graph.run(schedule); });
        const char* name = engine::schedule_name(schedule);
        EXPECT_EQ(g.graph.nodes_run(), 3u + 1u + 3u) << name; // a and b on 3 blocks, one sum
        EXPECT_EQ(g.a_runs, 3) << name;
        EXPECT_EQ(g.b_runs, 3) << name;
        EXPECT_EQ(g.sum_runs, 1) << name;
        EXPECT_EQ(g.violations, 0) << name;
        for (std::size_t b : {0, 1, 5, 6, 7})
            EXPECT_FALSE(g.a_done[b] || g.b_done[b]) << name << ": inactive block " << b << " ran";
        // Every block active again: every node runs.
        g.reset();
        std::fill(g.graph.active().begin(), g.graph.active().end(), 1);
        arena.execute([&] { g.graph.run(schedule); });
        EXPECT_EQ(g.graph.nodes_run(), 2 * RingGraph::blocks + 1) << name;
        EXPECT_EQ(g.violations, 0) << name;
        // Back to one active block: the others' nodes have no time in this
        // run (the timers sum every node's), not their last run's.
        g.reset();
        std::fill(g.graph.active().begin(), g.graph.active().end(), 0);
        g.graph.active()[5] = 1;
        arena.execute([&] { g.graph.run(schedule); });
        EXPECT_EQ(g.graph.nodes_run(), 3u) << name;
        for (std::size_t st : {0u, 2u})
            for (std::size_t b = 0; b < RingGraph::blocks; ++b) {
                const auto& r = g.graph.last_runs()[st][b];
                if (b != 5) {
                    EXPECT_EQ(r.end_ns - r.start_ns, 0) << name << " block " << b;
                }
            }
    }
}

// A stirred box with a hot spot, individual timesteps: at a substep where
// only the hot region's blocks are active, the step graph runs exactly their
// nodes and the global ones, nothing for the rest of the box.
TEST(StepGraph, ASubstepRunsNoNodeForABlockWithoutActiveParticles) {
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.numerics.block_size = 64;
    scene.numerics.individual_timesteps = true;
    auto p = testing_support::cubic_lattice(16, 1.0, 1.2);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double r2 = 0;
        for (int d = 0; d < 3; ++d)
            r2 += std::pow(p.col(Field::position, d)[i] - 0.5, 2);
        p.col(Field::internal_energy)[i] = 1.0 + 1000.0 * std::exp(-r2 / 0.005);
    }
    engine::Simulation<3> sim(scene, std::move(p));
    sim.initialise();
    std::size_t partial = 0, sparse = 0;
    for (int s = 0; s < 40 && sim.time() < 0.02; ++s) {
        sim.step(0.02 - sim.time());
        const auto& g = sim.graph();
        std::size_t active_blocks = 0;
        for (const char a : g.active())
            active_blocks += a != 0;
        std::size_t per_block = 0, global = 0;
        for (const auto& st : g.stages())
            (st.global ? global : per_block) += 1;
        EXPECT_EQ(g.nodes_run(), per_block * active_blocks + global) << "substep " << s;
        if (active_blocks < g.block_count()) ++partial;
        if (active_blocks * 2 < g.block_count()) { // the hot region only
            ++sparse;
            EXPECT_LT(g.nodes_run(), (per_block * g.block_count()) / 2);
        }
    }
    std::printf("%zu of %zu substeps left some blocks inactive, %zu more than half\n", partial,
                sim.steps(), sparse);
    EXPECT_GT(sparse, 0u) << "no substep left most blocks inactive";
}

} // namespace
