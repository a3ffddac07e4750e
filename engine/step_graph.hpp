// The timestep as a oneTBB flow graph over particle blocks (docs/design.md section 3).
//
// A stage is described once: its name, the fields it reads from its own
// particles and from its halo (the blocks holding its neighbours), the fields
// it writes, and a per-block function. Nodes and edges are derived from those
// declarations, so adding a loop is a one-place change:
//
//   std::vector<engine::Stage> stages = {
//       {"density", {Field::position}, {Field::position}, {Field::density}, density_fn},
//       {"forces", {}, {Field::density}, {Field::acceleration}, force_fn}};
//   engine::StepGraph g;
//   g.build(stages, halos);        // when neighbour lists are rebuilt
//   g.run(Schedule::graph);        // every step: one try_put, one wait_for_all
//
// Edges (stage S after an earlier stage T, blocks b and c in halo(b)):
//   S reads own what T writes                 -> T(b) -> S(b)
//   S reads halo what T writes                -> T(c) -> S(b)
//   S writes what T reads in its halo (WAR)   -> T(c) -> S(b)
//   S writes what T reads or writes (own)     -> T(b) -> S(b)
// A global stage conflicts through every block: all T(c) -> G, and G -> S(b)
// for every later stage S (or, without holds_back_all, every later stage S
// that conflicts with it). A stage that precedes_own: T(b) -> S(b) for every
// later S.
#pragma once

#include "engine/critical_path.hpp"
#include "engine/fields.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace engine {

enum class Schedule { graph, barrier };
// The schedule of a command-line name: "barrier", else the graph.
inline Schedule schedule_named(std::string_view name) {
    return name == "barrier" ? Schedule::barrier : Schedule::graph;
}
inline const char* schedule_name(Schedule s) {
    return s == Schedule::barrier ? "barrier" : "graph";
}

struct Stage {
    std::string name;
    FieldSet reads_own;
    FieldSet reads_halo;
    FieldSet writes;
    std::function<void(std::size_t block)> run;
    // A global stage (a mid-step reduction) is one node, run(0), that waits
    // for every conflicting node before it and holds back every node after it
    // (its hooks may leave results outside the particle store) unless
    // `holds_back_all` is false: then only the later nodes that conflict with it.
    bool global = false;
    bool holds_back_all = true;
    // Its per-block results live outside the particle store (the interaction
    // lists): every later stage's node b waits for its node b.
    bool precedes_own = false;
};

// halo[b]: sorted blocks holding neighbours of block b's particles, b included.
using BlockHalos = std::vector<std::vector<std::uint32_t>>;

struct NodeRun {
    std::int64_t start_ns = 0, end_ns = 0; // since the step began
    int thread = 0;
};

class StepGraph {
public:
    StepGraph();
    ~StepGraph();
    StepGraph(const StepGraph&) = delete;
    StepGraph& operator=(const StepGraph&) = delete;

    void build(std::vector<Stage> stages, const BlockHalos& halos);
    // Runs every stage on every active block; records one NodeRun per node.
    // With some blocks inactive, only the active blocks' nodes (and the
    // global ones) run: in graph mode they are scheduled by their declared
    // waits among themselves (every conflict is a direct edge, so a wait
    // through an inactive node, which changes nothing, can be dropped), in
    // barrier mode each stage sweeps the active blocks alone.
    void run(Schedule schedule);
    // How many nodes the last run ran.
    std::size_t nodes_run() const { return nodes_run_; }

    std::size_t stage_count() const { return stages_.size(); }
    std::size_t block_count() const { return blocks_; }
    const std::vector<Stage>& stages() const { return stages_; }
    // Per stage, per block: the last run's timing.
    const std::vector<std::vector<NodeRun>>& last_runs() const { return runs_; }
    // The declared waits (edges from every conflicting node), and how many of
    // them the graph schedule wires: those no other path implies.
    std::size_t edge_count() const { return edges_.size(); }
    std::size_t wired_edge_count() const { return wired_edges_; }
    // The last run's work and its spans in graph and in barrier mode (see
    // engine/critical_path.hpp), from its node timings; inactive blocks count 0.
    WorkSpan work_and_span() const;
    // The last run replayed on `workers` simulated threads (engine/critical_path.hpp).
    ReplayedSpan replay(int workers) const;
    // Stage and block of every node that `stage`'s node `block` waits for, directly or not.
    std::vector<std::pair<std::size_t, std::size_t>> predecessors(std::size_t stage,
                                                                  std::size_t block) const;
    // steady_clock time (ns) at which the last run began; NodeRun times are relative to it.
    std::int64_t last_start_ns() const { return step_start_ns_; }
    // Nodes and edges as JSON text, for debugging the wiring.
    std::string to_json() const;

    // Per-block active flags: inactive blocks are skipped by every stage.
    std::vector<char>& active() { return active_; }
    const std::vector<char>& active() const { return active_; }

private:
    // Each node's duration in the last run (0 for one that did not run).
    std::vector<std::vector<double>> node_seconds() const;
    const std::vector<NodeEdge>& edges_run() const; // edges_ or edges_kept_
    void run_node(std::size_t stage, std::size_t block);
    void run_active_nodes(); // graph mode with some blocks inactive
    bool node_active(std::size_t node) const {
        const std::size_t stage = node / blocks_;
        return stages_[stage].global || active_[node % blocks_];
    }
    // A node that exists (a global stage has one) and runs this time.
    bool node_runs(std::size_t node) const {
        return node % blocks_ < nodes_of(node / blocks_) && node_active(node);
    }
    bool all_active() const {
        return std::find(active_.begin(), active_.end(), 0) == active_.end();
    }
    std::size_t nodes_of(std::size_t stage) const;
    void derive_edges(const BlockHalos& halos);

    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::vector<Stage> stages_;
    std::size_t blocks_ = 0;
    std::vector<NodeEdge> edges_;
    mutable std::vector<NodeEdge> edges_kept_; // scratch of edges_run()
    std::size_t wired_edges_ = 0;
    std::vector<std::vector<NodeRun>> runs_;
    std::vector<char> active_;
    // Each node's successors (node = stage * blocks + block), from edges_.
    std::vector<std::size_t> successor_offset_;
    std::vector<std::uint32_t> successors_;
    std::unique_ptr<std::atomic<int>[]> waiting_; // per node, during run_active_nodes
    std::atomic<std::size_t> nodes_run_{0};
    std::int64_t step_start_ns_ = 0;
};

} // namespace engine
