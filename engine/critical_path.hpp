// Work and span of one run of the step graph, from its node timings: how far
// more threads could speed up the graph part of a step, in either schedule.
//
//   work          the nodes' durations summed (the time on one thread);
//   graph span    the longest duration-weighted path through the DAG: no
//                 thread count finishes the graph sooner;
//   barrier span  each stage's longest node, summed over stages: barrier mode
//                 waits for the whole stage before the next one starts.
// work / span is the speedup bound at infinite threads (Brent: T_p >= max(work
// / p, span)); the two spans differ by what the graph overlaps across stages.
#pragma once

#include <cstdint>
#include <vector>

namespace engine {

// Node `to_block` of stage `to_stage` waits for node `from_block` of stage
// `from_stage`; an edge always goes from an earlier stage to a later one.
struct NodeEdge {
    std::uint32_t from_stage, from_block, to_stage, to_block;
};

struct WorkSpan {
    double work = 0, graph_span = 0, barrier_span = 0; // seconds
    WorkSpan& operator+=(const WorkSpan& o) {
        work += o.work;
        graph_span += o.graph_span;
        barrier_span += o.barrier_span;
        return *this;
    }
    WorkSpan operator-(const WorkSpan& o) const {
        return {work - o.work, graph_span - o.graph_span, barrier_span - o.barrier_span};
    }
};

// seconds[s][b]: the duration of stage s's node b (0 for a node that did not
// run: an inactive block, a global stage's blocks past 0). Every stage has the
// same number of entries. Throws std::invalid_argument for an edge that points
// outside `seconds` or backwards in stage order.
WorkSpan work_and_span(const std::vector<std::vector<double>>& seconds,
                       const std::vector<NodeEdge>& edges);

// One graph run replayed on `workers` simulated threads: the makespan of
// greedy list scheduling with the measured node durations, where a free
// worker always takes the ready node first in (stage, block) order.
//   graph    a node is ready once its predecessors (edges) have finished;
//   barrier  once every node of the stages before it has (parallel_for per stage).
// Greedy schedules obey Graham's bound, max(work / P, span) <= T_P <=
// work / P + span, so the replay says what P threads would give if the
// nodes kept their durations (no contention, no scheduling overhead).
struct ReplayedSpan {
    double graph = 0, barrier = 0; // seconds
    ReplayedSpan& operator+=(const ReplayedSpan& o) {
        graph += o.graph;
        barrier += o.barrier;
        return *this;
    }
};
ReplayedSpan replay(const std::vector<std::vector<double>>& seconds,
                    const std::vector<NodeEdge>& edges, int workers);

} // namespace engine
