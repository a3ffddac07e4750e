// save_state / restore_state: a simulation restored from a saved state
// continues bit for bit as the one that was never stopped, including the
// state an effect keeps outside the particle store (a random-number generator).
#include "support/lattice.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <memory>

namespace {

using engine::Field;
using physics::Access;
using physics::FieldView;

engine::Scene<3> scene() {
    engine::Scene<3> s;
    s.box = testing_support::unit_box();
    s.eos = engine::Adiabatic{5.0 / 3.0};
    s.viscosity = engine::ViscosityCD10{{0.0, 1.0, 0.1}}; // switch values and their old copies
    s.numerics.block_size = 64;
    return s;
}

engine::Particles<3> initial() {
    auto p = testing_support::cubic_lattice(8, 1.0, 1.2);
    testing_support::perturb_velocities(p, 0.3, 11);
    return p;
}

// A random uniform kick along x, drawn once per force evaluation from a
// splitmix64 generator: state that lives in the effect, not in a field.
physics::Effect<3> random_kick(std::uint64_t seed) {
    auto generator = std::make_shared<std::uint64_t>(seed);
    physics::Effect<3> e;
    e.name = "random kick";
    e.hooks.push_back({physics::Stage::reduce,
                       Access{{Field::acceleration}, {}, {Field::acceleration}},
                       [generator](const physics::BlockContext<3>& ctx, const FieldView& v) {
                           std::uint64_t z = (*generator += 0x9e3779b97f4a7c15ULL);
                           z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
                           z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
                           const double r = static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
                           double* ax = v.write(Field::acceleration, 0);
                           for (const std::uint32_t i : ctx.active)
                               ax[i] += 0.5 * (r - 0.5);
                       }});
    e.state.push_back(
        {"generator",
         [generator] { return std::vector<double>{std::bit_cast<double>(*generator)}; },
         [generator](const std::vector<double>& v) {
             *generator = std::bit_cast<std::uint64_t>(v.at(0));
         }});
    return e;
}

std::unique_ptr<engine::Simulation<3>> make(std::uint64_t seed) {
    return std::make_unique<engine::Simulation<3>>(
        scene(), initial(), std::vector<physics::Effect<3>>{random_kick(seed)});
}

// A fresh run of `steps` steps (from t = 0).
std::unique_ptr<engine::Simulation<3>> run_from_start(std::uint64_t seed, int steps) {
    auto sim = make(seed);
    sim->initialise();
    for (int s = 0; s < steps; ++s)
        sim->step(1.0);
    return sim;
}

void expect_same_store(const engine::Particles<3>& a, const engine::Particles<3>& b) {
    ASSERT_EQ(a.allocated().size(), b.allocated().size());
    ASSERT_EQ(a.ids(), b.ids());
    a.allocated().for_each([&](Field f) {
        for (int c = 0; c < a.components(f); ++c)
            EXPECT_EQ(0, std::memcmp(a.col(f, c), b.col(f, c), a.size() * sizeof(double)))
                << engine::field_name(f) << " component " << c;
    });
}

TEST(EngineState, RestoredRunContinuesBitwise) {
    const auto straight = run_from_start(42, 12);
    auto first = run_from_start(42, 6);
    const engine::EngineState saved = first->save_state();
    first.reset(); // nothing of the first run survives but its saved state
    // Derived columns (1/h, 1/(Omega rho^2), ...) are not saved: the restored
    // run must recompute them before the force walk reads them. The scene
    // allocates some, so the check below is not vacuous.
    EXPECT_TRUE(straight->particles().has(Field::inv_h));
    for (const auto& [name, values] : saved.columns) {
        const auto f = physics::field_from_name(name.substr(0, name.rfind('.')));
        ASSERT_TRUE(f.has_value()) << name;
        EXPECT_FALSE(physics::is_derived(*f)) << name << " is derived but was saved";
    }

    auto second = make(7); // another seed: the restored generator must replace it
    second->restore_state(saved);
    EXPECT_EQ(second->steps(), 6u);
    for (int s = 0; s < 6; ++s)
        second->step(1.0);

    EXPECT_EQ(second->steps(), straight->steps());
    EXPECT_EQ(std::bit_cast<std::uint64_t>(second->time()),
              std::bit_cast<std::uint64_t>(straight->time()));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(second->next_dt()),
              std::bit_cast<std::uint64_t>(straight->next_dt()));
    expect_same_store(second->particles(), straight->particles());
    EXPECT_EQ(second->save_state().effects, straight->save_state().effects);
    EXPECT_EQ(second->diagnostics().values(), straight->diagnostics().values());
}

TEST(EngineState, WithoutTheEffectStateTheRunsPart) {
    // The check above can fail: restoring every field but not the generator
    // gives another kick sequence and another state.
    const auto straight = run_from_start(42, 8);
    auto saved = run_from_start(42, 4)->save_state();
    for (auto& [name, values] : saved.effects)
        if (name == "random kick.generator") values = {std::bit_cast<double>(std::uint64_t{7})};
    auto second = make(42);
    second->restore_state(saved);
    for (int s = 0; s < 4; ++s)
        second->step(1.0);
    EXPECT_NE(0, std::memcmp(second->particles().col(Field::velocity, 0),
                             straight->particles().col(Field::velocity, 0),
                             straight->particles().size() * sizeof(double)));
}

TEST(EngineState, MismatchedStateIsRefusedNamingWhat) {
    const auto saved = run_from_start(1, 1)->save_state();

    auto fewer = std::make_unique<engine::Simulation<3>>(
        scene(), testing_support::cubic_lattice(6, 1.0, 1.2),
        std::vector<physics::Effect<3>>{random_kick(1)});
    try {
        fewer->restore_state(saved);
        FAIL() << "a state of 512 particles restored into 216";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("512"), std::string::npos) << e.what();
    }

    auto missing = saved;
    missing.columns.erase(missing.columns.begin());
    auto other = make(1);
    try {
        other->restore_state(missing);
        FAIL() << "a state without one of the scene's fields";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
    }

    auto no_effect = saved;
    no_effect.effects.clear();
    auto third = make(1);
    EXPECT_THROW(third->restore_state(no_effect), std::invalid_argument);
}

} // namespace
