#include "engine/audit.hpp"

#include <sstream>

namespace engine {
namespace {

std::string names(const FieldSet& f) {
    std::string s;
    f.for_each([&](Field x) { s += (s.empty() ? "" : ", ") + std::string(field_name(x)); });
    return s.empty() ? "-" : s;
}

// What the opening kick and drift read: evolved values and rates, v_half, keep sources.
template <int Dim>
FieldSet drift_reads(const Simulation<Dim>& sim) {
    FieldSet r{Field::position, Field::velocity_half};
    for (const auto& y : sim.integrator().evolved())
        r |= FieldSet{y.value, y.rate};
    for (const auto& e : sim.effects())
        for (const auto& k : e.keep)
            r.set(k.from);
    return r;
}

// What a participant declares but its view never handed out: a read it does
// not make (a halo read costs graph edges: a block then waits for its
// neighbours' blocks), a halo read made only at its own particles, a write it
// does not make. Pair terms read the shared pair's fields and add to the
// walk's sums without their view (Participant::through_walk).
void over_declared(const std::string& stage, const Participant& p, const physics::AccessLog& log,
                   std::vector<std::string>& out) {
    using L = physics::AccessLog;
    const FieldSet own_read = log.seen(L::own_read), halo_read = log.seen(L::halo_read);
    const auto report = [&](const FieldSet& fields, const std::string& what) {
        fields.for_each([&](Field f) {
            out.push_back(p.who + " in stage '" + stage + "' declares " + what + " '" +
                          std::string(field_name(f)) + "' it never makes");
        });
    };
    const FieldSet via = p.through_walk.reads();
    report(p.access.halo.without(halo_read).without(own_read).without(via), "a halo read of");
    report((p.access.halo & own_read).without(halo_read).without(via),
           "a halo read (it reads only its own particles') of");
    report(
        p.access.own.without(p.access.halo).without(p.access.writes).without(own_read).without(via),
        "a read of");
    report(p.access.writes.without(log.seen(L::write)).without(p.through_walk.writes),
           "a write of");
}

} // namespace

template <int Dim>
std::vector<std::string> over_declarations(const Simulation<Dim>& sim) {
    std::vector<std::string> out;
    for (const auto& [stage, who] : sim.plan().participants())
        for (const auto& p : who)
            if (const auto* log = sim.plan().access_log(p.who)) over_declared(stage, p, *log, out);
    return out;
}

template <int Dim>
std::vector<std::string> dead_work(const Simulation<Dim>& sim) {
    FieldSet read = drift_reads(sim);
    for (const auto& [stage, who] : sim.plan().participants())
        for (const auto& p : who)
            read |= p.access.reads();
    for (const auto& e : sim.effects())
        for (const auto& o : e.outputs) {
            read.set(o.field);
            if (o.times != Field::count) read.set(o.times);
        }
    std::vector<std::string> dead;
    for (const auto& [stage, who] : sim.plan().participants()) {
        FieldSet writes;
        for (const auto& p : who) {
            writes |= p.access.writes;
            p.access.writes.without(read).for_each([&](Field f) {
                dead.push_back(std::string(field_name(f)) + " is written by " + p.who +
                               " in stage '" + stage + "' and read by nothing");
            });
        }
        if (!writes.empty() && (writes & read).empty())
            dead.push_back("stage '" + stage + "' runs but nothing reads what it writes");
    }
    sim.integrator().drift_writes().without(read).for_each([&](Field f) {
        dead.push_back(std::string(field_name(f)) + " is written by the drift and read by nothing");
    });
    // Declarations the bodies do not live up to (known once a step has run).
    for (auto& d : over_declarations(sim))
        dead.push_back(std::move(d));
    return dead;
}

template <int Dim>
std::string describe(const Simulation<Dim>& sim) {
    std::ostringstream os;
    os << "| stage | participant | reads (own) | reads (halo) | writes |\n|---|---|---|---|---|\n";
    os << "| drift | opening kick and drift | " << names(drift_reads(sim)) << " | - | "
       << names(sim.integrator().drift_writes()) << " |\n";
    for (const auto& [stage, who] : sim.plan().participants())
        for (const auto& p : who)
            os << "| " << stage << " | " << p.who << " | " << names(p.access.own) << " | "
               << names(p.access.halo) << " | " << names(p.access.writes) << " |\n";
    return os.str();
}

template std::vector<std::string> over_declarations(const Simulation<1>&);
template std::vector<std::string> over_declarations(const Simulation<2>&);
template std::vector<std::string> over_declarations(const Simulation<3>&);
template std::vector<std::string> dead_work(const Simulation<1>&);
template std::vector<std::string> dead_work(const Simulation<2>&);
template std::vector<std::string> dead_work(const Simulation<3>&);
template std::string describe(const Simulation<1>&);
template std::string describe(const Simulation<2>&);
template std::string describe(const Simulation<3>&);

} // namespace engine
