#include "engine/timers.hpp"

#include <algorithm>
#include <chrono>

namespace engine {

StageTimers::StageTimers()
    : origin_ns_(std::chrono::duration_cast<std::chrono::nanoseconds>(
                     std::chrono::steady_clock::now().time_since_epoch())
                     .count()) {}

void StageTimers::add(const std::string& stage, double busy_seconds) {
    auto [it, inserted] = busy_.try_emplace(stage, 0.0);
    if (inserted) order_.push_back(stage);
    it->second += busy_seconds;
}

void StageTimers::add_phase(const std::string& phase, double wall_seconds) {
    auto [it, inserted] = phase_wall_.try_emplace(phase, 0.0);
    if (inserted) order_.push_back(phase);
    it->second += wall_seconds;
}

double StageTimers::phase_wall(const std::string& phase) const {
    auto it = phase_wall_.find(phase);
    return it == phase_wall_.end() ? 0.0 : it->second;
}

double StageTimers::total_phase_wall() const {
    double t = 0;
    for (const auto& [name, s] : phase_wall_)
        t += s;
    return t;
}

double StageTimers::busy(const std::string& stage) const {
    auto it = busy_.find(stage);
    return it == busy_.end() ? 0.0 : it->second;
}

double StageTimers::total_busy() const {
    double t = 0;
    for (const auto& [name, s] : busy_)
        t += s;
    return t;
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
