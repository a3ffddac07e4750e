// Individual timesteps as a hierarchy of power-of-two steps (docs/design.md
// section 3.1). When every particle is synchronised, a cycle begins: its
// length T is the longest step the particles' bins allow (engine/
// timestep_bins.hpp), capped by the caller's dt_max, and it is cut into
// 2^30 ticks. Particle i steps 2^j ticks at a time (step_ticks) from the
// tick its step began at (step_begin), both in the particle store, so that
// they move with the particles when the store is sorted and go into
// checkpoints. The clock goes from one step's end to the next; the
// particles whose step ends there are active (the others only drift). After
// its forces, an active particle takes the largest power-of-two step its
// limits allow, at most twice its last, at most 4x its neighbours' shortest,
// and one that divides the present tick (a step always begins at a multiple
// of its own length); a neighbour asleep on a step more than 4x longer is
// woken. With one level every particle takes every step together: the
// global scheme, bit for bit.
//
//   clock.begin_cycle(p, bins, dt, lists, layout, t, dt_max, levels); // when synchronised()
//   const double next = clock.next_tick();
//   clock.activate(p, next, per_block, active, step); // who is updated, over what
//   ... drift, the graph on the active particles ...
//   clock.advance(p, next, limits, list);         // new steps; the clock moves on
//   auto woken = clock.limit_and_wake(p, list, active, lists); // within 4x of the neighbours
//   integrator.shorten(p, woken.index, woken.old_ticks, clock.delta());
//   clock.reindex_blocks(p, changed);              // the blocks whose steps changed
//
// A substep with few active particles costs little here: the clock keeps
// each block's earliest step end, so it reads only the blocks that end next.
#pragma once

#include "engine/particles.hpp"
#include "engine/timestep_bins.hpp"

#include <span>
#include <vector>

namespace engine {

template <int Dim>
class TimestepHierarchy {
public:
    static constexpr int tick_bits = TimestepBins::max_level;
    static constexpr double cycle_ticks = double(1u << tick_bits);

    bool synchronised() const { return tick_ == 0; }
    double tick() const { return tick_; }
    double delta() const { return tick_length_; } // seconds per tick
    double time() const { return start_ + tick_ * tick_length_; }

    // At a synchronised time t: the cycle [t, t + T], T the longest step
    // `bins` allow but at most `levels` levels above the shortest (levels =
    // 1: one global step) and at most dt_max; then each particle's first
    // step, the longest T / 2^k within its own limit dt[i], under the limiter
    // over `lists` (a factor 4 between neighbours).
    void begin_cycle(Particles<Dim>& p, const TimestepBins& bins, std::span<const double> dt,
                     const InteractionLists& lists, const BlockLayout& blocks, double t,
                     double dt_max, int levels);
    // The tick at which the next step ends (from each block's earliest end:
    // no sweep over the particles).
    double next_tick() const;
    // The particles whose step ends at `next`, per block of `block_size`
    // (ascending), found from the blocks' earliest ends: only those blocks'
    // particles are read. active[i] is 1 exactly for them (the last call's
    // are cleared through `per_block`, which holds them); step[i] their
    // steps in seconds (the others' entries are left as they were).
    void activate(const Particles<Dim>& p, double next,
                  std::vector<std::vector<std::uint32_t>>& per_block, std::vector<char>& active,
                  std::vector<double>& step) const;
    // After the active particles' forces: their next steps from their
    // limits (seconds, store order), and the clock at `next`. Throws
    // NumericalError when a limit falls below one tick.
    void advance(Particles<Dim>& p, double next, std::span<const double> limits,
                 std::span<const std::uint32_t> active_list);
    // The earliest step end of each block, after steps changed: every block
    // (after a sort of the store, or a restore), or the listed ones.
    void index_blocks(const Particles<Dim>& p, std::size_t block_size);
    void reindex_blocks(const Particles<Dim>& p, std::span<const std::uint32_t> blocks);

    // Within a cycle, after advance() at a tick that is not the cycle's end:
    // each active particle's new step is cut to at most 4x its neighbours'
    // shortest, and an inactive neighbour whose step is more than 4x an
    // active particle's is woken (Saitoh & Makino 2009; Durier & Dalla
    // Vecchia 2012): its step is cut to end when that particle's next step
    // ends (the earliest such end, where several wake it), so that a shock
    // is never missed by a particle asleep on a long step. The cut step need
    // not be a power of two; the one after it is, and divides its start.
    // Returns the woken particles (store order) with their steps before the
    // cut, in ticks, for Integrator::shorten.
    struct Woken {
        std::vector<std::uint32_t> index;
        std::vector<double> old_ticks;
    };
    // active_list: the active particles (ascending), active[i] their flags.
    Woken limit_and_wake(Particles<Dim>& p, std::span<const std::uint32_t> active_list,
                         const std::vector<char>& active, const InteractionLists& lists) const;

    // {start, tick length, tick}: for checkpoints.
    std::vector<double> save() const { return {start_, tick_length_, tick_}; }
    void restore(const std::vector<double>& s);

private:
    double block_end(const Particles<Dim>& p, std::size_t b) const;
    double start_ = 0, tick_length_ = 0, tick_ = 0;
    std::size_t block_size_ = 0;
    std::vector<double> block_end_; // per block: the earliest begin + ticks in it
};

extern template class TimestepHierarchy<1>;
extern template class TimestepHierarchy<2>;
extern template class TimestepHierarchy<3>;

} // namespace engine
