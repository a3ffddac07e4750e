// Drift on demand for individual timesteps (as SWIFT drifts its cells): a
// substep drifts only the blocks it reads, the blocks holding active
// particles and their halos; every other block keeps the positions and
// predictions of the tick it was last drifted to, and a bound on how fast
// its particles move, so that the neighbour check can still see how far
// every particle may have gone.
//
//   engine::LazyDrift lazy;
//   lazy.reset(blocks, 0);                           // every block at tick 0
//   auto read = lazy.select(active_blocks, halos);   // what this substep drifts
//   kdk.open_and_drift(p, box, next, delta, read, lazy.ticks(), block_size);
//   lazy.drifted(read, next);
//   lazy.set_speed(b, kdk.drift_speed(p, b, ...));    // after a block's steps change
//   double moved = lazy.lag(b, next, delta);          // bound, 0 for a drifted block
//
// Deterministic: which blocks drift depends on the active set alone, so the
// same substeps give the same bits for any thread count and schedule.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace engine {

class LazyDrift {
public:
    // Every one of `blocks` drifted to `tick`, none moving (speeds 0: set them).
    void reset(std::size_t blocks, double tick) {
        tick_.assign(blocks, tick);
        speed_.assign(blocks, 0.0);
    }
    std::size_t blocks() const { return tick_.size(); }
    // The tick each block's positions and predictions are at.
    std::span<const double> ticks() const { return tick_; }

    // The blocks a substep reads, ascending: every block in the halo of an
    // active block (a halo holds its own block).
    template <class Halos>
    std::span<const std::uint32_t> select(std::span<const std::uint32_t> active,
                                          const Halos& halos) {
        mark_.assign(tick_.size(), 0);
        for (const std::uint32_t b : active)
            for (const std::uint32_t c : halos[b])
                mark_[c] = 1;
        return marked();
    }
    // The blocks not at `tick` (a neighbour rebuild sorts every particle, so
    // it drifts them all first), ascending.
    std::span<const std::uint32_t> behind(double tick) {
        mark_.assign(tick_.size(), 0);
        for (std::size_t b = 0; b < tick_.size(); ++b)
            mark_[b] = tick_[b] != tick;
        return marked();
    }
    std::span<const std::uint32_t> all() {
        mark_.assign(tick_.size(), 1);
        return marked();
    }
    void drifted(std::span<const std::uint32_t> blocks, double tick) {
        for (const std::uint32_t b : blocks)
            tick_[b] = tick;
    }

    // The largest speed block b's particles drift with until their next kick.
    void set_speed(std::size_t b, double speed) { speed_[b] = speed; }
    // How far block b's particles may have moved since their positions were
    // written, at `tick` of `delta` seconds each: 0 for a block drifted to it.
    double lag(std::size_t b, double tick, double delta) const {
        return speed_[b] * ((tick - tick_[b]) * delta);
    }

    // For checkpoints: each block's tick, then each block's speed.
    std::vector<double> save() const {
        std::vector<double> s(tick_);
        s.insert(s.end(), speed_.begin(), speed_.end());
        return s;
    }
    void restore(const std::vector<double>& s, std::size_t blocks) {
        if (s.size() != 2 * blocks)
            throw std::invalid_argument("lazy drift state has " + std::to_string(s.size()) +
                                        " values, not 2 per block for " + std::to_string(blocks) +
                                        " blocks");
        tick_.assign(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(blocks));
        speed_.assign(s.begin() + static_cast<std::ptrdiff_t>(blocks), s.end());
    }

private:
    std::span<const std::uint32_t> marked() {
        chosen_.clear();
        for (std::size_t b = 0; b < mark_.size(); ++b)
            if (mark_[b]) chosen_.push_back(static_cast<std::uint32_t>(b));
        return chosen_;
    }
    std::vector<double> tick_, speed_;
    std::vector<char> mark_;
    std::vector<std::uint32_t> chosen_;
};

} // namespace engine
