// The engine: a scene's effects, the particle store, neighbour maintenance,
// the step graph and the integrator.
//
//   engine::Simulation<1> sim(scene, std::move(particles));
//   sim.initialise();                         // density, forces, first dt
//   while (sim.time() < t_end) sim.step(t_end - sim.time());
//   double e = sim.diagnostics()["total"];
//
// Each step is kick-drift-kick leapfrog with a global timestep: the opening
// kick and drift are one sweep, then the graph runs the stages the scene's
// effects need (density+grad-h, gradients, switches, forces, the closing kick
// and diagnostics) per block. A step waits twice: for the drift sweep (and a
// neighbour rebuild when the lists are no longer valid) before the graph, and
// for the whole graph at its end, where the blocks' timestep limits and
// diagnostics are combined in block order into the next dt. Everything specific to an effect is in
// its declaration (physics/effects/), listed once in engine/scene_effects.cpp.
#pragma once

#include "engine/checks.hpp"
#include "engine/diagnostics.hpp"
#include "engine/engine_state.hpp"
#include "engine/integrator.hpp"
#include "engine/lazy_drift.hpp"
#include "engine/neighbour_maintenance.hpp"
#include "engine/particles.hpp"
#include "engine/scene.hpp"
#include "engine/step_graph.hpp"
#include "engine/step_plan.hpp"
#include "engine/timers.hpp"
#include "engine/timestep_bins.hpp"
#include "engine/timestep_hierarchy.hpp"

#include <memory>
#include <string>
#include <vector>

namespace engine {

struct StepStats {
    std::size_t rebuilds = 0;
    std::size_t graph_builds = 0;        // rebuilds whose block halos changed (a new task graph)
    std::size_t density_evaluations = 0; // kernel-sum passes, summed over particles
    std::size_t reruns = 0;              // steps repeated because h outgrew the lists
    std::size_t bisections = 0;          // h solves where Newton-Raphson gave way to bisection
    double particle_updates = 0;         // particles whose forces a step computed, summed
    std::size_t woken = 0;               // individual steps cut short by a neighbour's
    double blocks_drifted = 0;           // individual steps: blocks drifted, summed over substeps
    // Wall seconds of the rebuild phases, summed over rebuilds.
    double sort = 0, permute = 0, tree = 0, query = 0, halos = 0, graph = 0;
    // With the timestep bins tracked: particle updates the steps took (N per
    // step) and what individual steps in those bins would have taken.
    double global_updates = 0, individual_updates = 0;
};

template <int Dim>
class Simulation {
public:
    // Throws std::invalid_argument for unsupported scenes or bad initial conditions.
    // `extra`: effects of the caller's own, run after the scene's.
    Simulation(Scene<Dim> scene, Particles<Dim> initial,
               std::vector<physics::Effect<Dim>> extra = {});
    ~Simulation();
    Simulation(const Simulation&) = delete; // the plan refers to the effects and the store
    Simulation& operator=(const Simulation&) = delete;

    // Neighbours, density and forces at t = 0, and the first timestep.
    void initialise();
    // Throws SupportExceedsBox when a particle's kernel support, at its
    // present h, does not fit twice into the periodic box (checked again by
    // every neighbour search); cheap, so a caller can refuse bad input first.
    void check_support_fits_box() const;
    // One step of min(dt_cfl, dt_max); returns the dt taken. With individual
    // timesteps, one substep: from one particle step's end to the next
    // (within a cycle that ends at most dt_max after its start).
    double step(double dt_max);
    // Every particle at the same time: always with global steps, at the end
    // of each cycle with individual ones. Diagnostics are taken only then.
    bool synchronised() const { return !individual_ || clock_.synchronised(); }

    // Everything the next step depends on (see engine/engine_state.hpp).
    EngineState save_state() const;
    // Continues from a saved state instead of initialise(): the simulation
    // must have been built from the same scene (same effects and particle
    // count). Throws std::invalid_argument naming what does not match.
    void restore_state(const EngineState& state);

    double time() const { return time_; }
    double next_dt() const { return dt_next_; }
    std::size_t steps() const { return steps_; }
    const Particles<Dim>& particles() const { return p_; }
    Particles<Dim>& particles() { return p_; }
    const Scene<Dim>& scene() const { return scene_; }
    const std::vector<physics::Effect<Dim>>& effects() const { return effects_; }
    double hfact() const { return hfact_; }
    const DiagnosticTable& diagnostics() const { return diagnostics_; }
    const NeighbourLists& neighbours() const { return neighbours_.lists(); }
    // Candidate and interaction lists, block halos, the last rebuild's phases.
    const NeighbourMaintenance<Dim>& neighbour_maintenance() const { return neighbours_; }
    // Individual timesteps: the tick each block was last drifted to (engine/lazy_drift.hpp).
    const LazyDrift& lazy_drift() const { return lazy_; }
    const TimestepHierarchy<Dim>& clock() const { return clock_; }
    const StepGraph& graph() const { return graph_; }
    const StepPlan<Dim>& plan() const { return plan_; }
    const Integrator<Dim>& integrator() const { return integrator_; }
    std::size_t block_size() const { return neighbours_.block_size(); }
    std::size_t block_count() const { return graph_.block_count(); }
    const StageTimers& timers() const { return timers_; }
    const StepStats& stats() const { return stats_; }

    void set_schedule(Schedule s) { schedule_ = s; }
    // Computes the timestep bins after every graph run and counts the
    // updates individual steps would take (StepStats); off by default.
    void track_timestep_bins(bool on) { track_bins_ = on; }
    // The bins of the next step (empty unless tracked).
    const TimestepBins& timestep_bins() const { return bins_; }
    // Keeps every node run of every step for a Chrome trace (memory grows).
    void enable_trace(bool on) { timers_.keep_events = on; }
    // Replays every graph run on these simulated thread counts (StageTimers::replayed).
    void replay_schedule_on(std::vector<int> workers) { timers_.replay_on(std::move(workers)); }

private:
    void allocate();
    void refresh_columns();
    void rebuild_neighbours();
    void check_neighbours(); // the validity test, timed; a rebuild where it fails
    void run_graph();
    void update_bins();
    double substep(double dt_max);
    void activate(); // the particles whose step ends at next_tick_ (individual steps)
    void begin_cycle(double dt_max);
    void drift_to_next(std::span<const std::uint32_t> blocks);
    void throw_drift_error(const NonFinite& bad) const;
    void set_drift_speeds(std::span<const std::uint32_t> blocks);
    std::string outgrowing() const; // names the particle whose h outgrew its list

    Scene<Dim> scene_;
    Particles<Dim> p_;
    double hfact_;
    std::vector<physics::Effect<Dim>> effects_;
    physics::FieldColumns columns_{};
    NeighbourMaintenance<Dim> neighbours_;
    Integrator<Dim> integrator_;
    DiagnosticReducer<Dim> reducer_;
    DiagnosticTable diagnostics_;
    StepPlan<Dim> plan_;
    StepGraph graph_;
    BlockHalos graph_halos_; // the halos graph_ was built from
    Schedule schedule_ = Schedule::graph;
    bool track_bins_ = false;
    TimestepBins bins_;
    // Individual timesteps: the clock, this substep's end, who it updates.
    bool individual_ = false;
    TimestepHierarchy<Dim> clock_;
    double next_tick_ = 0;
    bool in_substep_ = false;
    std::vector<char> active_mask_;
    std::vector<double> own_step_;
    std::vector<std::vector<std::uint32_t>> active_per_block_;
    std::vector<std::uint32_t> active_blocks_, changed_blocks_; // ascending
    LazyDrift lazy_; // which tick each block was drifted to
    std::vector<double> lag_;
    std::size_t active_count_ = 0;
    double dt_ = 0, dt_next_ = 0, time_ = 0;
    std::size_t steps_ = 0;
    StepStats stats_;
    StageTimers timers_;
};

extern template class Simulation<1>;
extern template class Simulation<2>;
extern template class Simulation<3>;

} // namespace engine
