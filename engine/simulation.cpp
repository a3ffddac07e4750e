#include "engine/simulation.hpp"

#include "engine/scene_effects.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

namespace engine {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Rebuilding the lists (or, at the start, the density) this many times in one
// step without h fitting them ends the run: h is running away.
constexpr int max_list_rebuilds = 8;

std::size_t resolved_block_size(const NumericsConfig& num, std::size_t n) {
    // Independent of the thread count, so block-ordered sums are too.
    return num.block_size ? num.block_size : std::clamp<std::size_t>(n / 128, 64, 2048);
}

// The scene's effects, after the initial conditions are checked against them.
template <int Dim>
std::vector<physics::Effect<Dim>> checked_effects(const Scene<Dim>& scene, Particles<Dim>& p,
                                                  std::vector<physics::Effect<Dim>> extra) {
    auto effects = effects_of(scene);
    for (auto& e : extra)
        effects.push_back(std::move(e));
    FieldSet used;
    for (const auto& e : effects) {
        e.requires_input.for_each([&](Field f) {
            if (!p.has(f))
                throw std::invalid_argument("initial conditions lack the field '" +
                                            std::string(field_name(f)) + "' (needed by " + e.name +
                                            ")");
        });
        used |= e.requires_input | e.owns;
    }
    // A field the scene does not use is freed (u handed to an isothermal scene).
    p.allocated().without(used).for_each([&](Field f) { p.release(f); });
    check_initial_conditions(p);
    return effects;
}

// Individual timesteps need every stage to work on the active particles
// alone. A global hook sees only the active ones (StepPlan::set_active); a
// subcycle (one node walking every block) would update the inactive ones too.
template <int Dim>
void check_individual_support(const NumericsConfig& num,
                              const std::vector<physics::Effect<Dim>>& effects) {
    if (!num.individual_timesteps) return;
    if (num.timestep_levels < 1 || num.timestep_levels > TimestepBins::max_level + 1)
        throw std::invalid_argument("timestep_levels " + std::to_string(num.timestep_levels) +
                                    " is not in [1, " +
                                    std::to_string(TimestepBins::max_level + 1) + "]");
    for (const auto& e : effects)
        for (const auto& sc : e.subcycles)
            if (sc.rounds > 0)
                throw std::invalid_argument("individual timesteps do not support " + e.name +
                                            "'s subcycles yet (use global timesteps)");
}

// True when every block's halo is a subset of its halo in `wide` (same block count).
bool halos_within(const BlockHalos& halos, const BlockHalos& wide) {
    if (halos.size() != wide.size() || wide.empty()) return false;
    for (std::size_t b = 0; b < halos.size(); ++b)
        if (!std::includes(wide[b].begin(), wide[b].end(), halos[b].begin(), halos[b].end()))
            return false;
    return true;
}

} // namespace

template <int Dim>
Simulation<Dim>::Simulation(Scene<Dim> scene, Particles<Dim> initial,
                            std::vector<physics::Effect<Dim>> extra)
    : scene_(std::move(scene)), p_(std::move(initial)), hfact_(scene_.numerics.resolved_hfact()),
      effects_(checked_effects(scene_, p_, std::move(extra))),
      neighbours_(scene_.box, physics::kernel_radius(scene_.numerics.kernel), scene_.numerics.skin,
                  resolved_block_size(scene_.numerics, p_.size())),
      integrator_(effects_), reducer_(effects_, &columns_),
      plan_(effects_,
            StepState<Dim>{p_, columns_, neighbours_, integrator_, reducer_, dt_, time_,
                           scene_.numerics.kernel, physics::PeriodicWrap<Dim>(scene_.box.periods()),
                           hfact_, scene_.numerics.h_tolerance}) {
    individual_ = scene_.numerics.individual_timesteps;
    check_individual_support(scene_.numerics, effects_);
    allocate();
    if (individual_)
        for (const Field f : {Field::step_begin, Field::step_ticks})
            p_.allocate(f);
    refresh_columns();
    const std::size_t blocks = neighbours_.block_count(p_.size());
    plan_.set_blocks(blocks, neighbours_.block_size(), p_.size());
    reducer_.resize(blocks);
}

template <int Dim>
Simulation<Dim>::~Simulation() = default;

template <int Dim>
void Simulation<Dim>::allocate() {
    if (scene_.mhd) p_.set_velocity_components(3); // 1.5D and 2.5D MHD
    for (const auto& e : effects_) {
        e.owns.for_each([&](Field f) { p_.allocate(f); });
        for (const auto& [f, value] : e.initial_values)
            std::fill_n(p_.col(f), p_.size(), value);
    }
    refresh_columns();
}

// Column pointers move when the store is permuted; the views read them from here.
template <int Dim>
void Simulation<Dim>::refresh_columns() {
    for (std::size_t f = 0; f < columns_.size(); ++f)
        for (int c = 0; c < 3; ++c) {
            const auto field = static_cast<Field>(f);
            columns_[f][static_cast<std::size_t>(c)] =
                p_.has(field) && c < p_.components(field) ? p_.col(field, c) : nullptr;
        }
}

template <int Dim>
void Simulation<Dim>::rebuild_neighbours() {
    // The sort reads every position: a substep drifts its other blocks first.
    if (in_substep_) drift_to_next(lazy_.behind(next_tick_));
    const auto t0 = std::chrono::steady_clock::now();
    neighbours_.rebuild(p_);
    refresh_columns();
    const auto& prof = neighbours_.last_profile();
    stats_.sort += prof.sort;
    stats_.permute += prof.permute;
    stats_.tree += prof.search_phases.tree;
    stats_.query += prof.search_phases.query;
    stats_.halos += prof.halos;
    // The graph depends only on the block halos, and a graph wired from wider
    // halos is still correct (extra edges only order more): a rebuild whose
    // halos fit inside the graph's keeps it.
    if (!halos_within(neighbours_.halos(), graph_halos_)) {
        const auto tg = std::chrono::steady_clock::now();
        graph_.build(plan_.stages(), neighbours_.halos());
        graph_halos_ = neighbours_.halos();
        ++stats_.graph_builds;
        stats_.graph += seconds_since(tg);
    }
    ++stats_.rebuilds;
    if (individual_) clock_.index_blocks(p_, block_size()); // particles changed blocks
    if (in_substep_) { // the store was sorted: the active set moved, the blocks hold others
        std::fill(active_mask_.begin(), active_mask_.end(), 0);
        for (auto& list : active_per_block_)
            list.clear();
        activate();
        lazy_.reset(block_count(), next_tick_);
        set_drift_speeds(lazy_.all());
    }
    timers_.record_phase_event("neighbours", steps_, t0);
    timers_.add_phase("neighbours", seconds_since(t0));
}

// ": particle id 12 wants h > 0.031 (its list reaches 0.078, 8 reruns)".
template <int Dim>
std::string Simulation<Dim>::outgrowing() const {
    const long i = plan_.density_first_limited();
    if (i < 0) return "";
    const auto k = static_cast<std::size_t>(i);
    std::ostringstream os;
    os << ": particle id " << p_.ids()[k] << " wants h > " << p_.col(Field::smoothing_length)[k]
       << " (its list reaches " << neighbours_.search_radius()[k] << " with "
       << neighbours_.lists().count(k) << " candidates, after " << max_list_rebuilds
       << " rebuilds)";
    return os.str();
}

template <int Dim>
void Simulation<Dim>::run_graph() {
    plan_.prepare(); // idempotent: a rerun of the step finds the same state
    for (int attempt = 0;; ++attempt) {
        const auto t0 = std::chrono::steady_clock::now();
        graph_.run(schedule_);
        timers_.add_step_wall(seconds_since(t0));
        timers_.record_graph_run(graph_, steps_);
        plan_.check_errors(steps_, time_);
        stats_.density_evaluations += plan_.density_evaluations();
        stats_.bisections += plan_.density_bisections();
        if (const long i = plan_.density_unconverged(); i >= 0) {
            const double h = p_.col(Field::smoothing_length)[i];
            throw NumericalError(
                "the smoothing-length iteration did not converge for particle "
                "id " +
                std::to_string(p_.ids()[static_cast<std::size_t>(i)]) + " at step " +
                std::to_string(steps_) + " (h = " + std::to_string(h) + ", " +
                std::to_string(neighbours_.lists().count(static_cast<std::size_t>(i))) +
                " candidate neighbours)");
        }
        if (!plan_.h_limited()) break;
        if (attempt >= max_list_rebuilds)
            throw NumericalError("smoothing lengths keep outgrowing the neighbour lists at step " +
                                 std::to_string(steps_) + outgrowing());
        // Every stage is idempotent within a step (it reads start-of-step
        // values, writes separate ones), so the step can simply run again.
        ++stats_.reruns;
        rebuild_neighbours();
    }
    // A substep that leaves some particles mid-step has partial sums only.
    if (!in_substep_) {
        diagnostics_ = reducer_.combine(p_.size());
        dt_next_ = plan_.min_dt();
    }
    update_bins();
}

template <int Dim>
void Simulation<Dim>::update_bins() {
    // With individual steps the inactive particles' lists may be stale: the
    // bins are the clock's own, taken at each cycle's start.
    if (!track_bins_ || individual_) return;
    const auto t0 = std::chrono::steady_clock::now();
    bins_ = engine::timestep_bins(plan_.particle_dt(), neighbours_.interactions(),
                                  {neighbours_.block_size(), &neighbours_.halos()});
    timers_.add_phase("timestep bins", seconds_since(t0));
}

template <int Dim>
void Simulation<Dim>::check_support_fits_box() const {
    const double* h = p_.col(Field::smoothing_length);
    std::vector<double> support(h, h + p_.size());
    const double radius = physics::kernel_radius(scene_.numerics.kernel);
    for (double& s : support)
        s *= radius;
    check_box(scene_.box, support.data(), support.size());
}

template <int Dim>
void Simulation<Dim>::initialise() {
    dt_ = 0;
    rebuild_neighbours();
    for (int attempt = 0; !plan_.start(); ++attempt) { // rho first: B/rho from the initial B
        if (attempt >= max_list_rebuilds)
            throw NumericalError("smoothing lengths keep outgrowing the neighbour lists at start" +
                                 outgrowing());
        rebuild_neighbours();
    }
    integrator_.start(p_);
    neighbours_.touch_all(); // the density solve set every h
    if (!neighbours_.valid(p_)) rebuild_neighbours();
    run_graph();
}

template <int Dim>
void Simulation<Dim>::activate() {
    clock_.activate(p_, next_tick_, active_per_block_, active_mask_, own_step_);
    plan_.set_active(active_per_block_, own_step_);
    active_count_ = 0;
    active_blocks_.clear();
    for (std::size_t b = 0; b < active_per_block_.size(); ++b) {
        graph_.active()[b] = !active_per_block_[b].empty();
        active_count_ += active_per_block_[b].size();
        if (graph_.active()[b]) active_blocks_.push_back(static_cast<std::uint32_t>(b));
    }
}

template <int Dim>
void Simulation<Dim>::check_neighbours() {
    const auto t0 = std::chrono::steady_clock::now();
    // With individual steps, each block's bound on how far it moved since it was drifted.
    lag_.clear();
    if (in_substep_)
        for (std::size_t b = 0; b < lazy_.blocks(); ++b)
            lag_.push_back(lazy_.lag(b, next_tick_, clock_.delta()));
    const bool valid = neighbours_.valid(p_, lag_);
    timers_.add_phase("neighbour check", seconds_since(t0));
    if (!valid) rebuild_neighbours();
}

// One substep of the individual timesteps (engine/timestep_hierarchy.hpp).
template <int Dim>
double Simulation<Dim>::substep(double dt_max) {
    const auto tn = std::chrono::steady_clock::now();
    if (clock_.synchronised()) begin_cycle(dt_max);
    const double now = clock_.tick();
    next_tick_ = clock_.next_tick();
    dt_ = (next_tick_ - now) * clock_.delta();
    in_substep_ = true;
    activate();
    timers_.add_phase("timestep clock", seconds_since(tn));
    drift_to_next(scene_.numerics.lazy_drift ? lazy_.select(active_blocks_, neighbours_.halos())
                                             : lazy_.all());
    check_neighbours();
    run_graph();
    neighbours_.touch(active_blocks_); // their h changed
    const auto tc = std::chrono::steady_clock::now();
    clock_.advance(p_, next_tick_, plan_.particle_dt(), plan_.active_particles());
    if (!clock_.synchronised()) {
        const auto woken = clock_.limit_and_wake(p_, plan_.active_particles(), active_mask_,
                                                 neighbours_.interactions());
        integrator_.shorten(p_, woken.index, woken.old_ticks, clock_.delta());
        stats_.woken += woken.index.size();
        // The blocks whose steps changed: the active ones and the woken's.
        changed_blocks_ = active_blocks_;
        for (const std::uint32_t j : woken.index)
            changed_blocks_.push_back(static_cast<std::uint32_t>(j / block_size()));
        std::sort(changed_blocks_.begin(), changed_blocks_.end());
        changed_blocks_.erase(std::unique(changed_blocks_.begin(), changed_blocks_.end()),
                              changed_blocks_.end());
        clock_.reindex_blocks(p_, changed_blocks_);
        set_drift_speeds(changed_blocks_);
    }
    timers_.add_phase("timestep clock", seconds_since(tc));
    in_substep_ = false;
    stats_.particle_updates += static_cast<double>(active_count_);
    if (clock_.synchronised()) { // the next cycle begins from every particle's limit
        diagnostics_ = reducer_.combine(p_.size());
        dt_next_ = plan_.min_dt();
    }
    time_ = clock_.time();
    ++steps_;
    return dt_;
}

// Every particle is at the cycle's start: each takes its first step, and
// every block is drifted to tick 0 of the new cycle (the last one's end).
template <int Dim>
void Simulation<Dim>::begin_cycle(double dt_max) {
    const auto ticks = lazy_.ticks();
    if (std::any_of(ticks.begin(), ticks.end(),
                    [](double t) { return t != TimestepHierarchy<Dim>::cycle_ticks; }))
        throw std::logic_error("a cycle of individual timesteps began with blocks not drifted "
                               "to the last one's end");
    const BlockLayout layout{neighbours_.block_size(), &neighbours_.halos()};
    const auto bins =
        engine::timestep_bins(plan_.particle_dt(), neighbours_.interactions(), layout);
    clock_.begin_cycle(p_, bins, plan_.particle_dt(), neighbours_.interactions(), layout, time_,
                       dt_max, scene_.numerics.timestep_levels);
    lazy_.reset(block_count(), 0);
    set_drift_speeds(lazy_.all());
}

// The listed blocks' speeds from here to their next kick, for the lag bound.
template <int Dim>
void Simulation<Dim>::set_drift_speeds(std::span<const std::uint32_t> blocks) {
    tbb::parallel_for(std::size_t(0), blocks.size(), [&](std::size_t k) {
        const std::uint32_t b = blocks[k];
        lazy_.set_speed(
            b, integrator_.drift_speed(p_, b, block_size(), lazy_.ticks()[b], clock_.delta()));
    });
}

// A non-finite value the opening sweep wrote ends the run, naming it.
template <int Dim>
void Simulation<Dim>::throw_drift_error(const NonFinite& bad) const {
    if (bad.found())
        throw NumericalError("non-finite " + std::string(field_name(bad.field)) +
                             " in stage 'drift' at step " + std::to_string(steps_) +
                             ": particle id " + std::to_string(p_.ids()[bad.particle]));
}

// Opening kicks, drift and prediction of the listed blocks to this substep's end.
template <int Dim>
void Simulation<Dim>::drift_to_next(std::span<const std::uint32_t> blocks) {
    const auto t0 = std::chrono::steady_clock::now();
    throw_drift_error(integrator_.open_and_drift(p_, scene_.box, next_tick_, clock_.delta(), blocks,
                                                 lazy_.ticks(), block_size()));
    lazy_.drifted(blocks, next_tick_);
    neighbours_.touch(blocks);
    stats_.blocks_drifted += static_cast<double>(blocks.size());
    timers_.record_phase_event("drift", steps_, t0);
    timers_.add_phase("drift", seconds_since(t0));
}

template <int Dim>
double Simulation<Dim>::step(double dt_max) {
    if (!neighbours_.built()) initialise();
    if (individual_) return substep(dt_max);
    dt_ = std::min(dt_next_, dt_max);
    if (!(dt_ > 0) || !std::isfinite(dt_))
        throw NumericalError("timestep " + std::to_string(dt_) + " at step " +
                             std::to_string(steps_) + " is not positive and finite");
    const auto t0 = std::chrono::steady_clock::now();
    throw_drift_error(
        integrator_.open_and_drift(p_, scene_.box, dt_, graph_.block_count(), block_size()));
    if (track_bins_) { // the bins this step's particles were in
        const auto n = static_cast<double>(p_.size());
        stats_.global_updates += n;
        // None yet after a restore (the limits come from the graph): no gain counted.
        const double steps = !bins_.level.empty() && std::isfinite(bins_.dt_min)
                                 ? bins_.update_fraction() * dt_ / bins_.dt_min
                                 : 1.0;
        stats_.individual_updates += n * steps;
    }
    timers_.record_phase_event("drift", steps_, t0);
    timers_.add_phase("drift", seconds_since(t0));
    neighbours_.touch_all(); // every particle drifted, and the last step set every h
    check_neighbours();
    run_graph();
    stats_.particle_updates += static_cast<double>(p_.size());
    time_ += dt_;
    ++steps_;
    return dt_;
}

template class Simulation<1>;
template class Simulation<2>;
template class Simulation<3>;

} // namespace engine
