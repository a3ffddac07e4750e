// Simulation's checkpoint state: what save_state writes and restore_state
// checks and reads back (engine/engine_state.hpp says what the state holds).
#include "engine/engine_state.hpp"

#include "engine/simulation.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace engine {

namespace {
std::string column_key(Field f, int c) {
    return std::string(field_name(f)) + "." + std::to_string(c);
}

const std::vector<double>* find_named(const EngineState::Named& named, const std::string& key) {
    for (const auto& [name, values] : named)
        if (name == key) return &values;
    return nullptr;
}

// The clock's own fields: a checkpoint of global steps has none.
bool is_clock_field(Field f) {
    return f == Field::step_begin || f == Field::step_ticks;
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
        // Recomputed before it is read, except at particles that individual
        // steps leave inactive: there it is state until their step ends.
        if (physics::is_derived(f) && !individual_) return;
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
    // The limits the next cycle's bins come from; saved with global steps too,
    // so that a restart may go on with individual ones.
    const auto dt = plan_.particle_dt();
    s.effects.emplace_back("timestep limits", std::vector<double>(dt.begin(), dt.end()));
    if (individual_) {
        s.effects.emplace_back("timestep hierarchy.clock", clock_.save());
        s.effects.emplace_back("timestep hierarchy.drift", lazy_.save());
    }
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
    // A checkpoint of either scheme continues with the other where every
    // particle is at the same time: global steps recompute the derived fields
    // and drop the clock; individual ones begin a cycle, which makes every
    // particle active (so nothing derived is read before it is recomputed).
    const auto* saved_clock = find_named(s.effects, "timestep hierarchy.clock");
    if (saved_clock && !individual_ && saved_clock->size() == 3 && (*saved_clock)[2] != 0)
        throw std::invalid_argument(
            "the checkpoint was written in the middle of a cycle of individual timesteps (not "
            "every particle at the same time): continue it with individual timesteps");
    const bool same_scheme = (saved_clock != nullptr) == individual_;
    std::size_t expected_columns = 0;
    p_.allocated().for_each([&](Field f) {
        if (is_clock_field(f) && !saved_clock) return; // begin_cycle sets them
        if (physics::is_derived(f) && !(individual_ && same_scheme)) return;
        for (int c = 0; c < p_.components(f); ++c, ++expected_columns) {
            const auto& values = require(s.columns, column_key(f, c), n, "checkpoint field");
            std::copy(values.begin(), values.end(), p_.col(f, c));
        }
    });
    if (s.columns.size() != expected_columns)
        for (const auto& [name, values] : s.columns) {
            const auto dot = name.rfind('.');
            const auto f = physics::field_from_name(name.substr(0, dot));
            const bool from_other_scheme =
                f && !same_scheme && (physics::is_derived(*f) || is_clock_field(*f));
            if (!f || (!p_.has(*f) && !from_other_scheme))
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
    // The interaction lists as the last graph left them (every particle's
    // at a synchronised time): a cycle's first bins read them.
    neighbours_.compact_all(p_);
    refresh_columns();
    graph_.build(plan_.stages(), neighbours_.halos());
    graph_halos_ = neighbours_.halos();
    for (auto& e : effects_)
        for (auto& st : e.state)
            st.restore(require(s.effects, e.name + "." + st.name, 0, "effect state"));
    plan_.restore_particle_dt(require(s.effects, "timestep limits", n, "timestep state"));
    if (individual_) // synchronised at the checkpoint's time when it stepped globally
        clock_.restore(saved_clock
                           ? require(s.effects, "timestep hierarchy.clock", 3, "timestep state")
                           : std::vector<double>{s.time, 0, 0});
    if (individual_) {
        clock_.index_blocks(p_, block_size());
        // Each block at the tick it was drifted to; a checkpoint without them
        // drifted every block at every substep (or stepped globally).
        if (const auto* drift = find_named(s.effects, "timestep hierarchy.drift")) {
            lazy_.restore(*drift, block_count());
        } else {
            lazy_.reset(block_count(), clock_.synchronised() ? TimestepHierarchy<Dim>::cycle_ticks
                                                             : clock_.tick());
            set_drift_speeds(lazy_.all());
        }
    }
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

template EngineState Simulation<1>::save_state() const;
template EngineState Simulation<2>::save_state() const;
template EngineState Simulation<3>::save_state() const;
template void Simulation<1>::restore_state(const EngineState&);
template void Simulation<2>::restore_state(const EngineState&);
template void Simulation<3>::restore_state(const EngineState&);

} // namespace engine
