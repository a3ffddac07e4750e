// The step's stages, derived from the scene's effects: which shared passes
// run, what each node reads (own, halo) and writes, and the per-block bodies
// that call the passes and the effects' terms through checked views. A stage
// no effect needs is not built (constant-alpha hydro has no gradient and no
// switch stage).
//
//   engine::StepPlan<3> plan(effects, state);
//   graph.build(plan.stages(), halos);
//   graph.run(schedule);  plan.check_errors(step, time);
#pragma once

#include "engine/diagnostics.hpp"
#include "engine/force_walks.hpp"
#include "engine/integrator.hpp"
#include "engine/neighbour_maintenance.hpp"
#include "engine/particles.hpp"
#include "engine/step_graph.hpp"
#include "physics/effect.hpp"
#include "physics/kernels.hpp"

#include <map>
#include <span>
#include <string>
#include <vector>

namespace engine {

// What the stage bodies need from the simulation, by reference.
template <int Dim>
struct StepState {
    Particles<Dim>& particles;
    const physics::FieldColumns& columns;
    NeighbourMaintenance<Dim>& neighbours; // compacted per block by the step
    const Integrator<Dim>& integrator;
    DiagnosticReducer<Dim>& diagnostics;
    const double& dt;
    const double& time; // at the start of the step being taken
    physics::AnyKernel kernel;
    physics::PeriodicWrap<Dim> wrap;
    double hfact, h_tolerance;
};

// One participant of a stage: who it is and what it declared.
struct Participant {
    std::string who;
    physics::Access access;
    // A pair term's reads and writes that go through the force walk, not its
    // view: the fields the shared pair gathers, the shared sums it adds to.
    physics::Access through_walk{};
};

template <int Dim>
class StepPlan {
public:
    StepPlan(const std::vector<physics::Effect<Dim>>& effects, StepState<Dim> state);

    // The graph's stages (name, access, per-block body with its NaN check).
    std::vector<Stage> stages();
    // The density solve on every block, then the effects' start hooks (B/rho
    // from the initial B); false when some h outgrew the lists.
    bool start();
    // The effects' prepare hooks (serially, once per step before the graph).
    void prepare();
    // Per-block active particles: every particle of the block.
    void set_blocks(std::size_t blocks, std::size_t block_size, std::size_t n);
    // Individual timesteps: only the particles in per_block[b] (ascending,
    // each in block b) are updated, each over its own step[i] (engine/
    // timestep_hierarchy.hpp); blocks left without one do nothing. step must
    // stay valid until the next call. A global node (an external_reduce or
    // reduce hook) then sees the active particles of every block, in
    // particle order.
    void set_active(const std::vector<std::vector<std::uint32_t>>& per_block,
                    std::span<const double> step);
    // The particles the last set_active made active, ascending (every one
    // before any call).
    std::span<const std::uint32_t> active_particles() const { return all_; }

    // After a run: throws NumericalError naming the stage, the particle that
    // carries the bad value, the step and the time.
    void check_errors(std::size_t step, double time) const;
    double min_dt() const;
    // Each particle's largest allowed step after the last graph run (store order).
    std::span<const double> particle_dt() const { return particle_dt_; }
    void restore_particle_dt(const std::vector<double>& dt) { particle_dt_ = dt; }
    bool h_limited() const;
    std::size_t density_evaluations() const;
    // Solves of the last run that fell back to bisection, and the first
    // particle (block order) whose solve did not converge, or -1.
    std::size_t density_bisections() const;
    long density_unconverged() const;
    // The first particle (block order) of the last density solve, in the
    // graph or in start(), whose h wanted more than its list holds, or -1.
    long density_first_limited() const;
    // Everyone who takes part in each stage, with their declarations
    // (for the dead-work audit and the stage table).
    // The columns a participant's view has handed out so far (nullptr for
    // one that reaches the store without a view).
    const physics::AccessLog* access_log(const std::string& who) const {
        const auto it = access_logs_.find(who);
        return it == access_logs_.end() ? nullptr : &it->second;
    }
    const std::vector<std::pair<std::string, std::vector<Participant>>>& participants() const {
        return participants_;
    }

private:
    // Block b's context for walks after the interaction lists are compacted.
    physics::BlockContext<Dim> context(std::size_t b) const;
    // The same with the candidate lists only (before and in the density solve).
    physics::BlockContext<Dim> candidate_context(std::size_t b) const;
    Stage make_stage(std::string name, const std::vector<Participant>& who,
                     std::function<void(std::size_t)> body, bool global = false,
                     bool holds_back_all = true);
    // The builders of stages(), one per pass, each adding its stage (none
    // when no effect needs it) with its participants and their views.
    using Hooks = std::vector<std::pair<physics::BlockBody<Dim>, physics::FieldView>>;
    physics::FieldView view(const std::string& who, const physics::Access& a);
    Hooks hooks_at(physics::Stage stage, std::vector<Participant>& who);
    void add_hook_stage(std::vector<Stage>& st, const char* name, physics::Stage stage, bool global,
                        bool holds_back_all = true);
    template <class K>
    void add_density_stage(std::vector<Stage>& st);
    void add_interactions_stage(std::vector<Stage>& st);
    template <class K>
    void add_gradient_stage(std::vector<Stage>& st);
    void add_force_stage(std::vector<Stage>& st);
    void add_integrate_stage(std::vector<Stage>& st);
    void add_subcycle_stages(std::vector<Stage>& st);

    const std::vector<physics::Effect<Dim>>& effects_;
    StepState<Dim> s_;
    ForceWalkRunner<Dim> force_walk_;
    std::vector<std::vector<std::uint32_t>> active_;
    std::vector<std::uint32_t> all_; // a global node's particles: every one, or the active ones
    std::span<const double> step_;   // each particle's own step; empty: the global dt
    std::size_t block_size_ = 0;
    std::vector<std::pair<std::string, std::vector<Participant>>> participants_;
    std::map<std::string, physics::AccessLog> access_logs_; // by participant, stable addresses
    std::vector<physics::Access> stage_access_;
    // Per stage, per block: the first non-finite output (particle, field).
    std::vector<std::vector<std::pair<long, Field>>> failure_;
    std::vector<double> block_dt_;
    std::vector<double> particle_dt_; // written per particle by the integrate stage
    std::vector<char> block_h_limited_;
    std::vector<std::size_t> block_evals_;
    std::vector<std::size_t> block_bisections_;
    std::vector<long> block_unconverged_;
    std::vector<long> block_first_limited_;
};

extern template class StepPlan<1>;
extern template class StepPlan<2>;
extern template class StepPlan<3>;

} // namespace engine
