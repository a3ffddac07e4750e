// Effects as declarations: checked field views, effects of the caller's own,
// the body-force example of docs/adding-an-effect.md and a mid-step global
// reduction (a graph node with a fixed reduction order).
#include "engine/audit.hpp"
#include "physics/physical_dissipation.hpp"
#include "support/lattice.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

namespace {

using engine::Field;
using physics::Access;
using physics::FieldView;

TEST(FieldView, UndeclaredAccessThrowsNamingWhoAndWhat) {
    engine::Particles<3> p(4, {Field::position, Field::density, Field::acceleration});
    physics::FieldColumns cols{};
    for (Field f : {Field::position, Field::density, Field::acceleration})
        for (int c = 0; c < p.components(f); ++c)
            cols[static_cast<std::size_t>(f)][static_cast<std::size_t>(c)] = p.col(f, c);
    const FieldView v(&cols, Access{{Field::density}, {Field::position}, {}}, "my effect (forces)");
    EXPECT_NO_THROW(v.own(Field::density));
    EXPECT_NO_THROW(v.halo(Field::position, 2));
    EXPECT_NO_THROW(v.own(Field::position)); // halo reads include the own particle
    try {
        v.halo(Field::density); // declared own-only: a neighbour read would race
        FAIL() << "an undeclared halo read must throw";
    } catch (const std::logic_error& e) {
        EXPECT_STREQ(e.what(), "my effect (forces) reads halo 'density' without declaring it");
    }
    EXPECT_THROW(v.write(Field::density), std::logic_error);
    EXPECT_THROW(v.own(Field::acceleration), std::logic_error);
}

// The lattice box at rest, adiabatic, constant alpha: the leanest scene.
engine::Scene<3> quiet_scene() {
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.viscosity = engine::ViscosityConst{1.0};
    scene.numerics.block_size = 64;
    return scene;
}

// A gradient term that reads the neighbours' density but declares it own-only.
physics::Effect<3> sloppy_effect() {
    physics::Effect<3> e;
    e.name = "sloppy";
    e.owns = {Field::laplacian_u};
    e.gradient_terms.push_back(
        {Access{{Field::density}, {}, {Field::laplacian_u}}, [](const FieldView& v) {
             const double* rho = v.halo(Field::density); // not declared: must be caught
             double* out = v.write(Field::laplacian_u);
             return [=](const physics::KernelPairs<3>& pairs) {
                 double s = 0;
                 for (std::size_t k = 0; k < pairs.count; ++k)
                     s += rho[pairs.j[k]];
                 out[pairs.i] = s;
             };
         }});
    return e;
}

TEST(Effects, AnUndeclaredHaloReadInAStageIsCaught) {
    for (auto schedule : {engine::Schedule::graph, engine::Schedule::barrier}) {
        engine::Simulation<3> sim(quiet_scene(), testing_support::cubic_lattice(8, 1.0, 1.2),
                                  {sloppy_effect()});
        sim.set_schedule(schedule);
        try {
            sim.initialise();
            FAIL() << "the undeclared halo read must stop the run";
        } catch (const std::logic_error& e) {
            EXPECT_NE(std::string(e.what()).find("sloppy (gradients) reads halo 'density'"),
                      std::string::npos)
                << e.what();
        }
    }
}

TEST(Effects, BodyForceAcceleratesTheBoxUniformly) {
    // A periodic lattice at rest under g: pressure forces cancel (pairwise
    // antisymmetric), so every particle moves with v = g t; KDK is exact for a
    // constant acceleration.
    const std::array<double, 3> g{0.3, 0.0, -0.1};
    auto scene = quiet_scene();
    scene.body_force = engine::BodyForce{g};
    engine::Simulation<3> sim(scene, testing_support::cubic_lattice(8, 1.0, 1.2));
    sim.initialise();
    for (int s = 0; s < 10; ++s)
        sim.step(0.01);
    const double t = sim.time();
    ASSERT_NEAR(t, 0.1, 1e-12);
    const auto& p = sim.particles();
    double worst = 0, mass = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        mass += p.col(Field::mass)[i];
        for (int d = 0; d < 3; ++d)
            worst = std::max(worst, std::fabs(p.col(Field::velocity, d)[i] - g[d] * t));
    }
    EXPECT_LT(worst, 1e-10);
    EXPECT_NEAR(sim.diagnostics()["momentum_x"], mass * g[0] * t, 1e-12);
    EXPECT_NEAR(sim.diagnostics()["momentum_z"], mass * g[2] * t, 1e-12);
}

// The body force adds M g t to the momentum of a stirred box, where pressure
// and viscosity move momentum between particles: the same box without the
// force keeps its momentum, and the two differ by exactly M g t (a force
// applied twice, to some particles only, or internal forces that do not
// cancel pair by pair would all show here).
TEST(Effects, BodyForceAddsMgtToAStirredBoxsMomentum) {
    const std::array<double, 3> g{0.3, 0.0, -0.1};
    const auto run = [](std::optional<engine::BodyForce> force) {
        auto scene = quiet_scene();
        scene.body_force = force;
        auto p = testing_support::cubic_lattice(8, 1.0, 1.2);
        testing_support::perturb_velocities(p, 0.05, 7);
        engine::Simulation<3> sim(scene, std::move(p));
        sim.initialise();
        const auto& d0 = sim.diagnostics();
        const std::array<double, 3> p0{d0["momentum_x"], d0["momentum_y"], d0["momentum_z"]};
        for (int s = 0; s < 10; ++s)
            sim.step(0.01);
        const auto& d = sim.diagnostics();
        return std::array<double, 4>{d["momentum_x"] - p0[0], d["momentum_y"] - p0[1],
                                     d["momentum_z"] - p0[2], sim.time()};
    };
    const auto forced = run(engine::BodyForce{g}), free = run(std::nullopt);
    const double mass = 1.0, t = forced[3]; // rho 1 in the unit box
    ASSERT_NEAR(t, free[3], 1e-15);
    for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(free[d], 0.0, 1e-14) << "component " << d;
        EXPECT_NEAR(forced[d], mass * g[d] * t, 1e-12) << "component " << d;
    }
}

TEST(Effects, BodyForceBeyondTheSceneVelocityComponentsIsRejected) {
    engine::Scene<1> scene;
    scene.box = {{0.0}, {1.0}, {true}};
    scene.body_force = engine::BodyForce{{0.0, 1.0, 0.0}};
    engine::Particles<1> p(16, {Field::position, Field::velocity, Field::mass,
                                Field::smoothing_length, Field::internal_energy});
    for (int i = 0; i < 16; ++i) {
        p.col(Field::position)[i] = (i + 0.5) / 16;
        p.col(Field::mass)[i] = 1.0 / 16;
        p.col(Field::smoothing_length)[i] = 1.2 / 16;
        p.col(Field::internal_energy)[i] = 1;
    }
    EXPECT_THROW(engine::Simulation<1>(scene, std::move(p)), std::invalid_argument);
}

// Removes the mass-weighted mean acceleration before the kick: a global
// reduction (turbulence driving needs one), summed in particle order.
physics::Effect<3> remove_mean_acceleration() {
    physics::Effect<3> e;
    e.name = "mean-force removal";
    e.hooks.push_back({physics::Stage::reduce,
                       Access{{Field::acceleration, Field::mass}, {}, {Field::acceleration}},
                       [](const physics::BlockContext<3>& ctx, const FieldView& v) {
                           const double* m = v.own(Field::mass);
                           for (int d = 0; d < 3; ++d) {
                               double* a = v.write(Field::acceleration, d);
                               double ma = 0, mass = 0;
                               for (const std::uint32_t i : ctx.active)
                                   ma += m[i] * a[i], mass += m[i];
                               for (const std::uint32_t i : ctx.active)
                                   a[i] -= ma / mass;
                           }
                       }});
    return e;
}

TEST(Effects, GlobalReductionNodeRemovesTheMeanForceDeterministically) {
    auto run = [](int threads, engine::Schedule schedule) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                  static_cast<std::size_t>(threads));
        auto scene = quiet_scene();
        scene.body_force = engine::BodyForce{{0.5, 0.2, 0.0}};
        auto p = testing_support::cubic_lattice(10, 1.0, 1.2);
        testing_support::perturb_velocities(p, 0.2, 7);
        auto sim = std::make_unique<engine::Simulation<3>>(
            scene, std::move(p), std::vector<physics::Effect<3>>{remove_mean_acceleration()});
        sim->set_schedule(schedule);
        sim->initialise();
        for (int s = 0; s < 8; ++s)
            sim->step(1.0);
        return sim;
    };
    const auto ref = run(1, engine::Schedule::barrier);
    // The body force is cancelled on average: the momentum stays what it was.
    const auto ic = [] {
        auto p = testing_support::cubic_lattice(10, 1.0, 1.2);
        testing_support::perturb_velocities(p, 0.2, 7);
        return p;
    }();
    double p0 = 0, scale = 0;
    for (std::size_t i = 0; i < ic.size(); ++i) {
        p0 += ic.col(Field::mass)[i] * ic.col(Field::velocity, 0)[i];
        scale += ic.col(Field::mass)[i] * std::fabs(ic.col(Field::velocity, 0)[i]);
    }
    EXPECT_NEAR(ref->diagnostics()["momentum_x"], p0, 1e-12 * scale);
    // Without the removal the same run gains M g_x t: the force is really there.
    {
        auto scene = quiet_scene();
        scene.body_force = engine::BodyForce{{0.5, 0.2, 0.0}};
        auto p = ic;
        engine::Simulation<3> plain(scene, std::move(p));
        plain.initialise();
        for (int s = 0; s < 8; ++s)
            plain.step(1.0);
        double mass = 0;
        for (std::size_t i = 0; i < ic.size(); ++i)
            mass += ic.col(Field::mass)[i];
        EXPECT_NEAR(plain.diagnostics()["momentum_x"] - p0, mass * 0.5 * plain.time(),
                    1e-10 * mass * 0.5 * plain.time());
    }
    // One node, after every force node and before every kick.
    const auto& g = ref->graph();
    std::size_t reduce = 0, integrate = 0, forces = 0;
    for (std::size_t s = 0; s < g.stage_count(); ++s) {
        if (g.stages()[s].name == "reduce") reduce = s;
        if (g.stages()[s].name == "integrate") integrate = s;
        if (g.stages()[s].name == "forces") forces = s;
    }
    ASSERT_TRUE(g.stages()[reduce].global);
    std::size_t force_preds = 0;
    for (const auto& [stage, block] : g.predecessors(reduce, 0))
        force_preds += stage == forces;
    EXPECT_EQ(force_preds, g.block_count());
    for (std::size_t b = 0; b < g.block_count(); ++b) {
        bool after_reduce = false;
        for (const auto& [stage, block] : g.predecessors(integrate, b))
            after_reduce |= stage == reduce;
        EXPECT_TRUE(after_reduce) << "block " << b;
    }
    for (int threads : {2, 4})
        for (auto schedule : {engine::Schedule::graph, engine::Schedule::barrier}) {
            const auto sim = run(threads, schedule);
            for (int d = 0; d < 3; ++d)
                ASSERT_EQ(0, std::memcmp(sim->particles().col(Field::velocity, d),
                                         ref->particles().col(Field::velocity, d),
                                         ref->particles().size() * sizeof(double)))
                    << threads << " threads";
        }
}

} // namespace

TEST(Effects, AMaximumDiagnosticOfNegativeValuesIsTheirMaximum) {
    // max over particles of -(10 + x): every value negative, so a reduction
    // that starts from 0 (instead of -inf) would report 0.
    physics::Effect<3> e;
    e.name = "negative maximum";
    e.diagnostics.push_back(
        {"minus_ten_minus_x_max", physics::Reduce::max, false, Access{{Field::position}, {}, {}},
         [](const physics::BlockContext<3>& ctx, const FieldView& v) {
             const double* x = v.own3(Field::position)[0];
             return physics::block_max(ctx, [&](std::size_t i) { return -(10.0 + x[i]); });
         }});
    engine::Simulation<3> sim(quiet_scene(), testing_support::cubic_lattice(8, 1.0, 1.2), {e});
    sim.initialise();
    const auto& p = sim.particles();
    double lowest_x = 1e300;
    for (std::size_t i = 0; i < p.size(); ++i)
        lowest_x = std::min(lowest_x, p.col(Field::position, 0)[i]);
    EXPECT_EQ(sim.diagnostics()["minus_ten_minus_x_max"], -(10.0 + lowest_x));
}

// The message of the E thrown while building the lattice scene with `extra`
// and taking `steps` steps; empty if nothing was thrown.
template <class E>
std::string refusal(const physics::Effect<3>& extra, int steps) {
    try {
        engine::Simulation<3> sim(quiet_scene(), testing_support::cubic_lattice(8, 1.0, 1.2),
                                  {extra});
        sim.initialise();
        for (int s = 0; s < steps; ++s)
            sim.step(1.0);
    } catch (const E& err) {
        return err.what();
    }
    return {};
}

// A hook declared at a stage that runs none (the gradient and force walks
// take terms) is refused when the scene is built, naming the effect.
TEST(Effects, AHookAtAStageThatRunsNoHooksIsRefused) {
    physics::Effect<3> e;
    e.name = "misplaced hook";
    e.hooks.push_back({physics::Stage::gradients, Access{{Field::position}, {}, {}},
                       [](const physics::BlockContext<3>&, const FieldView&) {}});
    const std::string what = refusal<std::invalid_argument>(e, 0);
    EXPECT_NE(what.find("misplaced hook"), std::string::npos) << "refused with: '" << what << "'";
    EXPECT_NE(what.find("'gradients'"), std::string::npos) << what;
}

// A pair term binds through its own effect's view: reading a neighbour field
// it did not declare names that effect, the term and the field.
TEST(Effects, AnUndeclaredHaloReadInAPairTermNamesTheEffectAndField) {
    physics::Effect<3> e;
    e.name = "careless conduction";
    e.owns = {Field::alpha_cond};
    e.initial_values = {{Field::alpha_cond, 1.0}};
    auto term =
        physics::declare_pair_term("artificial conductivity", physics::ArtificialConductivity{});
    // u is read at neighbours too
    term.access.halo = {Field::alpha_cond, Field::pressure, Field::density};
    e.pair_terms.push_back(term);
    const std::string what = refusal<std::logic_error>(e, 1);
    EXPECT_NE(what.find("careless conduction (artificial conductivity)"), std::string::npos)
        << "refused with: '" << what << "'";
    EXPECT_NE(what.find("'internal_energy_pred'"), std::string::npos) << what;
}

// Pair terms no built walk combines are refused when the scene is built, with
// the terms named (Ohmic resistivity in a hydrodynamic scene).
TEST(Effects, AnUnbuiltCombinationOfPairTermsIsRefusedNamingTheTerms) {
    physics::Effect<3> e;
    e.name = "stray resistivity";
    e.pair_terms.push_back(
        physics::declare_pair_term("ohmic resistivity", physics::OhmicResistivity{1e-3}));
    const std::string what = refusal<std::invalid_argument>(e, 0);
    EXPECT_NE(what.find("ohmic resistivity"), std::string::npos)
        << "refused with: '" << what << "'";
    EXPECT_NE(what.find("pressure force"), std::string::npos) << what;
}

namespace {
// What the audit says of a scene with `extra`, after one step (the views
// record what the bodies touch as they run).
std::vector<std::string> audit_with(const physics::Effect<3>& extra) {
    engine::Simulation<3> sim(quiet_scene(), testing_support::cubic_lattice(8, 1.0, 1.2), {extra});
    sim.initialise();
    sim.step(1.0);
    return engine::over_declarations(sim);
}

bool mentions(const std::vector<std::string>& lines, const std::string& a, const std::string& b) {
    for (const auto& l : lines)
        if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) return true;
    return false;
}
} // namespace

// The audit compares what each body touches through its view with what it
// declares: a hook that declares a halo read of mass, a read of pressure and
// a write of dudt it never makes is named for each; the same hook declaring
// only what it uses is not.
TEST(Effects, TheAuditNamesDeclaredReadsAndWritesABodyNeverMakes) {
    const auto hook_effect = [](physics::Access access) {
        physics::Effect<3> e;
        e.name = "sloppy hook";
        e.hooks.push_back({physics::Stage::switches, access,
                           [](const physics::BlockContext<3>& ctx, const FieldView& v) {
                               const double* rho = v.own(Field::density);
                               double s = 0;
                               for (const std::uint32_t i : ctx.active)
                                   s += rho[i];
                               (void)s;
                           }});
        return e;
    };
    const auto sloppy =
        audit_with(hook_effect({{Field::density, Field::pressure}, {Field::mass}, {Field::dudt}}));
    EXPECT_TRUE(mentions(sloppy, "sloppy hook (switches)", "a halo read of 'mass'"));
    EXPECT_TRUE(mentions(sloppy, "sloppy hook (switches)", "a read of 'pressure'"));
    EXPECT_TRUE(mentions(sloppy, "sloppy hook (switches)", "a write of 'dudt'"));
    EXPECT_FALSE(mentions(sloppy, "sloppy hook", "'density'"));
    const auto lean = audit_with(hook_effect({{Field::density}, {}, {}}));
    EXPECT_TRUE(lean.empty()) << lean.front();
}

// A halo read made only at the particle's own index costs graph edges for
// nothing: the audit names it apart from a read never made.
TEST(Effects, TheAuditNamesAHaloReadMadeOnlyAtOwnParticles) {
    physics::Effect<3> e;
    e.name = "own-only reader";
    e.hooks.push_back(
        {physics::Stage::switches,
         {{}, {Field::density}, {}},
         [](const physics::BlockContext<3>&, const FieldView& v) { (void)v.own(Field::density); }});
    const auto lines = audit_with(e);
    EXPECT_TRUE(mentions(lines, "own-only reader", "it reads only its own particles"));
}
