// Per-stage timing: busy seconds summed over node runs, and (optionally) the
// node runs themselves for a Chrome trace-event file.
#pragma once

#include "engine/critical_path.hpp"

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace engine {

class StepGraph;

// Seconds since the last call (or construction): one phase of a timed run.
struct Lap {
    std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now();
    double operator()() {
        const auto now = std::chrono::steady_clock::now();
        const double s = std::chrono::duration<double>(now - t).count();
        t = now;
        return s;
    }
};

struct TraceEvent {
    std::string stage;
    std::uint32_t block = 0;
    std::uint64_t step = 0;
    std::int64_t start_ns = 0, end_ns = 0; // since the run began
    int thread = 0;
};

class StageTimers {
public:
    StageTimers();
    // steady_clock nanoseconds at construction: trace times are relative to it.
    std::int64_t origin_ns() const { return origin_ns_; }
    // Busy time of a graph stage, in seconds summed over threads.
    void add(const std::string& stage, double busy_seconds);
    // Wall time of a phase the calling thread runs outside the graph (the
    // neighbour rebuild, the drift); their parallel parts are not counted as
    // busy on every thread, so serial time shows as what it is.
    void add_phase(const std::string& phase, double wall_seconds);
    void add_step_wall(double seconds) { wall_ += seconds; }
    // One graph run's work and spans (StepGraph::work_and_span).
    void add_work_span(const WorkSpan& w) { work_span_ += w; }
    void record(TraceEvent e) {
        if (keep_events) events_.push_back(std::move(e));
    }
    // A phase the calling thread ran outside the graph (the neighbour rebuild,
    // the drift): one trace event from t0 to now.
    void record_phase_event(const char* name, std::uint64_t step,
                            std::chrono::steady_clock::time_point t0);
    // The graph's last run: each stage's busy time, its work and span, and
    // (with keep_events) one trace event per node.
    void record_graph_run(const StepGraph& graph, std::uint64_t step);

    const std::vector<std::string>& order() const { return order_; }
    double busy(const std::string& stage) const; // 0 for a phase
    double total_busy() const;                   // graph stages only
    bool is_phase(const std::string& name) const { return phase_wall_.count(name) != 0; }
    double phase_wall(const std::string& phase) const;
    double total_phase_wall() const;
    // The stage's share of wall time in seconds: busy / threads for a graph
    // stage (its nodes spread over the threads), the measured wall for a phase.
    double wall_seconds(const std::string& name, int threads) const {
        return is_phase(name) ? phase_wall(name) : busy(name) / threads;
    }
    double wall() const { return wall_; } // graph runs only
    // Summed over graph runs: work / span is the graph's speedup bound.
    const WorkSpan& work_span() const { return work_span_; }
    // Replays every graph run on each of these simulated worker counts
    // (engine/critical_path.hpp); empty, the default: none (it costs time).
    void replay_on(std::vector<int> workers) {
        replay_workers_ = std::move(workers);
        replayed_.assign(replay_workers_.size(), {});
    }
    const std::vector<int>& replay_workers() const { return replay_workers_; }
    // Summed over graph runs, one per replay_workers() entry.
    const std::vector<ReplayedSpan>& replayed() const { return replayed_; }
    const std::vector<TraceEvent>& events() const { return events_; }

    bool keep_events = false;

private:
    void accumulate(std::map<std::string, double>& m, const std::string& name, double seconds);

    std::vector<std::string> order_;
    std::map<std::string, double> busy_, phase_wall_;
    double wall_ = 0;
    WorkSpan work_span_;
    std::vector<int> replay_workers_;
    std::vector<ReplayedSpan> replayed_;
    std::int64_t origin_ns_ = 0;
    std::vector<TraceEvent> events_;
};

} // namespace engine

namespace engine {
// Worker threads the engine may use now (tbb::global_control included).
int active_threads();
} // namespace engine
