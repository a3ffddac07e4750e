#include "engine/critical_path.hpp"

#include <algorithm>
#include <functional>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace engine {
namespace {

void check_edges(const std::vector<std::vector<double>>& seconds,
                 const std::vector<NodeEdge>& edges) {
    const auto inside = [&](std::uint32_t s, std::uint32_t b) {
        return s < seconds.size() && b < seconds[s].size();
    };
    for (const NodeEdge& e : edges)
        if (!inside(e.from_stage, e.from_block) || !inside(e.to_stage, e.to_block) ||
            e.from_stage >= e.to_stage)
            throw std::invalid_argument("work_and_span: an edge leaves the graph or does not go "
                                        "from an earlier stage to a later one");
}

// Longest path: stage order is a topological order (every edge goes forward
// in it), so one sweep over the stages, each taking the edges into it, gives
// every node's earliest finish.
double longest_path(const std::vector<std::vector<double>>& seconds,
                    const std::vector<NodeEdge>& edges) {
    std::vector<std::vector<const NodeEdge*>> into(seconds.size());
    for (const NodeEdge& e : edges)
        into[e.to_stage].push_back(&e);
    std::vector<std::vector<double>> finish(seconds.size());
    double span = 0;
    for (std::size_t s = 0; s < seconds.size(); ++s) {
        std::vector<double> ready(seconds[s].size(), 0.0);
        for (const NodeEdge* e : into[s])
            ready[e->to_block] = std::max(ready[e->to_block], finish[e->from_stage][e->from_block]);
        finish[s].resize(seconds[s].size());
        for (std::size_t b = 0; b < seconds[s].size(); ++b) {
            finish[s][b] = ready[b] + seconds[s][b];
            span = std::max(span, finish[s][b]);
        }
    }
    return span;
}

} // namespace

WorkSpan work_and_span(const std::vector<std::vector<double>>& seconds,
                       const std::vector<NodeEdge>& edges) {
    check_edges(seconds, edges);
    WorkSpan ws;
    for (const auto& stage : seconds) {
        double longest = 0;
        for (double d : stage) {
            ws.work += d;
            longest = std::max(longest, d);
        }
        ws.barrier_span += longest;
    }
    ws.graph_span = longest_path(seconds, edges);
    return ws;
}

namespace {

// Free workers take ready nodes in (stage, block) order; a node becomes ready
// when its last predecessor finishes. Event-driven: time jumps from one
// finish to the next.
double replay_graph(const std::vector<std::vector<double>>& seconds,
                    const std::vector<NodeEdge>& edges, int workers) {
    std::vector<std::size_t> first(seconds.size() + 1, 0); // node id = first[s] + b
    for (std::size_t s = 0; s < seconds.size(); ++s)
        first[s + 1] = first[s] + seconds[s].size();
    const std::size_t nodes = first.back();
    std::vector<double> duration(nodes);
    for (std::size_t s = 0; s < seconds.size(); ++s)
        std::copy(seconds[s].begin(), seconds[s].end(), duration.begin() + first[s]);
    std::vector<std::vector<std::size_t>> next(nodes);
    std::vector<std::size_t> waiting(nodes, 0);
    for (const NodeEdge& e : edges) {
        next[first[e.from_stage] + e.from_block].push_back(first[e.to_stage] + e.to_block);
        ++waiting[first[e.to_stage] + e.to_block];
    }
    // Node ids are in (stage, block) order, so the smallest ready id goes first.
    std::priority_queue<std::size_t, std::vector<std::size_t>, std::greater<>> ready;
    for (std::size_t n = 0; n < nodes; ++n)
        if (waiting[n] == 0) ready.push(n);
    using Running = std::pair<double, std::size_t>; // (finish, node)
    std::priority_queue<Running, std::vector<Running>, std::greater<>> running;
    double now = 0;
    int free = workers;
    while (!ready.empty() || !running.empty()) {
        for (; free > 0 && !ready.empty(); --free) {
            running.emplace(now + duration[ready.top()], ready.top());
            ready.pop();
        }
        now = running.top().first;
        while (!running.empty() && running.top().first == now) {
            const std::size_t done = running.top().second;
            running.pop();
            ++free;
            for (const std::size_t n : next[done])
                if (--waiting[n] == 0) ready.push(n);
        }
    }
    return now;
}

// Each stage's nodes in block order onto the earliest free worker, the
// stages one after another.
double replay_barrier(const std::vector<std::vector<double>>& seconds, int workers) {
    double total = 0;
    for (const auto& stage : seconds) {
        std::priority_queue<double, std::vector<double>, std::greater<>> free_at;
        for (int w = 0; w < workers; ++w)
            free_at.push(0.0);
        double end = 0;
        for (const double d : stage) {
            const double finish = free_at.top() + d;
            free_at.pop();
            free_at.push(finish);
            end = std::max(end, finish);
        }
        total += end;
    }
    return total;
}

} // namespace

ReplayedSpan replay(const std::vector<std::vector<double>>& seconds,
                    const std::vector<NodeEdge>& edges, int workers) {
    if (workers < 1)
        throw std::invalid_argument("replay: workers must be at least 1, not " +
                                    std::to_string(workers));
    check_edges(seconds, edges);
    return {replay_graph(seconds, edges, workers), replay_barrier(seconds, workers)};
}

} // namespace engine
