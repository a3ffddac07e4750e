#include "engine/step_graph.hpp"

#include "engine/edge_reduction.hpp"

#include <tbb/flow_graph.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <sstream>

namespace engine {
namespace {
std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}
} // namespace

struct StepGraph::Impl {
    tbb::flow::graph graph;
    std::unique_ptr<tbb::flow::broadcast_node<tbb::flow::continue_msg>> root;
    std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
};

StepGraph::StepGraph() : impl_(std::make_unique<Impl>()) {}
StepGraph::~StepGraph() = default;

std::size_t StepGraph::nodes_of(std::size_t stage) const {
    return stages_[stage].global ? 1 : blocks_;
}

void StepGraph::derive_edges(const BlockHalos& halos) {
    edges_.clear();
    for (std::uint32_t s = 0; s < stages_.size(); ++s) {
        const Stage& S = stages_[s];
        for (std::uint32_t t = 0; t < s; ++t) {
            const Stage& T = stages_[t];
            const bool own = T.precedes_own || S.reads_own.intersects(T.writes) ||
                             S.writes.intersects(T.reads_own | T.writes);
            const bool halo =
                S.reads_halo.intersects(T.writes) || S.writes.intersects(T.reads_halo);
            if (T.global) { // everything after a reduction waits for it
                if (!T.holds_back_all && !own && !halo) continue;
                for (std::uint32_t b = 0; b < nodes_of(s); ++b)
                    edges_.push_back({t, 0, s, b});
                continue;
            }
            if (S.global) {
                if (own || halo)
                    for (std::uint32_t c = 0; c < blocks_; ++c)
                        edges_.push_back({t, c, s, 0});
                continue;
            }
            for (std::uint32_t b = 0; b < blocks_; ++b) {
                if (halo) {
                    for (auto c : halos[b])
                        edges_.push_back({t, c, s, b});
                } else if (own) {
                    edges_.push_back({t, b, s, b});
                }
            }
        }
    }
}

void StepGraph::build(std::vector<Stage> stages, const BlockHalos& halos) {
    stages_ = std::move(stages);
    blocks_ = halos.size();
    derive_edges(halos);
    runs_.assign(stages_.size(), std::vector<NodeRun>(blocks_));
    active_.assign(blocks_, 1);

    impl_ = std::make_unique<Impl>();
    auto& g = impl_->graph;
    impl_->root = std::make_unique<tbb::flow::broadcast_node<tbb::flow::continue_msg>>(g);
    impl_->nodes.clear();
    impl_->nodes.reserve(stages_.size() * blocks_);
    for (std::size_t s = 0; s < stages_.size(); ++s)
        for (std::size_t b = 0; b < blocks_; ++b)
            impl_->nodes.push_back(
                b < nodes_of(s)
                    ? std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
                          g, [this, s, b](const tbb::flow::continue_msg&) { run_node(s, b); })
                    : nullptr);
    // Wired without the edges others imply: the same waits, fewer messages.
    const std::vector<NodeEdge> wired = without_implied_edges(edges_, stages_.size(), blocks_);
    wired_edges_ = wired.size();
    std::vector<char> has_pred(impl_->nodes.size(), 0);
    for (const NodeEdge& e : wired) {
        auto& from = *impl_->nodes[e.from_stage * blocks_ + e.from_block];
        auto& to = *impl_->nodes[e.to_stage * blocks_ + e.to_block];
        tbb::flow::make_edge(from, to);
        has_pred[e.to_stage * blocks_ + e.to_block] = 1;
    }
    for (std::size_t k = 0; k < impl_->nodes.size(); ++k)
        if (impl_->nodes[k] && !has_pred[k]) tbb::flow::make_edge(*impl_->root, *impl_->nodes[k]);
    // Every declared wait, once, for the runs with inactive blocks.
    const std::size_t nodes = stages_.size() * blocks_;
    std::vector<std::vector<std::uint32_t>> out(nodes);
    for (const NodeEdge& e : edges_)
        out[e.from_stage * blocks_ + e.from_block].push_back(
            static_cast<std::uint32_t>(e.to_stage * blocks_ + e.to_block));
    successor_offset_.assign(nodes + 1, 0);
    successors_.clear();
    for (std::size_t k = 0; k < nodes; ++k) {
        std::sort(out[k].begin(), out[k].end());
        out[k].erase(std::unique(out[k].begin(), out[k].end()), out[k].end());
        successors_.insert(successors_.end(), out[k].begin(), out[k].end());
        successor_offset_[k + 1] = successors_.size();
    }
    waiting_ = std::make_unique<std::atomic<int>[]>(nodes);
}

void StepGraph::run_node(std::size_t stage, std::size_t block) {
    nodes_run_.fetch_add(1, std::memory_order_relaxed);
    NodeRun& rec = runs_[stage][block];
    rec.start_ns = now_ns() - step_start_ns_;
    if (stages_[stage].global || active_[block]) stages_[stage].run(block);
    rec.end_ns = now_ns() - step_start_ns_;
    rec.thread = tbb::this_task_arena::current_thread_index();
}

void StepGraph::run_active_nodes() {
    const std::size_t nodes = stages_.size() * blocks_;
    std::vector<std::uint32_t> ready;
    for (std::size_t k = 0; k < nodes; ++k)
        waiting_[k].store(0, std::memory_order_relaxed);
    for (std::size_t k = 0; k < nodes; ++k)
        if (node_runs(k))
            for (std::size_t e = successor_offset_[k]; e < successor_offset_[k + 1]; ++e)
                if (node_active(successors_[e]))
                    waiting_[successors_[e]].fetch_add(1, std::memory_order_relaxed);
    for (std::size_t k = 0; k < nodes; ++k)
        if (node_runs(k) && waiting_[k].load(std::memory_order_relaxed) == 0)
            ready.push_back(static_cast<std::uint32_t>(k));
    tbb::task_group group;
    // A node runs, then releases each active successor whose last wait it was.
    std::function<void(std::uint32_t)> launch = [&](std::uint32_t k) {
        group.run([&, k] {
            run_node(k / blocks_, k % blocks_);
            for (std::size_t e = successor_offset_[k]; e < successor_offset_[k + 1]; ++e) {
                const std::uint32_t next = successors_[e];
                if (node_active(next) &&
                    waiting_[next].fetch_sub(1, std::memory_order_acq_rel) == 1)
                    launch(next);
            }
        });
    };
    for (const std::uint32_t k : ready)
        launch(k);
    group.wait();
}

void StepGraph::run(Schedule schedule) {
    step_start_ns_ = now_ns();
    nodes_run_.store(0, std::memory_order_relaxed);
    if (!all_active()) {
        // A node that does not run has no time in this run (not its last one's).
        for (std::size_t st = 0; st < stages_.size(); ++st)
            if (!stages_[st].global)
                for (std::size_t b = 0; b < blocks_; ++b)
                    if (!active_[b]) runs_[st][b] = {};
        if (schedule == Schedule::graph) return run_active_nodes();
        std::vector<std::uint32_t> blocks;
        for (std::size_t b = 0; b < blocks_; ++b)
            if (active_[b]) blocks.push_back(static_cast<std::uint32_t>(b));
        for (std::size_t s = 0; s < stages_.size(); ++s) {
            if (stages_[s].global) {
                run_node(s, 0);
                continue;
            }
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size(), 1),
                              [&](const auto& r) {
                                  for (std::size_t k = r.begin(); k != r.end(); ++k)
                                      run_node(s, blocks[k]);
                              });
        }
        return;
    }
    if (schedule == Schedule::graph) {
        impl_->root->try_put(tbb::flow::continue_msg());
        impl_->graph.wait_for_all();
        return;
    }
    for (std::size_t s = 0; s < stages_.size(); ++s)
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nodes_of(s), 1), [&](const auto& r) {
            for (std::size_t b = r.begin(); b != r.end(); ++b)
                run_node(s, b);
        });
}

std::vector<std::vector<double>> StepGraph::node_seconds() const {
    std::vector<std::vector<double>> seconds(stages_.size(), std::vector<double>(blocks_, 0.0));
    for (std::size_t s = 0; s < stages_.size(); ++s)
        for (std::size_t b = 0; b < nodes_of(s); ++b)
            if (stages_[s].global || active_[b])
                seconds[s][b] =
                    static_cast<double>(runs_[s][b].end_ns - runs_[s][b].start_ns) * 1e-9;
    return seconds;
}

// The waits the last run kept: with inactive blocks, those between nodes that ran.
const std::vector<NodeEdge>& StepGraph::edges_run() const {
    if (all_active()) return edges_;
    edges_kept_.clear();
    for (const NodeEdge& e : edges_)
        if (node_active(e.from_stage * blocks_ + e.from_block) &&
            node_active(e.to_stage * blocks_ + e.to_block))
            edges_kept_.push_back(e);
    return edges_kept_;
}

WorkSpan StepGraph::work_and_span() const {
    return engine::work_and_span(node_seconds(), edges_run());
}

ReplayedSpan StepGraph::replay(int workers) const {
    return engine::replay(node_seconds(), edges_run(), workers);
}

std::vector<std::pair<std::size_t, std::size_t>> StepGraph::predecessors(std::size_t stage,
                                                                         std::size_t block) const {
    std::vector<std::vector<std::size_t>> into(stages_.size() * blocks_);
    for (std::size_t k = 0; k < edges_.size(); ++k)
        into[edges_[k].to_stage * blocks_ + edges_[k].to_block].push_back(k);
    std::vector<char> seen(into.size(), 0);
    std::vector<std::size_t> todo{stage * blocks_ + block};
    std::vector<std::pair<std::size_t, std::size_t>> out;
    while (!todo.empty()) {
        const std::size_t node = todo.back();
        todo.pop_back();
        for (std::size_t k : into[node]) {
            const std::size_t from = edges_[k].from_stage * blocks_ + edges_[k].from_block;
            if (seen[from]) continue;
            seen[from] = 1;
            out.emplace_back(edges_[k].from_stage, edges_[k].from_block);
            todo.push_back(from);
        }
    }
    return out;
}

std::string StepGraph::to_json() const {
    std::ostringstream os;
    os << "{\"stages\":[";
    for (std::size_t s = 0; s < stages_.size(); ++s) {
        os << (s ? "," : "") << "{\"name\":\"" << stages_[s].name << "\",\"reads_own\":[";
        auto list = [&](const FieldSet& f) {
            bool first = true;
            f.for_each([&](Field x) {
                os << (first ? "" : ",") << '"' << field_name(x) << '"';
                first = false;
            });
        };
        list(stages_[s].reads_own);
        os << "],\"reads_halo\":[";
        list(stages_[s].reads_halo);
        os << "],\"writes\":[";
        list(stages_[s].writes);
        os << "]}";
    }
    os << "],\"blocks\":" << blocks_ << ",\"edges\":[";
    for (std::size_t k = 0; k < edges_.size(); ++k) {
        const NodeEdge& e = edges_[k];
        os << (k ? "," : "") << "[\"" << stages_[e.from_stage].name << "\"," << e.from_block
           << ",\"" << stages_[e.to_stage].name << "\"," << e.to_block << "]";
    }
    os << "]}";
    return os.str();
}

} // namespace engine
