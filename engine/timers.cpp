#include "engine/timers.hpp"

#include "engine/step_graph.hpp"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>

namespace engine {
namespace {

double seconds_of(const std::map<std::string, double>& m, const std::string& name) {
    const auto it = m.find(name);
    return it == m.end() ? 0.0 : it->second;
}

double total_of(const std::map<std::string, double>& m) {
    double t = 0;
    for (const auto& [name, s] : m)
        t += s;
    return t;
}

} // namespace

void StageTimers::accumulate(std::map<std::string, double>& m, const std::string& name,
                             double seconds) {
    auto [it, inserted] = m.try_emplace(name, 0.0);
    if (inserted) order_.push_back(name);
    it->second += seconds;
}

StageTimers::StageTimers()
    : origin_ns_(std::chrono::duration_cast<std::chrono::nanoseconds>(
                     std::chrono::steady_clock::now().time_since_epoch())
                     .count()) {}

void StageTimers::add(const std::string& stage, double busy_seconds) {
    accumulate(busy_, stage, busy_seconds);
}

void StageTimers::add_phase(const std::string& phase, double wall_seconds) {
    accumulate(phase_wall_, phase, wall_seconds);
}

double StageTimers::phase_wall(const std::string& phase) const {
    return seconds_of(phase_wall_, phase);
}

double StageTimers::total_phase_wall() const {
    return total_of(phase_wall_);
}

double StageTimers::busy(const std::string& stage) const {
    return seconds_of(busy_, stage);
}

double StageTimers::total_busy() const {
    return total_of(busy_);
}

namespace {
std::int64_t ns_of(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}
} // namespace

void StageTimers::record_phase_event(const char* name, std::uint64_t step,
                                     std::chrono::steady_clock::time_point t0) {
    if (!keep_events) return;
    const std::int64_t end = ns_of(std::chrono::steady_clock::now());
    const int thread = tbb::this_task_arena::current_thread_index();
    record({name, 0, step, ns_of(t0) - origin_ns_, end - origin_ns_, thread < 0 ? 0 : thread});
}

void StageTimers::record_graph_run(const StepGraph& graph, std::uint64_t step) {
    const auto& runs = graph.last_runs();
    const std::int64_t offset = graph.last_start_ns() - origin_ns_;
    for (std::size_t s = 0; s < graph.stage_count(); ++s) {
        double busy = 0;
        for (std::size_t b = 0; b < graph.block_count(); ++b) {
            const NodeRun& r = runs[s][b];
            busy += static_cast<double>(r.end_ns - r.start_ns) * 1e-9;
            if (keep_events && r.end_ns > r.start_ns)
                record({graph.stages()[s].name, static_cast<std::uint32_t>(b), step,
                        r.start_ns + offset, r.end_ns + offset, r.thread});
        }
        add(graph.stages()[s].name, busy);
    }
    add_work_span(graph.work_and_span());
    for (std::size_t k = 0; k < replay_workers_.size(); ++k)
        replayed_[k] += graph.replay(replay_workers_[k]);
}

} // namespace engine

namespace engine {
int active_threads() {
    const auto limit =
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    return static_cast<int>(std::min<std::size_t>(
        limit, static_cast<std::size_t>(tbb::this_task_arena::max_concurrency())));
}
} // namespace engine
