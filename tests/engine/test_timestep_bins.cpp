// Power-of-two timestep bins (engine/timestep_bins.hpp) and the per-particle
// timestep limits they are made from: each level is the power of two just
// below the particle's limit, the limiter keeps neighbours within a factor 4,
// the update count is sum 2^-L, and all of it is the same for any thread count.
#include "engine/timestep_bins.hpp"
#include "support/lattice.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

// Lists from explicit neighbour sets.
engine::NeighbourLists lists_of(const std::vector<std::vector<std::uint32_t>>& of) {
    engine::NeighbourLists l;
    l.offset.push_back(0);
    std::vector<std::uint32_t> flat;
    for (const auto& v : of) {
        flat.insert(flat.end(), v.begin(), v.end());
        l.offset.push_back(flat.size());
    }
    l.index.resize(flat.size());
    std::copy(flat.begin(), flat.end(), l.index.data());
    return l;
}

TEST(TimestepBins, EachLevelIsThePowerOfTwoJustBelowTheParticlesLimit) {
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<double> dt{0.5, 0.75, 1.0, 1.999, 2.0, 500.0, inf};
    const auto bins =
        engine::timestep_bins(dt, lists_of(std::vector(dt.size(), std::vector<std::uint32_t>{})));
    EXPECT_EQ(bins.dt_min, 0.5);
    const std::vector<int> expected{0, 0, 1, 1, 2, 9, engine::TimestepBins::max_level};
    for (std::size_t i = 0; i < dt.size(); ++i) {
        EXPECT_EQ(bins.level[i], expected[i]) << "dt " << dt[i];
        EXPECT_LE(std::ldexp(bins.dt_min, bins.level[i]), dt[i]); // never above the limit
    }
}

// A chain 0 - 1 - 2 - ... where only particle 0 needs a short step: the
// limiter lets each further link rise two levels (a factor 4), up to the
// particle's own level.
TEST(TimestepBins, TheLimiterKeepsNeighboursWithinAFactorFour) {
    const std::size_t n = 14;
    std::vector<double> dt(n, 1e6); // level 19 alone: 2^19 <= 1e6 < 2^20
    dt[0] = 1.0;
    std::vector<std::vector<std::uint32_t>> of(n);
    for (std::uint32_t i = 0; i + 1 < n; ++i) {
        of[i].push_back(i + 1);
        of[i + 1].push_back(i);
    }
    const auto bins = engine::timestep_bins(dt, lists_of(of));
    for (std::size_t i = 0; i < n; ++i)
        EXPECT_EQ(bins.level[i], std::min<int>(19, 2 * static_cast<int>(i))) << "particle " << i;
}

TEST(TimestepBins, UpdatesPerUnitTimeAreTheSumOfTwoToTheMinusLevel) {
    engine::TimestepBins bins;
    bins.level = {0, 1, 2, 2};
    EXPECT_EQ(bins.update_fraction(), (1 + 0.5 + 0.25 + 0.25) / 4);
    EXPECT_EQ(bins.histogram(), (std::vector<std::size_t>{1, 1, 2}));
}

TEST(TimestepBins, SameLevelsForAnyThreadCount) {
    const std::size_t n = 50000;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> logdt(-6.0, 0.0);
    std::uniform_int_distribution<std::uint32_t> pick(0, n - 1);
    std::vector<double> dt(n);
    std::vector<std::vector<std::uint32_t>> of(n);
    for (std::size_t i = 0; i < n; ++i) {
        dt[i] = std::pow(10.0, logdt(rng));
        for (int k = 0; k < 4; ++k) { // symmetric, as the engine's interaction lists are
            const std::uint32_t j = pick(rng);
            of[i].push_back(j);
            of[j].push_back(static_cast<std::uint32_t>(i));
        }
    }
    const auto lists = lists_of(of);
    std::vector<std::vector<std::uint8_t>> levels;
    for (const int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        levels.push_back(engine::timestep_bins(dt, lists).level);
    }
    EXPECT_EQ(levels[0], levels[1]);
    // ... and the limiter holds over every listed pair.
    for (std::size_t i = 0; i < n; ++i)
        for (const std::uint32_t j : lists.of(i))
            ASSERT_LE(levels[0][i], levels[0][j] + engine::TimestepBins::limiter_gap);
}

// The engine's per-particle limits: for a hydro scene each particle's dt is
// min(C_cour h / v_sig, C_force sqrt(h / |a|)), and the step is their minimum.
TEST(TimestepBins, EachParticlesLimitIsItsCourantAndForceCondition) {
    using engine::Field;
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    auto p = testing_support::cubic_lattice(12, 1.0, 1.2);
    for (std::size_t i = 0; i < p.size(); ++i) { // a pressure bump: forces and v_sig vary
        const double x = p.col(Field::position, 0)[i] - 0.5;
        p.col(Field::internal_energy)[i] = 1.0 + 4.0 * std::exp(-x * x / 0.01);
    }
    engine::Simulation<3> sim(scene, std::move(p));
    sim.track_timestep_bins(true);
    sim.initialise();
    sim.step(1.0);
    const auto& q = sim.particles();
    const auto dt = sim.plan().particle_dt();
    const double* h = q.col(Field::smoothing_length);
    const double* vsig = q.col(Field::vsig_max);
    double smallest = std::numeric_limits<double>::infinity(), largest = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        double a2 = 0;
        for (int c = 0; c < 3; ++c)
            a2 += std::pow(q.col(Field::acceleration, c)[i], 2);
        const double expected =
            std::fmin(scene.numerics.courant * h[i] / vsig[i],
                      scene.numerics.force_factor * std::sqrt(h[i] / std::sqrt(a2)));
        ASSERT_EQ(dt[i], expected) << "particle " << i;
        smallest = std::min(smallest, dt[i]);
        largest = std::max(largest, dt[i]);
    }
    EXPECT_EQ(sim.next_dt(), smallest);
    EXPECT_GT(largest, 1.5 * smallest); // the bump spreads the limits over more than one bin
    EXPECT_GT(sim.timestep_bins().histogram().size(), 1u);
}

// A uniform lattice at rest: every particle has the same limit, so one bin,
// and individual steps would save nothing.
TEST(TimestepBins, AUniformLatticeAtRestIsOneBin) {
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    engine::Simulation<3> sim(scene, testing_support::cubic_lattice(8, 1.0, 1.2));
    sim.track_timestep_bins(true);
    sim.initialise();
    for (int s = 0; s < 3; ++s)
        sim.step(1.0);
    EXPECT_EQ(sim.timestep_bins().histogram().size(), 1u);
    EXPECT_EQ(sim.stats().global_updates, 3.0 * 512);
    EXPECT_NEAR(sim.stats().individual_updates / sim.stats().global_updates, 1.0, 1e-12);
}

} // namespace
