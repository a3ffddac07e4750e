#include "engine/step_plan.hpp"

#include "engine/checks.hpp"
#include "engine/force_walks.hpp"
#include "engine/shared_passes.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace engine {

using physics::Access;
using physics::FieldView;

namespace {
// The stages whose per-block bodies run hooks; the gradient and force walks
// take terms instead, so a hook declared there would never run.
template <int Dim>
void check_hook_stages(const std::vector<physics::Effect<Dim>>& effects) {
    for (const auto& e : effects)
        for (const auto& h : e.hooks)
            if (h.stage == physics::Stage::gradients || h.stage == physics::Stage::forces ||
                h.stage == physics::Stage::count)
                throw std::invalid_argument(
                    "effect '" + e.name + "' declares a hook at stage '" +
                    (h.stage == physics::Stage::count ? "count" : physics::stage_name(h.stage)) +
                    "', which runs no hooks: the gradient walk takes gradient terms and the force "
                    "walk pair terms and own-particle force terms (physics/effect.hpp)");
}
} // namespace

template <int Dim>
StepPlan<Dim>::StepPlan(const std::vector<physics::Effect<Dim>>& effects, StepState<Dim> state)
    : effects_(effects), s_(std::move(state)) {
    check_hook_stages(effects_);
    std::vector<const physics::PairTermDeclaration*> terms;
    for (const auto& e : effects_)
        for (const auto& t : e.pair_terms)
            terms.push_back(&t);
    force_walk_ = find_force_walk<Dim>(terms, s_.kernel);
}

template <int Dim>
void StepPlan<Dim>::set_blocks(std::size_t blocks, std::size_t block_size, std::size_t n) {
    active_.assign(blocks, {});
    for (std::size_t b = 0; b < blocks; ++b)
        for (std::size_t i = b * block_size; i < std::min(n, (b + 1) * block_size); ++i)
            active_[b].push_back(static_cast<std::uint32_t>(i));
    all_.resize(n);
    std::iota(all_.begin(), all_.end(), 0u);
    block_size_ = block_size;
    step_ = {};
    block_dt_.assign(blocks, 0);
    particle_dt_.assign(n, 0);
    block_h_limited_.assign(blocks, 0);
    block_bisections_.assign(blocks, 0);
    block_unconverged_.assign(blocks, -1);
    block_first_limited_.assign(blocks, -1);
    block_evals_.assign(blocks, 0);
}

template <int Dim>
void StepPlan<Dim>::set_active(const std::vector<std::vector<std::uint32_t>>& per_block,
                               std::span<const double> step) {
    if (per_block.size() != active_.size())
        throw std::logic_error("set_active: " + std::to_string(per_block.size()) +
                               " blocks of active particles for " + std::to_string(active_.size()) +
                               " blocks");
    all_.clear();
    for (std::size_t b = 0; b < active_.size(); ++b) {
        active_[b] = per_block[b];
        all_.insert(all_.end(), active_[b].begin(), active_[b].end()); // blocks in particle order
    }
    step_ = step;
    // A block without active particles runs no density solve: its counts and
    // flags are this substep's (none), not those of its last active one.
    std::fill(block_evals_.begin(), block_evals_.end(), 0);
    std::fill(block_bisections_.begin(), block_bisections_.end(), 0);
    std::fill(block_h_limited_.begin(), block_h_limited_.end(), 0);
    std::fill(block_unconverged_.begin(), block_unconverged_.end(), -1);
    std::fill(block_first_limited_.begin(), block_first_limited_.end(), -1);
}

template <int Dim>
physics::BlockContext<Dim> StepPlan<Dim>::context(std::size_t b) const {
    auto ctx = candidate_context(b);
    ctx.pair_index = s_.neighbours.interaction_index();
    ctx.pair_count = s_.neighbours.interaction_count();
    return ctx;
}

template <int Dim>
physics::BlockContext<Dim> StepPlan<Dim>::candidate_context(std::size_t b) const {
    physics::BlockContext<Dim> ctx;
    ctx.block = b;
    ctx.active = b < active_.size() ? std::span<const std::uint32_t>(active_[b])
                                    : std::span<const std::uint32_t>(all_);
    const auto& lists = s_.neighbours.lists();
    ctx.offset = lists.offset.data();
    ctx.index = lists.index.data();
    // With individual steps s_.dt is the substep: the clock's, no particle's.
    ctx.dt = step_.empty() ? s_.dt : std::numeric_limits<double>::quiet_NaN();
    ctx.step = step_.empty() ? nullptr : step_.data();
    ctx.time = s_.time + s_.dt;
    ctx.wrap = s_.wrap;
    return ctx;
}

template <int Dim>
Stage StepPlan<Dim>::make_stage(std::string name, const std::vector<Participant>& who,
                                std::function<void(std::size_t)> body, bool global,
                                bool holds_back_all) {
    Access all;
    for (const auto& p : who)
        all |= p.access;
    const std::size_t index = participants_.size();
    participants_.emplace_back(name, who);
    stage_access_.push_back(all);
    failure_.emplace_back();
    // Every stage checks what it wrote, so a NaN names the stage that made it.
    auto checked = [this, index, global, body = std::move(body),
                    writes = all.writes](std::size_t b) {
        body(b);
        const auto active = global ? std::span<const std::uint32_t>(all_) : context(b).active;
        const auto bad = first_non_finite(s_.particles, writes, active);
        failure_[index][b] = {bad.particle, bad.field};
    };
    return {std::move(name),    all.own, all.halo,      all.writes,
            std::move(checked), global,  holds_back_all};
}

template <int Dim>
FieldView StepPlan<Dim>::view(const std::string& who, const Access& a) {
    return FieldView(&s_.columns, a, who, &access_logs_[who]);
}

// The hooks of one stage, with their views.
template <int Dim>
typename StepPlan<Dim>::Hooks StepPlan<Dim>::hooks_at(physics::Stage stage,
                                                      std::vector<Participant>& who) {
    Hooks out;
    for (const auto& e : effects_)
        for (const auto& h : e.hooks)
            if (h.stage == stage) {
                const std::string name = e.name + " (" + physics::stage_name(stage) + ")";
                who.push_back({name, h.access});
                out.emplace_back(h.run, view(name, h.access));
            }
    return out;
}

// A stage made of hooks alone: per block, or one global node over every
// (active) particle.
template <int Dim>
void StepPlan<Dim>::add_hook_stage(std::vector<Stage>& st, const char* name, physics::Stage stage,
                                   bool global, bool holds_back_all) {
    std::vector<Participant> who;
    auto hooks = hooks_at(stage, who);
    if (hooks.empty()) return;
    // Stages before the density solve see the candidate lists only.
    const bool compacted =
        stage != physics::Stage::external && stage != physics::Stage::external_reduce;
    st.push_back(make_stage(
        name, who,
        [this, hooks, global, compacted](std::size_t b) {
            const std::size_t block = global ? active_.size() : b; // global: all_
            const auto ctx = compacted ? context(block) : candidate_context(block);
            for (const auto& [run, v] : hooks)
                run(ctx, v);
        },
        global, holds_back_all));
}

// Density and grad-h, then the equation of state and what else needs rho.
template <int Dim>
template <class K>
void StepPlan<Dim>::add_density_stage(std::vector<Stage>& st) {
    using physics::Stage;
    std::vector<Participant> who{{"density solve", passes::density_access()}};
    auto hooks = hooks_at(Stage::density, who);
    const FieldView solve = view("density solve", passes::density_access());
    st.push_back(make_stage("density", who, [this, solve, hooks](std::size_t b) {
        const auto ctx = candidate_context(b);
        const auto t =
            passes::density_block<Dim, K>(ctx, solve, s_.neighbours.search_radius(),
                                          s_.neighbours.dmax(), s_.hfact, s_.h_tolerance);
        block_evals_[b] = t.evaluations;
        block_bisections_[b] = t.bisections;
        block_unconverged_[b] = t.unconverged;
        block_first_limited_[b] = t.first_limited;
        block_h_limited_[b] = t.h_limited;
        for (const auto& [run, v] : hooks)
            run(ctx, v);
    }));
}

// The interaction lists, once every neighbour's h is final: every
// later walk skips the candidates outside both supports.
template <int Dim>
void StepPlan<Dim>::add_interactions_stage(std::vector<Stage>& st) {
    const Access pairs{
        {Field::position, Field::smoothing_length}, {Field::position, Field::smoothing_length}, {}};
    const FieldView v = view("interaction lists", pairs);
    auto stage =
        make_stage("interactions", {{"interaction lists", pairs}}, [this, v](std::size_t b) {
            std::array<const double*, Dim> x;
            for (int d = 0; d < Dim; ++d)
                x[d] = v.halo(Field::position, d);
            // The active particles only: no one reads an inactive one's list.
            s_.neighbours.compact(candidate_context(b).active, x, v.halo(Field::smoothing_length),
                                  s_.wrap);
        });
    stage.precedes_own = true;
    st.push_back(std::move(stage));
}

// One gradient walk for every term the effects ask for; none, no stage.
template <int Dim>
template <class K>
void StepPlan<Dim>::add_gradient_stage(std::vector<Stage>& st) {
    std::vector<Participant> who;
    std::vector<std::pair<const physics::GradientTerm<Dim>*, FieldView>> terms;
    for (const auto& e : effects_)
        for (const auto& t : e.gradient_terms) {
            who.push_back({e.name + " (gradients)", t.access});
            terms.emplace_back(&t, view(e.name + " (gradients)", t.access));
        }
    if (!terms.empty()) {
        who.insert(who.begin(), {"kernel pairs", passes::gradient_geometry_access()});
        const FieldView geometry = view("kernel pairs", passes::gradient_geometry_access());
        st.push_back(make_stage("gradients", who, [this, geometry, terms](std::size_t b) {
            std::vector<passes::BoundGradientTerm<Dim>> bound;
            for (const auto& [t, v] : terms)
                bound.push_back(t->bind(v));
            passes::gradient_block<Dim, K>(context(b), geometry, bound);
        }));
    }
}

// Every pair term in one walk, each through its effect's view, then the own-particle terms.
template <int Dim>
void StepPlan<Dim>::add_force_stage(std::vector<Stage>& st) {
    std::vector<Participant> who{{"pair geometry", force_walk_.geometry}};
    const Access through_walk{force_walk_.geometry.own, force_walk_.geometry.halo,
                              force_walk_.store.writes};
    std::vector<FieldView> term_views;
    for (const auto& e : effects_)
        for (const auto& t : e.pair_terms) {
            const std::string name = e.name + " (" + t.name + ")";
            who.push_back({name, t.access, through_walk});
            term_views.push_back(view(name, t.access));
        }
    who.push_back({"force walk", force_walk_.store});
    std::vector<std::pair<const physics::ForceTerm<Dim>*, FieldView>> terms;
    for (const auto& e : effects_)
        for (const auto& t : e.force_terms) {
            who.push_back({e.name + " (forces)", t.access});
            terms.emplace_back(&t, view(e.name + " (forces)", t.access));
        }
    const FieldView geometry = view("pair geometry", force_walk_.geometry);
    const FieldView store = view("force walk", force_walk_.store);
    st.push_back(
        make_stage("forces", who, [this, geometry, store, term_views, terms](std::size_t b) {
            std::vector<passes::BoundForceTerm<Dim>> bound;
            for (const auto& [t, v] : terms)
                bound.push_back(t->bind(v));
            force_walk_.run(context(b), geometry, store, term_views, bound);
        }));
}

// Closing kick of every evolved variable and the timestep limits.
template <int Dim>
void StepPlan<Dim>::add_integrate_stage(std::vector<Stage>& st) {
    using physics::Stage;
    std::vector<Participant> who;
    auto hooks = hooks_at(Stage::integrate, who);
    who.push_back({"closing kick", s_.integrator.closing_access()});
    std::vector<std::pair<const physics::TimestepLimit<Dim>*, FieldView>> limits;
    for (const auto& e : effects_)
        for (const auto& l : e.timestep_limits) {
            const std::string name = e.name + " (" + l.name + " timestep)";
            who.push_back({name, l.access});
            limits.emplace_back(&l, view(name, l.access));
        }
    st.push_back(make_stage("integrate", who, [this, hooks, limits](std::size_t b) {
        const auto ctx = context(b);
        for (const auto& [run, v] : hooks)
            run(ctx, v);
        s_.integrator.close(s_.particles, s_.dt, ctx.active, step_);
        constexpr double unlimited = std::numeric_limits<double>::infinity();
        double* dt = particle_dt_.data();
        for (const std::uint32_t i : ctx.active)
            dt[i] = unlimited;
        for (const auto& [l, v] : limits)
            l->lower(ctx, v, dt);
        double block_min = unlimited;
        for (const std::uint32_t i : ctx.active)
            block_min = std::min(block_min, dt[i]);
        block_dt_[b] = block_min;
    }));
}

// Subcycles: one global node whose walks each run on every block before the next.
template <int Dim>
void StepPlan<Dim>::add_subcycle_stages(std::vector<Stage>& st) {
    for (const auto& e : effects_)
        for (const auto& sc : e.subcycles) {
            if (sc.rounds <= 0) continue;
            auto named = [&](const physics::Walk<Dim>& w) { return e.name + " (" + w.name + ")"; };
            std::vector<Participant> who{{named(sc.setup), sc.setup.access}};
            std::vector<std::pair<physics::BlockBody<Dim>, FieldView>> walks;
            for (const auto& w : sc.walks) {
                who.push_back({named(w), w.access});
                walks.emplace_back(w.run, view(named(w), w.access));
            }
            const FieldView setup = view(named(sc.setup), sc.setup.access);
            st.push_back(make_stage(
                sc.name, who,
                [this, run_setup = sc.setup.run, setup, walks, rounds = sc.rounds](std::size_t) {
                    run_setup(context(active_.size()), setup);
                    for (int r = 0; r < rounds; ++r)
                        for (const auto& [run, v] : walks)
                            tbb::parallel_for(std::size_t(0), active_.size(),
                                              [&](std::size_t b) { run(context(b), v); });
                },
                true));
        }
}

// One builder per pass, in the order the graph runs them.
template <int Dim>
std::vector<Stage> StepPlan<Dim>::stages() {
    using physics::Stage;
    participants_.clear();
    stage_access_.clear();
    failure_.clear();
    std::vector<engine::Stage> st;
    // Forces that need only positions and time (driving): first in the list
    // but sharing no field with the density solve, so they run beside it. The
    // global mean removal keeps its results in declared fields: no barrier.
    add_hook_stage(st, "external", Stage::external, false);
    add_hook_stage(st, "external reduce", Stage::external_reduce, true, false);
    std::visit(
        [&](auto kernel) {
            using K = decltype(kernel);
            add_density_stage<K>(st);
            add_interactions_stage(st);
            add_gradient_stage<K>(st);
        },
        s_.kernel);
    add_hook_stage(st, "switches", Stage::switches, false);
    add_force_stage(st);
    // Global reductions between the forces and the kick: one node, block order.
    add_hook_stage(st, "reduce", Stage::reduce, true);
    add_integrate_stage(st);
    add_subcycle_stages(st);
    st.push_back(make_stage("diagnostics", {{"diagnostics", s_.diagnostics.access()}},
                            [this](std::size_t b) { s_.diagnostics.block(context(b)); }));
    for (auto& f : failure_)
        f.assign(std::max<std::size_t>(active_.size(), 1), {-1, Field::position});
    return st;
}

template <int Dim>
bool StepPlan<Dim>::start() {
    const FieldView solve(&s_.columns, passes::density_access(), "density solve");
    std::vector<char> limited(active_.size(), 0);
    std::visit(
        [&](auto kernel) {
            tbb::parallel_for(std::size_t(0), active_.size(), [&](std::size_t b) {
                const auto t = passes::density_block<Dim, decltype(kernel)>(
                    candidate_context(b), solve, s_.neighbours.search_radius(),
                    s_.neighbours.dmax(), s_.hfact, s_.h_tolerance);
                limited[b] = t.h_limited;
                block_first_limited_[b] = t.first_limited;
            });
        },
        s_.kernel);
    if (std::any_of(limited.begin(), limited.end(), [](char c) { return c != 0; })) return false;
    for (const auto& e : effects_)
        for (const auto& h : e.hooks)
            if (h.stage == physics::Stage::start)
                h.run(candidate_context(active_.size()),
                      FieldView(&s_.columns, h.access, e.name + " (start)"));
    return true;
}

template <int Dim>
void StepPlan<Dim>::prepare() {
    for (const auto& e : effects_)
        for (const auto& h : e.hooks)
            if (h.stage == physics::Stage::prepare)
                h.run(candidate_context(active_.size()),
                      FieldView(&s_.columns, h.access, e.name + " (prepare)"));
}

template <int Dim>
void StepPlan<Dim>::check_errors(std::size_t step, double time) const {
    for (std::size_t s = 0; s < failure_.size(); ++s)
        for (const auto& [particle, field] : failure_[s])
            if (particle >= 0) {
                std::ostringstream os;
                os << "non-finite " << field_name(field) << " in stage '" << participants_[s].first
                   << "' at step " << step << " (t = " << time << "): "
                   << blame(s_.particles, s_.neighbours.lists(), stage_access_[s],
                            static_cast<std::size_t>(particle), field);
                throw NumericalError(os.str());
            }
}

template <int Dim>
double StepPlan<Dim>::min_dt() const {
    double dt = std::numeric_limits<double>::infinity();
    for (double d : block_dt_) // block order: the same for any thread count
        dt = std::min(dt, d);
    return dt;
}

template <int Dim>
bool StepPlan<Dim>::h_limited() const {
    return std::any_of(block_h_limited_.begin(), block_h_limited_.end(),
                       [](char c) { return c != 0; });
}

template <int Dim>
std::size_t StepPlan<Dim>::density_evaluations() const {
    return std::accumulate(block_evals_.begin(), block_evals_.end(), std::size_t(0));
}

template <int Dim>
std::size_t StepPlan<Dim>::density_bisections() const {
    return std::accumulate(block_bisections_.begin(), block_bisections_.end(), std::size_t(0));
}

template <int Dim>
long StepPlan<Dim>::density_first_limited() const {
    for (const long i : block_first_limited_)
        if (i >= 0) return i;
    return -1;
}

template <int Dim>
long StepPlan<Dim>::density_unconverged() const {
    for (const long i : block_unconverged_)
        if (i >= 0) return i;
    return -1;
}

template class StepPlan<1>;
template class StepPlan<2>;
template class StepPlan<3>;

} // namespace engine
