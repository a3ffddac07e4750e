// Kick-drift-kick leapfrog over the evolved variables the scene's effects
// declare (physics::Evolved), with their start-of-step copies (physics::Keep).
//
//   engine::Integrator<3> kdk(effects);
//   kdk.start(p);                          // y_half = y_pred = y
//   kdk.open_and_drift(p, box, dt, blocks, block_size); // y_half, y_pred; x += dt v_half
//   kdk.close(p, dt, active);              // y = y_half + dt/2 dy/dt, per block in the graph
//
// Nothing here is specific to one effect: a new evolved variable is a line in
// its effect's declaration.
#pragma once

#include "engine/checks.hpp"
#include "engine/neighbours.hpp"
#include "engine/particles.hpp"
#include "physics/effect.hpp"

#include <span>
#include <vector>

namespace engine {

template <int Dim>
class Integrator {
public:
    explicit Integrator(const std::vector<physics::Effect<Dim>>& effects);

    // Half-step and predicted copies equal to the full-step values.
    void start(Particles<Dim>& p) const;
    // Opening kick, prediction, drift of the positions (periodic wrap) and the
    // start-of-step copies, one parallel sweep over blocks. Returns the first
    // non-finite value it wrote (block order), if any.
    NonFinite open_and_drift(Particles<Dim>& p, const Box<Dim>& box, double dt, std::size_t blocks,
                             std::size_t block_size) const;
    // Individual timesteps (engine/timestep_hierarchy.hpp), drifted on
    // demand (engine/lazy_drift.hpp): each listed block goes from the tick
    // it was left at, from[b], to tick `next` (`delta` seconds each). Its
    // particles whose step began at from[b] take their opening kick of half
    // their step (step_ticks) first; every particle of the block drifts and
    // is predicted to `next`. With every particle in one step and every
    // block listed it is the sweep above, bit for bit.
    NonFinite open_and_drift(Particles<Dim>& p, const Box<Dim>& box, double next, double delta,
                             std::span<const std::uint32_t> blocks, std::span<const double> from,
                             std::size_t block_size) const;
    // The largest speed block b's particles will drift with from tick
    // `from` (where the block was left) until their next kick: the half-step
    // velocity, or, for a particle whose step begins at `from` and whose
    // opening kick is still to come, that kick's. 0 without a velocity.
    double drift_speed(const Particles<Dim>& p, std::size_t b, std::size_t block_size, double from,
                       double delta) const;
    // Individual timesteps: particle index[k]'s step was cut from old_ticks[k]
    // to step_ticks ticks after its opening kick; takes back the part of that
    // kick it will not use, so that its half step is the cut step's.
    void shorten(Particles<Dim>& p, std::span<const std::uint32_t> index,
                 std::span<const double> old_ticks, double delta) const;
    // Closing kick of the given particles; `step`: each particle's own step
    // (empty: dt for all).
    void close(Particles<Dim>& p, double dt, std::span<const std::uint32_t> active,
               std::span<const double> step = {}) const;

    // What the closing kick reads (own) and writes, for the graph's edges.
    physics::Access closing_access() const;
    // What the opening sweep writes (checked for NaN after it).
    FieldSet drift_writes() const;
    const std::vector<physics::Evolved>& evolved() const { return evolved_; }

private:
    // Over `count` blocks, the k-th being block_of(k), each with steps.at(b)'s schedule.
    template <class Schedules, class BlockOf>
    NonFinite sweep(Particles<Dim>& p, const Box<Dim>& box, const Schedules& steps,
                    std::size_t count, const BlockOf& block_of, std::size_t block_size) const;
    std::vector<physics::Evolved> evolved_;
    std::vector<physics::Keep> keep_;
    int velocity_ = -1; // the evolved velocity's index in evolved_ (-1: none)
};

extern template class Integrator<1>;
extern template class Integrator<2>;
extern template class Integrator<3>;

} // namespace engine
