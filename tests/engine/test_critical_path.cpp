// Work and span of the step graph: the longest weighted path through the DAG
// (graph mode) against the sum of the stages' longest nodes (barrier mode), on
// hand-made graphs whose answers are worked out by hand, and on a real
// StepGraph and Simulation, whose spans must sit between the longest node and
// the total work.
#include "engine/critical_path.hpp"
#include "engine/simulation.hpp"
#include "engine/step_graph.hpp"
#include "support/lattice.hpp"

#include <gtest/gtest.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <tuple>

namespace {

using engine::NodeEdge;

TEST(CriticalPath, CrossedStagesOverlapInGraphModeOnly) {
    // Two blocks, two stages, own-block edges. Block 0 is short then long,
    // block 1 long then short: each chain takes 4, so the graph finishes in 4,
    // while barrier mode waits 3 for stage 0 and 3 more for stage 1.
    //   stage 0:  a0 = 1   a1 = 3
    //   stage 1:  b0 = 3   b1 = 1
    const std::vector<std::vector<double>> seconds = {{1, 3}, {3, 1}};
    const std::vector<NodeEdge> edges = {{0, 0, 1, 0}, {0, 1, 1, 1}};
    const auto ws = engine::work_and_span(seconds, edges);
    EXPECT_DOUBLE_EQ(ws.work, 8);         // the sum of all nodes
    EXPECT_DOUBLE_EQ(ws.graph_span, 4);   // not the sum (8), not the max (3)
    EXPECT_DOUBLE_EQ(ws.barrier_span, 6); // 3 + 3
}

TEST(CriticalPath, LongestPathTakesTheSlowestPredecessorThroughTheHalo) {
    // Four blocks; stage 1 reads its halo (b-1, b, b+1, clipped) of stage 0,
    // stage 2 is a global reduction after every stage-1 node.
    //   stage 0:  4  1  1  1
    //   stage 1:  1  1  1  4    finish: b0 = max(4,1)+1 = 5, b1 = max(4,1,1)+1 = 5,
    //                                   b2 = 1+1 = 2, b3 = max(1,1)+4 = 5
    //   stage 2:  0.5 (global)  finish: 5 + 0.5
    // Barrier mode: 4 + 4 + 0.5.
    std::vector<std::vector<double>> seconds = {{4, 1, 1, 1}, {1, 1, 1, 4}, {0.5, 0, 0, 0}};
    std::vector<NodeEdge> edges;
    for (std::uint32_t b = 0; b < 4; ++b)
        for (std::uint32_t c = b == 0 ? 0 : b - 1; c <= std::min(b + 1, 3u); ++c)
            edges.push_back({0, c, 1, b});
    for (std::uint32_t c = 0; c < 4; ++c)
        edges.push_back({1, c, 2, 0});
    auto ws = engine::work_and_span(seconds, edges);
    EXPECT_DOUBLE_EQ(ws.work, 14.5);
    EXPECT_DOUBLE_EQ(ws.graph_span, 5.5);
    EXPECT_DOUBLE_EQ(ws.barrier_span, 8.5);

    // Stage 1's block 1 waits for block 0's 4 through its halo, not its own
    // block's 1: 4 + 2.5 + 0.5 (own-block edges alone would give 5.5).
    seconds[1][1] = 2.5;
    ws = engine::work_and_span(seconds, edges);
    EXPECT_DOUBLE_EQ(ws.graph_span, 7);
    EXPECT_DOUBLE_EQ(ws.barrier_span, 8.5);
}

TEST(CriticalPath, UnconnectedStagesRunSideBySideInGraphMode) {
    // No edges: the graph runs everything at once (span = the longest node);
    // barrier mode still runs the stages one after the other.
    const auto ws = engine::work_and_span({{1, 2}, {4, 0}, {3, 3}}, {});
    EXPECT_DOUBLE_EQ(ws.work, 13);
    EXPECT_DOUBLE_EQ(ws.graph_span, 4);
    EXPECT_DOUBLE_EQ(ws.barrier_span, 2 + 4 + 3);
}

TEST(CriticalPath, RejectsEdgesOutsideTheGraphOrBackwards) {
    const std::vector<std::vector<double>> seconds = {{1, 1}, {1, 1}};
    EXPECT_THROW(engine::work_and_span(seconds, {{1, 0, 0, 0}}), std::invalid_argument);
    EXPECT_THROW(engine::work_and_span(seconds, {{0, 0, 0, 1}}), std::invalid_argument);
    EXPECT_THROW(engine::work_and_span(seconds, {{0, 2, 1, 0}}), std::invalid_argument);
    EXPECT_THROW(engine::work_and_span(seconds, {{0, 0, 2, 0}}), std::invalid_argument);
}

// Busy-waits about `us` microseconds (a sleep could be cut short or stretched).
void spin(double us) {
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::duration<double, std::micro>(us);
    while (std::chrono::steady_clock::now() < until) {
    }
}

TEST(CriticalPath, StepGraphSpansLieBetweenTheLongestNodeAndTheWork) {
    using engine::Field;
    const std::size_t blocks = 8;
    engine::BlockHalos halos(blocks);
    for (std::uint32_t b = 0; b < blocks; ++b)
        for (std::uint32_t c = b == 0 ? 0 : b - 1; c <= std::min<std::uint32_t>(b + 1, blocks - 1);
             ++c)
            halos[b].push_back(c);
    std::vector<engine::Stage> stages = {
        {"a", {}, {}, {Field::density}, [](std::size_t b) { spin(50.0 * double(b + 1)); }},
        {"b", {}, {Field::density}, {Field::pressure}, [](std::size_t b) {
             spin(50.0 * double(blocks - b));
         }}};
    engine::StepGraph g;
    g.build(std::move(stages), halos);
    for (auto schedule : {engine::Schedule::graph, engine::Schedule::barrier}) {
        g.run(schedule);
        const auto ws = g.work_and_span();
        double work = 0, longest = 0;
        for (const auto& stage : g.last_runs())
            for (const auto& r : stage) {
                const double d = double(r.end_ns - r.start_ns) * 1e-9;
                work += d;
                longest = std::max(longest, d);
            }
        EXPECT_NEAR(ws.work, work, 1e-12 * work);
        EXPECT_GE(ws.graph_span, longest);
        // A path visits at most one node per stage: never longer than the barrier span.
        EXPECT_LE(ws.graph_span, ws.barrier_span);
        EXPECT_LT(ws.barrier_span, ws.work);
        // The graph's spans come from the measured node times and the halo
        // edges built above (each stage-b block waits for its halo in stage a).
        // Comparing with the hand-built edges, not with the clock, keeps this
        // exact on a loaded machine where a preempted node can stretch a path.
        std::vector<std::vector<double>> seconds(2, std::vector<double>(blocks));
        for (std::size_t s = 0; s < 2; ++s)
            for (std::size_t b = 0; b < blocks; ++b) {
                const auto& r = g.last_runs()[s][b];
                seconds[s][b] = double(r.end_ns - r.start_ns) * 1e-9;
            }
        std::vector<NodeEdge> edges;
        for (std::uint32_t b = 0; b < blocks; ++b)
            for (std::uint32_t c : halos[b])
                edges.push_back({0, c, 1, b});
        const auto expected = engine::work_and_span(seconds, edges);
        EXPECT_DOUBLE_EQ(ws.graph_span, expected.graph_span);
        EXPECT_DOUBLE_EQ(ws.barrier_span, expected.barrier_span);
    }
}

// A stirred adiabatic 10^3 box in blocks of 64: many nodes per stage.
std::unique_ptr<engine::Simulation<3>> stirred_box() {
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.numerics.block_size = 64;
    auto p = testing_support::cubic_lattice(10, 1.0, 1.2);
    testing_support::perturb_velocities(p, 0.3, 42);
    return std::make_unique<engine::Simulation<3>>(scene, std::move(p));
}

TEST(CriticalPath, SimulationSumsEveryGraphRunsWorkAndSpans) {
    auto owned = stirred_box();
    auto& sim = *owned;
    sim.initialise();
    const auto first = sim.timers().work_span();
    for (int s = 0; s < 3; ++s)
        sim.step(1.0);
    const auto ws = sim.timers().work_span() - first;
    const double busy = sim.timers().total_busy();
    // The same node timings as the per-stage busy time, summed in another order.
    EXPECT_NEAR(sim.timers().work_span().work, busy, 1e-9 * busy);
    EXPECT_GT(ws.graph_span, 0);
    EXPECT_LE(ws.graph_span, ws.barrier_span);
    EXPECT_LT(ws.barrier_span, ws.work);
}

// The replayed schedule: worked by hand on small graphs, then Graham's bound
// max(work / P, span) <= T_P <= work / P + span on a real run's nodes.
TEST(ScheduleReplay, HandWorkedGraphsGiveTheirMakespans) {
    // The crossed stages above: one worker runs everything (8); two run the
    // chains side by side in graph mode (4), and in barrier mode each stage
    // takes its longest node (3 + 3).
    const std::vector<std::vector<double>> crossed = {{1, 3}, {3, 1}};
    const std::vector<NodeEdge> own = {{0, 0, 1, 0}, {0, 1, 1, 1}};
    EXPECT_DOUBLE_EQ(engine::replay(crossed, own, 1).graph, 8);
    EXPECT_DOUBLE_EQ(engine::replay(crossed, own, 1).barrier, 8);
    EXPECT_DOUBLE_EQ(engine::replay(crossed, own, 2).graph, 4);
    EXPECT_DOUBLE_EQ(engine::replay(crossed, own, 2).barrier, 6);
    // Five independent unit nodes on two workers: 3 rounds; on eight: 1.
    const std::vector<std::vector<double>> flat = {{1, 1, 1, 1, 1}};
    EXPECT_DOUBLE_EQ(engine::replay(flat, {}, 2).graph, 3);
    EXPECT_DOUBLE_EQ(engine::replay(flat, {}, 2).barrier, 3);
    EXPECT_DOUBLE_EQ(engine::replay(flat, {}, 8).graph, 1);
    // Stage order breaks ties: with one worker free at t = 0 and nodes of
    // two unconnected stages ready, stage 0's goes first, so the long node
    // (stage 1) starts after it: 1 + 4 = 5 on one worker, 4 on two.
    const std::vector<std::vector<double>> two = {{1}, {4}};
    EXPECT_DOUBLE_EQ(engine::replay(two, {}, 1).graph, 5);
    EXPECT_DOUBLE_EQ(engine::replay(two, {}, 2).graph, 4);
    EXPECT_DOUBLE_EQ(engine::replay(two, {}, 2).barrier, 5); // the barrier between them
    EXPECT_THROW(engine::replay(two, {}, 0), std::invalid_argument);
}

TEST(ScheduleReplay, ARunsReplayLiesWithinGrahamsBound) {
    auto owned = stirred_box();
    auto& sim = *owned;
    const std::vector<int> workers{1, 2, 4, 16, 100000}; // the last: one per node
    sim.replay_schedule_on(workers);
    sim.initialise();
    sim.step(1.0);
    // One graph run at a time: the bound holds per run, and for the sums.
    const auto ws = sim.timers().work_span();
    const auto& replayed = sim.timers().replayed();
    ASSERT_EQ(replayed.size(), workers.size());
    // One worker runs the nodes back to back: the replay is the work.
    EXPECT_NEAR(replayed[0].graph, ws.work, 1e-12 * ws.work);
    EXPECT_NEAR(replayed[0].barrier, ws.work, 1e-12 * ws.work);
    for (std::size_t k = 0; k < workers.size(); ++k) {
        const double P = workers[k], slack = 1e-12 * ws.work;
        for (const auto& [name, t, span] :
             {std::tuple{"graph", replayed[k].graph, ws.graph_span},
              std::tuple{"barrier", replayed[k].barrier, ws.barrier_span}}) {
            EXPECT_GE(t, std::max(ws.work / P, span) - slack) << name << " P = " << P;
            EXPECT_LE(t, ws.work / P + span + slack) << name << " P = " << P;
        }
    }
    // With a worker for every node, nothing waits for a worker: each replay
    // is its span.
    const auto last = replayed.back();
    EXPECT_NEAR(last.graph, ws.graph_span, 1e-12 * ws.work);
    EXPECT_NEAR(last.barrier, ws.barrier_span, 1e-12 * ws.work);
}

TEST(Timers, ActiveThreadsIsTheArenasConcurrency) {
    // bench_step sets the thread count with a task_arena, and reports it.
    tbb::task_arena one(1);
    one.execute([] { EXPECT_EQ(engine::active_threads(), 1); });
    tbb::task_arena two(2);
    two.execute(
        [] { EXPECT_EQ(engine::active_threads(), std::min(2, tbb::info::default_concurrency())); });
}

} // namespace
