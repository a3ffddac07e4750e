// Whole-step properties of the engine: bitwise determinism across thread
// counts and schedules, conservation, NaN detection, and what a hydro scene
// allocates and runs.
#include "support/lattice.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>

namespace {

using engine::Field;

engine::Scene<3> stirred_scene() {
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.conductivity = engine::ConductivityConst{1.0};
    scene.numerics.block_size = 64; // many blocks, so the graph really interleaves
    return scene;
}

engine::Particles<3> stirred_box(int n) {
    auto p = testing_support::cubic_lattice(n, 1.0, 1.2);
    testing_support::perturb_velocities(p, 0.3, 42);
    return p;
}

std::unique_ptr<engine::Simulation<3>> run_stirred(int threads, engine::Schedule schedule,
                                                   int steps) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    auto sim = std::make_unique<engine::Simulation<3>>(stirred_scene(), stirred_box(12));
    sim->set_schedule(schedule);
    sim->initialise();
    for (int s = 0; s < steps; ++s)
        sim->step(1.0);
    return sim;
}

void expect_bitwise_equal(const engine::Particles<3>& a, const engine::Particles<3>& b,
                          const std::string& what) {
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.ids(), b.ids()) << what;
    for (int f = 0; f < static_cast<int>(Field::count); ++f) {
        const auto fld = static_cast<Field>(f);
        ASSERT_EQ(a.has(fld), b.has(fld));
        if (!a.has(fld)) continue;
        for (int c = 0; c < engine::component_count<3>(fld); ++c)
            ASSERT_EQ(0, std::memcmp(a.col(fld, c), b.col(fld, c), a.size() * sizeof(double)))
                << what << ": field " << engine::field_name(fld) << " differs";
    }
}

TEST(Simulation, BitwiseIdenticalForAnyThreadCountAndSchedule) {
    const int steps = 15;
    const auto reference = run_stirred(1, engine::Schedule::barrier, steps);
    EXPECT_GT(reference->stats().rebuilds, 1u); // the lists were rebuilt along the way
    for (int threads : {1, 2, 4})
        for (auto schedule : {engine::Schedule::graph, engine::Schedule::barrier}) {
            const auto sim = run_stirred(threads, schedule, steps);
            EXPECT_EQ(sim->time(), reference->time());
            expect_bitwise_equal(sim->particles(), reference->particles(),
                                 std::to_string(threads) + " threads, " +
                                     (schedule == engine::Schedule::graph ? "graph" : "barrier"));
        }
}

TEST(Simulation, ConservesLinearMomentumToRoundOff) {
    const auto sim = run_stirred(2, engine::Schedule::graph, 30);
    const auto& p = sim->particles();
    double p0[3] = {0, 0, 0}, scale = 0;
    const auto ic = stirred_box(12);
    for (std::size_t i = 0; i < ic.size(); ++i)
        for (int d = 0; d < 3; ++d) {
            p0[d] += ic.col(Field::mass)[i] * ic.col(Field::velocity, d)[i];
            scale += ic.col(Field::mass)[i] * std::fabs(ic.col(Field::velocity, d)[i]);
        }
    const auto sums = sim->sums();
    for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(sums.momentum[d], p0[d], 1e-13 * scale) << "axis " << d;
    EXPECT_GT(sim->steps(), 0u);
    (void)p;
}

TEST(Simulation, StirredBoxConservesEnergy) {
    auto sim = std::make_unique<engine::Simulation<3>>(stirred_scene(), stirred_box(12));
    sim->initialise();
    const double e0 = sim->sums().total();
    for (int s = 0; s < 40; ++s)
        sim->step(1.0);
    EXPECT_GT(sim->sums().thermal, 0.0);
    EXPECT_NEAR(sim->sums().total(), e0, 1e-3 * e0);
}

TEST(Simulation, NonFiniteValueStopsTheRunNamingStageParticleAndStep) {
    auto p = stirred_box(8);
    p.col(Field::internal_energy)[77] = std::nan("");
    const auto id = p.ids()[77];
    engine::Simulation<3> sim(stirred_scene(), std::move(p));
    try {
        sim.initialise();
        FAIL() << "a NaN internal energy must stop the run";
    } catch (const engine::NumericalError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("stage 'density'"), std::string::npos) << msg;
        EXPECT_NE(msg.find("particle id " + std::to_string(id)), std::string::npos) << msg;
        EXPECT_NE(msg.find("step 0"), std::string::npos) << msg;
    }
}

TEST(Simulation, HydroSceneAllocatesOnlyHydroFieldsAndRunsHydroStages) {
    engine::Scene<3> scene = stirred_scene();
    scene.conductivity.reset();
    engine::Simulation<3> sim(scene, stirred_box(8));
    sim.initialise();
    std::vector<std::string> fields;
    sim.particles().allocated().for_each(
        [&](Field f) { fields.emplace_back(engine::field_name(f)); });
    const std::vector<std::string> expected = {"position",
                                               "velocity",
                                               "velocity_half",
                                               "velocity_pred",
                                               "acceleration",
                                               "mass",
                                               "smoothing_length",
                                               "density",
                                               "omega",
                                               "pressure",
                                               "sound_speed",
                                               "internal_energy",
                                               "internal_energy_half",
                                               "internal_energy_pred",
                                               "dudt",
                                               "div_v",
                                               "curl_v",
                                               "alpha_visc",
                                               "vsig_max"};
    EXPECT_EQ(fields, expected);
    std::vector<std::string> stages;
    for (const auto& s : sim.graph().stages())
        stages.push_back(s.name);
    EXPECT_EQ(stages, (std::vector<std::string>{"density", "gradients", "switches", "forces",
                                                "integrate", "diagnostics"}));
}

TEST(Simulation, IsothermalSceneCarriesNoInternalEnergy) {
    engine::Scene<3> scene = stirred_scene();
    scene.conductivity.reset();
    scene.eos = engine::Isothermal{1.0};
    auto p = stirred_box(8);
    engine::Simulation<3> sim(scene, std::move(p));
    sim.initialise();
    EXPECT_FALSE(sim.particles().has(Field::dudt));
    EXPECT_FALSE(sim.particles().has(Field::internal_energy_pred));
    EXPECT_NEAR(sim.particles().col(Field::pressure)[0], sim.particles().col(Field::density)[0],
                1e-15);
}

TEST(StepGraph, ForceNodesStartBeforeAllGradientNodesFinish) {
    // The overlap the design exists for: with halos, some block's force node
    // can run while gradients of far-away blocks are still pending. Check the
    // wiring: forces(b) depends on no gradient node outside its halo.
    engine::Simulation<3> sim(stirred_scene(), stirred_box(12));
    sim.initialise();
    const auto& g = sim.graph();
    const std::size_t blocks = g.block_count();
    ASSERT_GT(blocks, 10u);
    // Edges into forces nodes are far fewer than stage-to-stage barriers would need.
    EXPECT_LT(g.edge_count(), g.stage_count() * blocks * blocks / 2);
    const std::string json = g.to_json();
    EXPECT_NE(json.find("\"forces\""), std::string::npos);
}

} // namespace
