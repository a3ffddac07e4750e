#include "engine/timestep_bins.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>

namespace engine {
namespace {

constexpr std::size_t grain = 2048;

double smallest(std::span<const double> dt) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, dt.size(), grain),
        std::numeric_limits<double>::infinity(),
        [&](const auto& r, double m) {
            for (std::size_t i = r.begin(); i != r.end(); ++i)
                m = std::min(m, dt[i]);
            return m;
        },
        [](double a, double b) { return std::min(a, b); });
}

// 2^L for L = 0 .. max_level + 1, exact.
constexpr auto powers_of_two = [] {
    std::array<double, TimestepBins::max_level + 2> p{};
    double x = 1;
    for (double& v : p) {
        v = x;
        x *= 2;
    }
    return p;
}();

// The largest L <= max_level with dt_min 2^L <= dt: the binary exponent of
// dt / dt_min, corrected by the exact test (a product with a power of two
// does not round). No libm call: this runs for every particle at every step.
std::uint8_t level_of(double dt, double dt_min) {
    constexpr int top = TimestepBins::max_level;
    if (!(dt < dt_min * powers_of_two[top])) return top;
    const auto bits = std::bit_cast<std::uint64_t>(dt / dt_min);
    int L = std::clamp(static_cast<int>((bits >> 52) & 0x7ff) - 1023, 0, top);
    while (L > 0 && dt_min * powers_of_two[L] > dt)
        --L;
    while (L < top && dt_min * powers_of_two[L + 1] <= dt)
        ++L;
    return static_cast<std::uint8_t>(L);
}

// The particles the first sweep must visit: those above level gap and above
// the lowest level in their block's halo plus gap (no neighbour can lower
// the others). Without halos, every particle above level gap.
std::vector<std::uint32_t> first_work(const std::vector<std::uint8_t>& level,
                                      const BlockLayout& blocks) {
    constexpr int gap = TimestepBins::limiter_gap;
    const std::size_t n = level.size();
    std::vector<std::uint32_t> work;
    if (!blocks.halos) {
        for (std::size_t i = 0; i < n; ++i)
            if (level[i] > gap) work.push_back(static_cast<std::uint32_t>(i));
        return work;
    }
    const auto& halos = *blocks.halos;
    std::vector<int> lowest(halos.size(), TimestepBins::max_level);
    for (std::size_t i = 0; i < n; ++i) {
        int& lo = lowest[i / blocks.size];
        lo = std::min<int>(lo, level[i]);
    }
    for (std::size_t b = 0; b < halos.size(); ++b) {
        int halo_lowest = TimestepBins::max_level;
        for (const std::uint32_t h : halos[b])
            halo_lowest = std::min(halo_lowest, lowest[h]);
        const int bar = std::max(gap, halo_lowest + gap);
        for (std::size_t i = b * blocks.size; i < std::min(n, (b + 1) * blocks.size); ++i)
            if (level[i] > bar) work.push_back(static_cast<std::uint32_t>(i));
    }
    return work;
}

// The limiter as Jacobi sweeps to its fixed point: a sweep lowers L_i to
// min_j L_j + gap from the sweep before, so neither the particles' order nor
// the threads' matters. The first sweep visits the particles above level gap
// (the others can never be lowered), later ones only the neighbours of a
// particle the sweep before lowered (the lists are symmetric); a drop travels
// gap levels per hop, so there are at most max_level / gap + 1 sweeps.
template <class Lists>
void limit(std::vector<std::uint8_t>& level, const Lists& lists, const BlockLayout& blocks) {
    constexpr int gap = TimestepBins::limiter_gap;
    const std::size_t n = level.size();
    std::vector<std::uint32_t> work = first_work(level, blocks);
    if (work.empty()) return;
    std::vector<std::uint8_t> next = level;
    std::vector<std::atomic<std::uint8_t>> dirty(n);
    while (!work.empty()) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, work.size(), grain / 4),
                          [&](const auto& r) {
                              for (std::size_t w = r.begin(); w != r.end(); ++w) {
                                  const std::uint32_t i = work[w];
                                  int L = level[i];
                                  for (const std::uint32_t j : lists.of(i))
                                      L = std::min(L, level[j] + gap);
                                  if (L == level[i]) continue;
                                  next[i] = static_cast<std::uint8_t>(L);
                                  for (const std::uint32_t j : lists.of(i))
                                      dirty[j].store(1, std::memory_order_relaxed);
                              }
                          });
        for (const std::uint32_t i : work)
            level[i] = next[i];
        work.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (dirty[i].load(std::memory_order_relaxed)) {
                dirty[i].store(0, std::memory_order_relaxed);
                if (level[i] > gap) work.push_back(static_cast<std::uint32_t>(i));
            }
    }
}

template <class Lists>
TimestepBins bins_of(std::span<const double> dt, const Lists& lists, const BlockLayout& blocks) {
    TimestepBins bins;
    const std::size_t n = dt.size();
    bins.dt_min = smallest(dt);
    bins.level.resize(n);
    if (n == 0 || !std::isfinite(bins.dt_min)) return bins; // no limit anywhere: one level
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
            bins.level[i] = level_of(dt[i], bins.dt_min);
    });
    limit(bins.level, lists, blocks);
    return bins;
}

} // namespace

TimestepBins timestep_bins(std::span<const double> dt, const NeighbourLists& lists,
                           const BlockLayout& blocks) {
    return bins_of(dt, lists, blocks);
}
TimestepBins timestep_bins(std::span<const double> dt, const InteractionLists& lists,
                           const BlockLayout& blocks) {
    return bins_of(dt, lists, blocks);
}

void limit_levels(std::vector<std::uint8_t>& level, const InteractionLists& lists,
                  const BlockLayout& blocks) {
    limit(level, lists, blocks);
}

std::vector<std::size_t> TimestepBins::histogram() const {
    std::vector<std::size_t> h;
    for (const std::uint8_t L : level) {
        if (L >= h.size()) h.resize(L + 1u, 0);
        ++h[L];
    }
    return h;
}

double TimestepBins::update_fraction() const {
    if (level.empty()) return 1.0;
    // Summed per level, in level order: the same bits for any thread count.
    const auto h = histogram();
    double sum = 0;
    for (std::size_t L = 0; L < h.size(); ++L)
        sum += std::ldexp(static_cast<double>(h[L]), -static_cast<int>(L));
    return sum / static_cast<double>(level.size());
}

} // namespace engine
