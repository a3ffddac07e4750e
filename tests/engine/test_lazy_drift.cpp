// Drift on demand (engine/lazy_drift.hpp): a substep drifts the blocks it
// reads and no others; the neighbour check still bounds every particle's
// displacement at the present time; and the run is the one that drifts every
// block at every substep, to round-off, for fewer blocks drifted.
#include "support/lattice.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

namespace {

using engine::Field;

TEST(LazyDrift, SelectsTheActiveBlocksHalosAndBoundsTheOthers) {
    engine::LazyDrift lazy;
    lazy.reset(5, 0);
    const std::vector<std::vector<std::uint32_t>> halos{{0, 1}, {0, 1, 2}, {1, 2}, {3}, {3, 4}};
    const std::vector<std::uint32_t> active{1};
    const auto read = lazy.select(active, halos);
    EXPECT_EQ(std::vector<std::uint32_t>(read.begin(), read.end()),
              (std::vector<std::uint32_t>{0, 1, 2}));
    lazy.drifted(read, 8);
    const auto behind = lazy.behind(8);
    EXPECT_EQ(std::vector<std::uint32_t>(behind.begin(), behind.end()),
              (std::vector<std::uint32_t>{3, 4}));
    lazy.set_speed(3, 2.0);
    EXPECT_EQ(lazy.lag(3, 8, 0.5), 8.0); // 2 * (8 - 0) * 0.5
    EXPECT_EQ(lazy.lag(1, 8, 0.5), 0.0);
    engine::LazyDrift again;
    again.restore(lazy.save(), 5);
    EXPECT_EQ(again.lag(3, 8, 0.5), 8.0);
    EXPECT_THROW(again.restore(lazy.save(), 4), std::invalid_argument);
}

// The speed bound of a block: a particle whose opening kick still waits
// (its step begins where the block was left) will drift with v + a dt/2, not
// with its old half-step velocity; the others with their half-step velocity.
TEST(LazyDrift, TheSpeedBoundTakesThePendingOpeningKick) {
    physics::Effect<3> velocity;
    velocity.evolved = {
        {Field::velocity, Field::velocity_half, Field::velocity_pred, Field::acceleration}};
    const engine::Integrator<3> kdk({velocity});
    engine::Particles<3> p(2, engine::FieldSet{Field::position, Field::velocity, Field::mass,
                                               Field::velocity_half, Field::velocity_pred,
                                               Field::acceleration, Field::step_begin,
                                               Field::step_ticks});
    for (int d = 0; d < 3; ++d)
        for (std::size_t i = 0; i < 2; ++i)
            p.col(Field::velocity, d)[i] = p.col(Field::velocity_half, d)[i] =
                p.col(Field::acceleration, d)[i] = 0;
    // Particle 0 opens at tick 8, where the block was left: 1 + 0.5 * 4 ticks * 0.5 s * 2 = 3.
    p.col(Field::step_begin)[0] = 8, p.col(Field::step_ticks)[0] = 4;
    p.col(Field::velocity, 0)[0] = 1, p.col(Field::acceleration, 0)[0] = 2;
    p.col(Field::velocity_half, 0)[0] = 0.5; // its last step's, no longer used
    // Particle 1 opened at tick 0: it drifts with its half-step velocity, 2.
    p.col(Field::step_begin)[1] = 0, p.col(Field::step_ticks)[1] = 16;
    p.col(Field::velocity_half, 1)[1] = 2;
    EXPECT_NEAR(kdk.drift_speed(p, 0, 2, 8, 0.5), 3.0, 1e-11);
    // Left at tick 0 instead, it is particle 1 whose kick waits (v = a = 0), and
    // particle 0 drifts with its half-step velocity: 0.5.
    EXPECT_NEAR(kdk.drift_speed(p, 0, 2, 0, 0.5), 0.5, 1e-11);
}

// A stirred periodic square with a small hot spot, in small blocks: in 2D a
// block's halo is a few blocks, so a substep's active blocks and their
// halos are a part of the square.
engine::Scene<2> hot_spot_scene(bool lazy) {
    engine::Scene<2> scene;
    scene.box = {{0, 0}, {1, 1}, {true, true}};
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.conductivity = engine::ConductivityConst{1.0};
    scene.numerics.block_size = 16;
    scene.numerics.individual_timesteps = true;
    scene.numerics.lazy_drift = lazy;
    return scene;
}

engine::Particles<2> hot_spot(int n) {
    auto p = testing_support::square_lattice(n, 1.0, 1.2);
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> stir(-0.3, 0.3);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double r2 = 0;
        for (int d = 0; d < 2; ++d) {
            r2 += std::pow(p.col(Field::position, d)[i] - 0.5, 2);
            p.col(Field::velocity, d)[i] = stir(rng);
        }
        p.col(Field::internal_energy)[i] = 1.0 + 1000.0 * std::exp(-r2 / 0.002);
    }
    return p;
}

// The largest displacement since the lists were built, from `now`'s positions.
double largest_drift(const engine::Simulation<2>& lists, const engine::Particles<2>& now) {
    const auto& x0 = lists.neighbour_maintenance().build_positions();
    double d2max = 0;
    for (std::size_t i = 0; i < now.size(); ++i) {
        double d2 = 0;
        for (int d = 0; d < 2; ++d) {
            double dx = now.col(Field::position, d)[i] - x0[d][i];
            dx -= std::round(dx); // unit periodic box
            d2 += dx * dx;
        }
        d2max = std::max(d2max, d2);
    }
    return std::sqrt(d2max);
}

// Side by side with the run that drifts every block: while both have rebuilt
// their lists at the same substeps, the lazy run's drift bound is at least
// every particle's true displacement (the eager run's positions), even where
// the particle's block was not drifted; at the end, the same state to
// round-off, for fewer blocks drifted.
TEST(LazyDrift, BoundsEveryDisplacementAndMatchesTheEagerDrift) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    const double t_end = 0.02;
    engine::Simulation<2> lazy(hot_spot_scene(true), hot_spot(48));
    engine::Simulation<2> eager(hot_spot_scene(false), hot_spot(48));
    lazy.initialise();
    eager.initialise();
    int compared = 0, bound_needed_lag = 0;
    while (eager.time() < t_end - 1e-12) {
        lazy.step(t_end - lazy.time());
        eager.step(t_end - eager.time());
        ASSERT_EQ(lazy.steps(), eager.steps());
        if (lazy.stats().rebuilds != eager.stats().rebuilds ||
            lazy.particles().ids() != eager.particles().ids())
            continue;
        const double truth = largest_drift(lazy, eager.particles());
        const double shown = largest_drift(lazy, lazy.particles()); // stale positions
        EXPECT_GE(lazy.neighbour_maintenance().dmax(), truth - 1e-14) << "substep " << lazy.steps();
        ++compared;
        bound_needed_lag += shown < truth - 1e-12;
    }
    std::printf("lazy drift: %d substeps compared, %d where the stale positions alone "
                "understate the largest drift; blocks drifted %.0f lazy, %.0f eager\n",
                compared, bound_needed_lag, lazy.stats().blocks_drifted,
                eager.stats().blocks_drifted);
    EXPECT_GT(compared, 10);
    EXPECT_GT(bound_needed_lag, 0); // the scene tests the lag term
    EXPECT_LT(lazy.stats().blocks_drifted, 0.8 * eager.stats().blocks_drifted);
    ASSERT_TRUE(lazy.synchronised());
    ASSERT_EQ(lazy.particles().ids(), eager.particles().ids());
    double dx = 0, dv = 0;
    for (int d = 0; d < 2; ++d)
        for (std::size_t i = 0; i < lazy.particles().size(); ++i) {
            dx = std::max(dx, std::fabs(lazy.particles().col(Field::position, d)[i] -
                                        eager.particles().col(Field::position, d)[i]));
            dv = std::max(dv, std::fabs(lazy.particles().col(Field::velocity, d)[i] -
                                        eager.particles().col(Field::velocity, d)[i]));
        }
    // Drifting in one piece or in several rounds differently: round-off only
    // (a skipped opening kick would be off by dt a, about 1e-3 here).
    EXPECT_LT(dx, 1e-12);
    EXPECT_LT(dv, 1e-10);
    EXPECT_NEAR(lazy.diagnostics()["total"], eager.diagnostics()["total"],
                1e-12 * std::fabs(eager.diagnostics()["total"]));
}

// A checkpoint where some blocks lag behind the clock holds each block's
// tick and speed bound: the restart continues bit for bit.
TEST(LazyDrift, ARestartWithBlocksLeftBehindContinuesBitForBit) {
    const double t_end = 0.01;
    auto to_end = [&](engine::Simulation<2>& sim) {
        while (sim.time() < t_end - 1e-12)
            sim.step(t_end - sim.time());
    };
    engine::Simulation<2> straight(hot_spot_scene(true), hot_spot(48));
    straight.initialise();
    to_end(straight);
    engine::Simulation<2> first(hot_spot_scene(true), hot_spot(48));
    first.initialise();
    auto behind = [&] {
        const auto ticks = first.lazy_drift().ticks();
        return std::count_if(ticks.begin(), ticks.end(),
                             [&](double t) { return t != first.clock().tick(); });
    };
    while (first.time() < t_end - 1e-12 && (first.synchronised() || behind() == 0))
        first.step(t_end - first.time());
    ASSERT_GT(behind(), 0) << "no substep left a block behind";
    engine::Simulation<2> again(hot_spot_scene(true), hot_spot(48));
    again.restore_state(first.save_state());
    to_end(again);
    EXPECT_EQ(again.steps(), straight.steps());
    ASSERT_EQ(again.particles().ids(), straight.particles().ids());
    for (const Field f : {Field::position, Field::velocity, Field::internal_energy})
        for (int d = 0; d < engine::component_count<2>(f); ++d)
            EXPECT_EQ(0, std::memcmp(again.particles().col(f, d), straight.particles().col(f, d),
                                     again.particles().size() * sizeof(double)))
                << engine::field_name(f) << " differs";
}

} // namespace
