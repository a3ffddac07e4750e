#include "engine/timestep_hierarchy.hpp"

#include "engine/checks.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace engine {
namespace {

constexpr std::size_t grain = 4096;

// The largest power of two (in ticks, 1 to cycle_ticks) with ticks * delta <= dt;
// 0 when even one tick is too long.
double ticks_within(double dt, double delta) {
    double t = double(1u << TimestepBins::max_level);
    while (t >= 1 && t * delta > dt)
        t *= 0.5;
    return t >= 1 ? t : 0;
}

// The largest power of two dividing the tick n (0 < n < cycle_ticks).
double alignment(double n) {
    const auto k = static_cast<std::uint64_t>(n);
    return static_cast<double>(k & (~k + 1));
}

} // namespace

template <int Dim>
void TimestepHierarchy<Dim>::begin_cycle(Particles<Dim>& p, const TimestepBins& bins,
                                         std::span<const double> dt, const InteractionLists& lists,
                                         const BlockLayout& blocks, double t, double dt_max,
                                         int levels) {
    const std::size_t n = p.size();
    int top = 0; // the longest step's level above the shortest
    for (const std::uint8_t L : bins.level)
        top = std::max<int>(top, std::min<int>(L, levels - 1));
    const double longest = std::isfinite(bins.dt_min) ? std::ldexp(bins.dt_min, top)
                                                      : std::numeric_limits<double>::infinity();
    const double length = std::min(dt_max, longest);
    if (!(length > 0) || !std::isfinite(length))
        throw NumericalError("timestep cycle of length " + std::to_string(length) +
                             " at t = " + std::to_string(t) + " is not positive and finite");
    start_ = t;
    tick_ = 0;
    tick_length_ = std::ldexp(length, -tick_bits);
    // Levels in ticks (2^L), each particle's own, then limited against its
    // neighbours'. Every limit is at least dt_min >= T / 2^(levels - 1), so
    // no particle is left without a whole tick.
    std::vector<std::uint8_t> level(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
            level[i] = static_cast<std::uint8_t>(
                std::ilogb(std::max(1.0, ticks_within(dt[i], tick_length_))));
    });
    limit_levels(level, lists, blocks);
    double* begin = p.col(Field::step_begin);
    double* ticks = p.col(Field::step_ticks);
    for (std::size_t i = 0; i < n; ++i) {
        ticks[i] = std::ldexp(1.0, level[i]);
        begin[i] = 0;
    }
    index_blocks(p, blocks.size);
}

template <int Dim>
double TimestepHierarchy<Dim>::block_end(const Particles<Dim>& p, std::size_t b) const {
    const double* begin = p.col(Field::step_begin);
    const double* ticks = p.col(Field::step_ticks);
    const std::size_t i1 = std::min(p.size(), (b + 1) * block_size_);
    double m = cycle_ticks;
    for (std::size_t i = b * block_size_; i < i1; ++i)
        m = std::min(m, begin[i] + ticks[i]);
    return m;
}

template <int Dim>
void TimestepHierarchy<Dim>::index_blocks(const Particles<Dim>& p, std::size_t block_size) {
    block_size_ = block_size;
    block_end_.resize((p.size() + block_size - 1) / block_size);
    tbb::parallel_for(std::size_t(0), block_end_.size(),
                      [&](std::size_t b) { block_end_[b] = block_end(p, b); });
}

template <int Dim>
void TimestepHierarchy<Dim>::reindex_blocks(const Particles<Dim>& p,
                                            std::span<const std::uint32_t> blocks) {
    tbb::parallel_for(std::size_t(0), blocks.size(),
                      [&](std::size_t k) { block_end_[blocks[k]] = block_end(p, blocks[k]); });
}

template <int Dim>
double TimestepHierarchy<Dim>::next_tick() const {
    double m = cycle_ticks;
    for (const double e : block_end_)
        m = std::min(m, e);
    return m;
}

template <int Dim>
void TimestepHierarchy<Dim>::activate(const Particles<Dim>& p, double next,
                                      std::vector<std::vector<std::uint32_t>>& per_block,
                                      std::vector<char>& active, std::vector<double>& step) const {
    const double* begin = p.col(Field::step_begin);
    const double* ticks = p.col(Field::step_ticks);
    if (active.size() != p.size()) active.assign(p.size(), 0);
    if (step.size() != p.size()) step.resize(p.size());
    per_block.resize(block_end_.size());
    tbb::parallel_for(std::size_t(0), block_end_.size(), [&](std::size_t b) {
        auto& list = per_block[b];
        for (const std::uint32_t i : list)
            active[i] = 0;
        list.clear();
        if (block_end_[b] != next) return;
        const std::size_t i1 = std::min(p.size(), (b + 1) * block_size_);
        for (std::size_t i = b * block_size_; i < i1; ++i)
            if (begin[i] + ticks[i] == next) {
                list.push_back(static_cast<std::uint32_t>(i));
                active[i] = 1;
                step[i] = ticks[i] * tick_length_;
            }
    });
}

template <int Dim>
void TimestepHierarchy<Dim>::advance(Particles<Dim>& p, double next, std::span<const double> limits,
                                     std::span<const std::uint32_t> active_list) {
    double* begin = p.col(Field::step_begin);
    double* ticks = p.col(Field::step_ticks);
    if (next >= cycle_ticks) { // everyone ends here: the next cycle bins them afresh
        start_ += cycle_ticks * tick_length_;
        tick_ = 0;
        return;
    }
    const double aligned = alignment(next);
    // The first active particle (store order) whose limit is below one tick.
    const std::size_t none = active_list.size();
    const std::size_t first_short = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, active_list.size(), grain), none,
        [&](const auto& r, std::size_t first) {
            for (std::size_t k = r.begin(); k != r.end(); ++k) {
                const std::uint32_t i = active_list[k];
                const double allowed = ticks_within(limits[i], tick_length_);
                if (allowed == 0) first = std::min(first, k);
                // A woken step may not be a power of two; the next one is again.
                double rise = 1;
                while (2 * rise <= 2 * ticks[i])
                    rise *= 2;
                ticks[i] = std::max(1.0, std::min({allowed, rise, aligned}));
                begin[i] = next;
            }
            return first;
        },
        [](std::size_t a, std::size_t b) { return std::min(a, b); });
    if (first_short != none) {
        const std::uint32_t i = active_list[first_short];
        throw NumericalError("particle id " + std::to_string(p.ids()[i]) + " needs a step of " +
                             std::to_string(limits[i]) + ", below one tick (" +
                             std::to_string(tick_length_) +
                             ") of the cycle that began at t = " + std::to_string(start_));
    }
    tick_ = next;
}

template <int Dim>
typename TimestepHierarchy<Dim>::Woken TimestepHierarchy<Dim>::limit_and_wake(
    Particles<Dim>& p, std::span<const std::uint32_t> active_list, const std::vector<char>& active,
    const InteractionLists& lists) const {
    constexpr double factor = double(1u << TimestepBins::limiter_gap);
    double* begin = p.col(Field::step_begin);
    double* ticks = p.col(Field::step_ticks);
    // Jacobi: every active particle reads its neighbours' steps as they were
    // (the new ones are written after), so the order does not matter. Only
    // the active particles and their neighbours are touched: a substep with
    // few active costs little here.
    std::vector<double> limited(active_list.size());
    // The earliest end a waking neighbour asks for, per (neighbour, end): the
    // smallest wins, so the requests may come in any order.
    tbb::enumerable_thread_specific<std::vector<std::pair<std::uint32_t, double>>> requests;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, active_list.size(), 256),
                      [&](const auto& r) {
                          auto& mine_requests = requests.local();
                          for (std::size_t k = r.begin(); k != r.end(); ++k) {
                              const std::uint32_t i = active_list[k];
                              // One pass for the shortest step and the longest asleep.
                              double shortest = ticks[i], asleep = 0;
                              for (const std::uint32_t j : lists.of(i)) {
                                  shortest = std::min(shortest, ticks[j]);
                                  asleep = std::max(asleep, active[j] ? 0.0 : ticks[j]);
                              }
                              // A power of two at most 4x the shortest: it still divides the tick.
                              double mine = ticks[i];
                              while (mine > factor * shortest)
                                  mine *= 0.5;
                              limited[k] = mine;
                              if (asleep <= factor * mine) continue; // none to wake
                              for (const std::uint32_t j : lists.of(i))
                                  if (!active[j] && ticks[j] > factor * mine)
                                      mine_requests.emplace_back(j, tick_ + mine);
                          }
                      });
    for (std::size_t k = 0; k < active_list.size(); ++k)
        ticks[active_list[k]] = limited[k];
    std::vector<std::pair<std::uint32_t, double>> all;
    for (const auto& r : requests)
        all.insert(all.end(), r.begin(), r.end());
    std::sort(all.begin(), all.end()); // by particle, then end: the first of each is its earliest
    Woken woken;
    for (std::size_t k = 0; k < all.size(); ++k) {
        if (k > 0 && all[k].first == all[k - 1].first) continue;
        const auto [j, end] = all[k];
        if (!(end < begin[j] + ticks[j])) continue; // ends by then anyway
        woken.index.push_back(j);
        woken.old_ticks.push_back(ticks[j]);
        ticks[j] = end - begin[j]; // not a power of two: the next step from `end` is again
    }
    return woken;
}

template <int Dim>
void TimestepHierarchy<Dim>::restore(const std::vector<double>& s) {
    if (s.size() != 3)
        throw std::invalid_argument("timestep hierarchy state has " + std::to_string(s.size()) +
                                    " values, not 3");
    start_ = s[0];
    tick_length_ = s[1];
    tick_ = s[2];
}

template class TimestepHierarchy<1>;
template class TimestepHierarchy<2>;
template class TimestepHierarchy<3>;

} // namespace engine
