#include "engine/timers.hpp"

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

} // namespace engine

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

namespace engine {
int active_threads() {
    const auto limit =
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    return static_cast<int>(std::min<std::size_t>(
        limit, static_cast<std::size_t>(tbb::this_task_arena::max_concurrency())));
}
} // namespace engine
