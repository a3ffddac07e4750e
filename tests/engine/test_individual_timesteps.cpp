// Individual timesteps (engine/timestep_hierarchy.hpp): with one level they
// are the global scheme bit for bit; with many, the particles take steps of
// their own, the substeps update only the particles whose step ends, the
// results do not depend on the thread count or the schedule, a restart in
// the middle of a cycle or at its end continues bit for bit, a checkpoint
// changes scheme where every particle is at one time, and scenes the scheme
// cannot run yet are refused by name.
#include "support/lattice.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

namespace {

using engine::Field;

// A stirred adiabatic box with a hot spot: the hot gas needs steps several
// times shorter than the rest, so the particles spread over several levels.
engine::Scene<3> hot_spot_scene(bool individual, int levels = 31) {
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.conductivity = engine::ConductivityConst{1.0};
    scene.numerics.block_size = 64;
    scene.numerics.individual_timesteps = individual;
    scene.numerics.timestep_levels = levels;
    return scene;
}

engine::Particles<3> hot_spot(int n) {
    auto p = testing_support::cubic_lattice(n, 1.0, 1.2);
    testing_support::perturb_velocities(p, 0.3, 42);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double r2 = 0;
        for (int d = 0; d < 3; ++d)
            r2 += std::pow(p.col(Field::position, d)[i] - 0.5, 2);
        p.col(Field::internal_energy)[i] = 1.0 + 1000.0 * std::exp(-r2 / 0.01);
    }
    return p;
}

// Runs to t_end; synchronised at the end (t_end is a cycle's end: step()'s cap).
std::unique_ptr<engine::Simulation<3>> run_to(const engine::Scene<3>& scene, double t_end,
                                              int threads = 2,
                                              engine::Schedule schedule = engine::Schedule::graph) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    auto sim = std::make_unique<engine::Simulation<3>>(scene, hot_spot(10));
    sim->set_schedule(schedule);
    sim->initialise();
    while (sim->time() < t_end - 1e-12)
        sim->step(t_end - sim->time());
    return sim;
}

// Every field both runs carry, bit for bit (the step fields only one has).
void expect_bitwise_equal(const engine::Particles<3>& a, const engine::Particles<3>& b,
                          const std::string& what) {
    ASSERT_EQ(a.ids(), b.ids()) << what;
    for (int f = 0; f < static_cast<int>(Field::count); ++f) {
        const auto fld = static_cast<Field>(f);
        if (!a.has(fld) || !b.has(fld)) continue;
        for (int c = 0; c < engine::component_count<3>(fld); ++c)
            ASSERT_EQ(0, std::memcmp(a.col(fld, c), b.col(fld, c), a.size() * sizeof(double)))
                << what << ": field " << engine::field_name(fld) << " differs";
    }
}

TEST(IndividualTimesteps, OneLevelIsTheGlobalSchemeBitForBit) {
    const auto global = run_to(hot_spot_scene(false), 0.05);
    const auto one_level = run_to(hot_spot_scene(true, 1), 0.05);
    EXPECT_EQ(one_level->steps(), global->steps());
    EXPECT_EQ(one_level->time(), global->time());
    expect_bitwise_equal(one_level->particles(), global->particles(), "one level");
    EXPECT_EQ(one_level->diagnostics()["total"], global->diagnostics()["total"]);
}

// With every level allowed the hot spot's particles take shorter steps than
// the rest: fewer particle updates than global steps for the same time, at
// least 80 % of the saving the global run's own bins promise (the bins rise
// at most one level per step within a cycle, so some saving is given up),
// the energy to the integrator's accuracy, and every particle at t_end.
TEST(IndividualTimesteps, ParticlesTakeTheirOwnStepsAndKeepTheEnergy) {
    auto estimate = hot_spot_scene(false);
    const auto global = [&] {
        auto sim = std::make_unique<engine::Simulation<3>>(estimate, hot_spot(10));
        sim->track_timestep_bins(true);
        sim->initialise();
        while (sim->time() < 0.05 - 1e-12)
            sim->step(0.05 - sim->time());
        return sim;
    }();
    const double promised = global->stats().global_updates / global->stats().individual_updates;
    const auto own = run_to(hot_spot_scene(true), 0.05);
    EXPECT_TRUE(own->synchronised());
    EXPECT_EQ(own->time(), global->time());
    const double n = static_cast<double>(global->particles().size());
    const double saved = global->stats().particle_updates / own->stats().particle_updates;
    std::printf("hot spot: %zu global steps, %zu substeps; updates %.0f global, %.0f individual "
                "(%.2fx fewer); E %.9f global, %.9f individual\n",
                global->steps(), own->steps(), global->stats().particle_updates,
                own->stats().particle_updates, saved, global->diagnostics()["total"],
                own->diagnostics()["total"]);
    EXPECT_EQ(global->stats().particle_updates, n * static_cast<double>(global->steps()));
    std::printf("the global run's bins promised %.2fx\n", promised);
    EXPECT_GT(saved, 1.0);
    EXPECT_GT(saved, 0.8 * promised);
    // The global run's own energy error over these steps bounds what the
    // leapfrog keeps; individual steps may not be worse than twice it.
    const auto e0 = [] {
        engine::Simulation<3> s(hot_spot_scene(false), hot_spot(10));
        s.initialise();
        return s.diagnostics()["total"];
    }();
    const double err_global = std::abs(global->diagnostics()["total"] - e0) / e0;
    const double err_own = std::abs(own->diagnostics()["total"] - e0) / e0;
    std::printf("energy error: global %.3g, individual %.3g\n", err_global, err_own);
    EXPECT_LT(err_own, std::max(2 * err_global, 1e-4));
}

TEST(IndividualTimesteps, SameBitsForOneAndTwoThreads) {
    const auto one = run_to(hot_spot_scene(true), 0.02, 1);
    const auto two = run_to(hot_spot_scene(true), 0.02, 2);
    EXPECT_EQ(one->steps(), two->steps());
    expect_bitwise_equal(one->particles(), two->particles(), "1 against 2 threads");
}

// Substeps with inactive blocks run only the active nodes, scheduled by
// their waits (graph) or swept stage by stage (barrier): the same bits.
TEST(IndividualTimesteps, SameBitsInGraphAndBarrierMode) {
    const auto graph = run_to(hot_spot_scene(true), 0.02, 2, engine::Schedule::graph);
    const auto barrier = run_to(hot_spot_scene(true), 0.02, 2, engine::Schedule::barrier);
    EXPECT_EQ(graph->steps(), barrier->steps());
    EXPECT_LT(graph->stats().particle_updates,
              static_cast<double>(graph->particles().size() * graph->steps()));
    expect_bitwise_equal(graph->particles(), barrier->particles(), "graph against barrier");
}

TEST(IndividualTimesteps, ARestartInTheMiddleOfACycleContinuesBitForBit) {
    const double t_end = 0.03;
    const auto straight = run_to(hot_spot_scene(true), t_end);
    engine::Simulation<3> first(hot_spot_scene(true), hot_spot(10));
    first.initialise();
    while (first.synchronised() || first.steps() < 5) // stop mid-cycle
        first.step(t_end - first.time());
    const auto state = first.save_state();
    engine::Simulation<3> again(hot_spot_scene(true), hot_spot(10));
    again.restore_state(state);
    EXPECT_FALSE(again.synchronised());
    while (again.time() < t_end - 1e-12)
        again.step(t_end - again.time());
    EXPECT_EQ(again.steps(), straight->steps());
    expect_bitwise_equal(again.particles(), straight->particles(), "restarted mid-cycle");
}

// At a cycle's end too: the next cycle's first steps come from the limits
// and the interaction lists, which the restore must give back as they were.
TEST(IndividualTimesteps, ARestartAtACyclesEndContinuesBitForBit) {
    const double t1 = 0.015, t2 = 0.03;
    auto to = [](engine::Simulation<3>& sim, double t) {
        while (sim.time() < t - 1e-12)
            sim.step(t - sim.time());
    };
    engine::Simulation<3> straight(hot_spot_scene(true), hot_spot(10));
    straight.initialise();
    to(straight, t1);
    const auto state = straight.save_state();
    to(straight, t2);
    engine::Simulation<3> again(hot_spot_scene(true), hot_spot(10));
    again.restore_state(state);
    EXPECT_TRUE(again.synchronised());
    to(again, t2);
    EXPECT_EQ(again.steps(), straight.steps());
    expect_bitwise_equal(again.particles(), straight.particles(), "restarted at a cycle's end");
}

// The limiter within a cycle, by hand: particles 0 - 1 - 2 in a chain, the
// clock at tick 64. Particles 0 and 2 have just ended their steps and taken
// new ones of 4 and 64 ticks. Particle 1 sleeps on a step of 128 ticks begun
// at tick 0: more than 4x particle 0's, so it is woken, to end with particle
// 0's next step at tick 68 (a step of 68 ticks). Particle 2 may take at most
// 4x its neighbours' shortest (128 before the cut): it keeps 64.
TEST(IndividualTimesteps, ASleepingNeighbourOfAShortStepIsWoken) {
    engine::Particles<3> p(3, engine::FieldSet{Field::position, Field::velocity, Field::mass,
                                               Field::step_begin, Field::step_ticks});
    engine::TimestepHierarchy<3> clock;
    clock.restore({0.0, 1e-3, 64.0}); // at tick 64
    double* begin = p.col(Field::step_begin);
    double* ticks = p.col(Field::step_ticks);
    begin[0] = 64, ticks[0] = 4;  // active: its new step
    begin[1] = 0, ticks[1] = 128; // asleep until tick 128
    begin[2] = 64, ticks[2] = 64; // active: its new step
    const std::vector<char> active{1, 0, 1};
    const std::vector<std::uint64_t> offset{0, 1, 3, 4};
    const std::vector<std::uint32_t> index{1, 0, 2, 1};
    const std::vector<std::uint32_t> count{1, 2, 1};
    const engine::InteractionLists lists{offset.data(), index.data(), count.data()};
    const std::vector<std::uint32_t> active_list{0, 2};
    const auto woken = clock.limit_and_wake(p, active_list, active, lists);
    ASSERT_EQ(woken.index, std::vector<std::uint32_t>{1});
    EXPECT_EQ(woken.old_ticks, std::vector<double>{128});
    EXPECT_EQ(ticks[1], 68);
    EXPECT_EQ(ticks[0], 4);
    EXPECT_EQ(ticks[2], 64);
}

// Cleaning subcycles walk every block at once: refused by name.
TEST(IndividualTimesteps, CleaningSubcyclesAreRefusedByName) {
    engine::Scene<3> scene = hot_spot_scene(true);
    engine::MhdConfig mhd;
    mhd.clean_subcycles = 2;
    scene.mhd = mhd;
    auto p = hot_spot(10);
    p.allocate(Field::B);
    std::fill_n(p.col(Field::B, 2), p.size(), 0.1);
    try {
        engine::Simulation<3> sim(scene, std::move(p));
        FAIL() << "cleaning subcycles with individual timesteps were accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("individual timesteps do not support"),
                  std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("subcycles"), std::string::npos) << e.what();
    }
}

// A checkpoint written with global steps goes on with individual ones: with
// one level, bit for bit as the global run (so nothing the global checkpoint
// leaves out is read before it is recomputed); with many, to the same time.
// A checkpoint of individual steps goes on with global ones only where every
// particle is at the same time.
TEST(IndividualTimesteps, ACheckpointChangesSchemeWhereEveryParticleIsAtOneTime) {
    const double t1 = 0.01, t2 = 0.02;
    engine::Simulation<3> first(hot_spot_scene(false), hot_spot(10));
    first.initialise();
    while (first.time() < t1 - 1e-12)
        first.step(t1 - first.time());
    const auto state = first.save_state();
    auto go_on = [&](engine::Simulation<3>& sim) {
        sim.restore_state(state);
        while (sim.time() < t2 - 1e-12)
            sim.step(t2 - sim.time());
    };
    engine::Simulation<3> global(hot_spot_scene(false), hot_spot(10)),
        one_level(hot_spot_scene(true, 1), hot_spot(10)),
        individual(hot_spot_scene(true), hot_spot(10));
    go_on(global);
    go_on(one_level);
    go_on(individual);
    EXPECT_EQ(one_level.steps(), global.steps());
    expect_bitwise_equal(one_level.particles(), global.particles(), "global checkpoint, one level");
    EXPECT_EQ(individual.time(), global.time());
    EXPECT_TRUE(individual.synchronised());
    EXPECT_LT(individual.stats().particle_updates, global.stats().particle_updates);
    // Back to global steps from the synchronised individual run: accepted.
    engine::Simulation<3> back(hot_spot_scene(false), hot_spot(10));
    EXPECT_NO_THROW(back.restore_state(individual.save_state()));
    // From the middle of a cycle: refused, saying why.
    engine::Simulation<3> mid(hot_spot_scene(true), hot_spot(10));
    mid.restore_state(state);
    while (mid.synchronised() || mid.steps() < first.steps() + 3)
        mid.step(t2 - mid.time());
    engine::Simulation<3> refused(hot_spot_scene(false), hot_spot(10));
    try {
        refused.restore_state(mid.save_state());
        FAIL() << "a mid-cycle checkpoint was continued with global steps";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("middle of a cycle"), std::string::npos) << e.what();
    }
}

} // namespace
