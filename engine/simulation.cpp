#include "engine/simulation.hpp"

#include "engine/scene_effects.hpp"

#include <tbb/task_arena.h>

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

std::int64_t ns_of(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

// A phase run by the calling thread outside the graph (neighbour rebuild,
// drift): one trace event from t0 to now, with the step number.
void record_phase(StageTimers& timers, const char* name, std::uint64_t step,
                  std::chrono::steady_clock::time_point t0) {
    if (!timers.keep_events) return;
    const std::int64_t end = ns_of(std::chrono::steady_clock::now());
    const int thread = tbb::this_task_arena::current_thread_index();
    timers.record({name, 0, step, ns_of(t0) - timers.origin_ns(), end - timers.origin_ns(),
                   thread < 0 ? 0 : thread});
}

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
    allocate();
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
    record_phase(timers_, "neighbours", steps_, t0);
    timers_.add_phase("neighbours", seconds_since(t0));
}

template <int Dim>
void Simulation<Dim>::record_timings() {
    const auto& runs = graph_.last_runs();
    const std::int64_t offset = graph_.last_start_ns() - timers_.origin_ns();
    for (std::size_t s = 0; s < graph_.stage_count(); ++s) {
        double busy = 0;
        for (std::size_t b = 0; b < graph_.block_count(); ++b) {
            const NodeRun& r = runs[s][b];
            busy += static_cast<double>(r.end_ns - r.start_ns) * 1e-9;
            if (timers_.keep_events && r.end_ns > r.start_ns)
                timers_.record({graph_.stages()[s].name, static_cast<std::uint32_t>(b), steps_,
                                r.start_ns + offset, r.end_ns + offset, r.thread});
        }
        timers_.add(graph_.stages()[s].name, busy);
    }
    timers_.add_work_span(graph_.work_and_span());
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
       << neighbours_.lists().count(k) << " candidates, after 8 rebuilds)";
    return os.str();
}

template <int Dim>
void Simulation<Dim>::run_graph() {
    plan_.prepare(); // idempotent: a rerun of the step finds the same state
    for (int attempt = 0;; ++attempt) {
        const auto t0 = std::chrono::steady_clock::now();
        graph_.run(schedule_);
        timers_.add_step_wall(seconds_since(t0));
        record_timings();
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
        if (attempt >= 8)
            throw NumericalError("smoothing lengths keep outgrowing the neighbour lists at step " +
                                 std::to_string(steps_) + outgrowing());
        // Every stage is idempotent within a step (it reads start-of-step
        // values, writes separate ones), so the step can simply run again.
        ++stats_.reruns;
        rebuild_neighbours();
    }
    diagnostics_ = reducer_.combine(p_.size());
    dt_next_ = plan_.min_dt();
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
        if (attempt >= 8)
            throw NumericalError("smoothing lengths keep outgrowing the neighbour lists at start" +
                                 outgrowing());
        rebuild_neighbours();
    }
    integrator_.start(p_);
    if (!neighbours_.valid(p_)) rebuild_neighbours();
    run_graph();
}

template <int Dim>
double Simulation<Dim>::step(double dt_max) {
    if (!neighbours_.built()) initialise();
    dt_ = std::min(dt_next_, dt_max);
    if (!(dt_ > 0) || !std::isfinite(dt_))
        throw NumericalError("timestep " + std::to_string(dt_) + " at step " +
                             std::to_string(steps_) + " is not positive and finite");
    const auto t0 = std::chrono::steady_clock::now();
    if (const auto bad =
            integrator_.open_and_drift(p_, scene_.box, dt_, graph_.block_count(), block_size());
        bad.found())
        throw NumericalError("non-finite " + std::string(field_name(bad.field)) +
                             " in stage 'drift' at step " + std::to_string(steps_) +
                             ": particle id " + std::to_string(p_.ids()[bad.particle]));
    record_phase(timers_, "drift", steps_, t0);
    timers_.add_phase("drift", seconds_since(t0));
    if (!neighbours_.valid(p_)) rebuild_neighbours();
    run_graph();
    time_ += dt_;
    ++steps_;
    return dt_;
}

namespace {
std::string column_key(Field f, int c) {
    return std::string(field_name(f)) + "." + std::to_string(c);
}

const std::vector<double>* find_named(const EngineState::Named& named, const std::string& key) {
    for (const auto& [name, values] : named)
        if (name == key) return &values;
    return nullptr;
}

const std::vector<double>& require(const EngineState::Named& named, const std::string& key,
                                   std::size_t size, const char* what) {
    const auto* values = find_named(named, key);
    if (!values) throw std::invalid_argument(std::string(what) + " '" + key + "' is missing");
    if (size != 0 && values->size() != size)
        throw std::invalid_argument(std::string(what) + " '" + key + "' holds " +
                                    std::to_string(values->size()) + " values, expected " +
                                    std::to_string(size));
    return *values;
}
} // namespace

template <int Dim>
EngineState Simulation<Dim>::save_state() const {
    EngineState s;
    s.time = time_;
    s.dt = dt_;
    s.dt_next = dt_next_;
    s.steps = steps_;
    s.rebuilds = stats_.rebuilds;
    s.density_evaluations = stats_.density_evaluations;
    s.reruns = stats_.reruns;
    s.bisections = stats_.bisections;
    s.velocity_components = p_.velocity_components();
    s.ids = p_.ids();
    p_.allocated().for_each([&](Field f) {
        if (physics::is_derived(f)) return; // recomputed before it is read
        for (int c = 0; c < p_.components(f); ++c) {
            const double* x = p_.col(f, c);
            s.columns.emplace_back(column_key(f, c), std::vector<double>(x, x + p_.size()));
        }
    });
    for (int d = 0; d < Dim; ++d)
        s.neighbour_reference.emplace_back("x_build." + std::to_string(d),
                                           neighbours_.build_positions()[d]);
    s.neighbour_reference.emplace_back("search_radius", neighbours_.search_radii());
    for (const auto& e : effects_)
        for (const auto& st : e.state)
            s.effects.emplace_back(e.name + "." + st.name, st.save());
    for (std::size_t k = 0; k < diagnostics_.names().size(); ++k)
        s.diagnostics.emplace_back(diagnostics_.names()[k],
                                   std::vector<double>{diagnostics_.values()[k]});
    return s;
}

template <int Dim>
void Simulation<Dim>::restore_state(const EngineState& s) {
    const std::size_t n = p_.size();
    if (s.ids.size() != n)
        throw std::invalid_argument("the checkpoint holds " + std::to_string(s.ids.size()) +
                                    " particles, this scene " + std::to_string(n));
    if (s.velocity_components != p_.velocity_components())
        throw std::invalid_argument("the checkpoint has " + std::to_string(s.velocity_components) +
                                    " velocity components, this scene " +
                                    std::to_string(p_.velocity_components()));
    std::size_t expected_columns = 0;
    p_.allocated().for_each([&](Field f) {
        if (physics::is_derived(f)) return;
        for (int c = 0; c < p_.components(f); ++c, ++expected_columns) {
            const auto& values = require(s.columns, column_key(f, c), n, "checkpoint field");
            std::copy(values.begin(), values.end(), p_.col(f, c));
        }
    });
    if (s.columns.size() != expected_columns)
        for (const auto& [name, values] : s.columns) {
            const auto dot = name.rfind('.');
            const auto f = physics::field_from_name(name.substr(0, dot));
            if (!f || !p_.has(*f))
                throw std::invalid_argument("the checkpoint holds the field '" + name +
                                            "', which this scene does not use (a different "
                                            "scene?)");
        }
    p_.ids() = s.ids;
    std::array<std::vector<double>, Dim> x_build;
    for (int d = 0; d < Dim; ++d)
        x_build[d] =
            require(s.neighbour_reference, "x_build." + std::to_string(d), n, "neighbour data");
    neighbours_.restore(p_, x_build,
                        require(s.neighbour_reference, "search_radius", n, "neighbour data"));
    refresh_columns();
    graph_.build(plan_.stages(), neighbours_.halos());
    graph_halos_ = neighbours_.halos();
    for (auto& e : effects_)
        for (auto& st : e.state)
            st.restore(require(s.effects, e.name + "." + st.name, 0, "effect state"));
    std::vector<std::string> names;
    std::vector<double> values;
    for (const auto& [name, v] : s.diagnostics) {
        names.push_back(name);
        values.push_back(v.empty() ? 0.0 : v.front());
    }
    diagnostics_ = DiagnosticTable(std::move(names), std::move(values));
    time_ = s.time;
    dt_ = s.dt;
    dt_next_ = s.dt_next;
    steps_ = s.steps;
    stats_.rebuilds = s.rebuilds;
    stats_.density_evaluations = s.density_evaluations;
    stats_.reruns = s.reruns;
    stats_.bisections = s.bisections;
}

template class Simulation<1>;
template class Simulation<2>;
template class Simulation<3>;

} // namespace engine
