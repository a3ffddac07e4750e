// Driven turbulence (apps/turbulence, physics/effects/driving.hpp): the
// driving keeps the total momentum at zero, runs beside the density solve in
// the step graph, gives the same bits for any thread count, and a short 16^3
// Mach 10 run behaves as the literature says (docs/references.md).
#include "apps/turbulence/turbulence.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <string>

namespace {

namespace turb = apps::turbulence;
using engine::Field;

constexpr double mach = 10, cs = 1;
const double T = turb::turnover_time(mach, cs);

engine::Scene<3> turbulence_scene(std::optional<engine::ResistivitySwitch> resistivity,
                                  int clean_subcycles = 0, int timestep_levels = 0) {
    engine::Scene<3> scene;
    scene.numerics.individual_timesteps = timestep_levels > 0; // 0: global steps
    scene.numerics.timestep_levels = std::max(timestep_levels, 1);
    scene.box = turb::box();
    scene.eos = engine::Isothermal{cs};
    scene.viscosity = engine::ViscosityCD10{};
    if (resistivity) {
        engine::MhdConfig mhd;
        mhd.resistivity = *resistivity;
        mhd.clean_factor = turb::default_clean_factor; // as the app
        mhd.clean_subcycles = clean_subcycles;
        scene.mhd = mhd;
    }
    scene.driving = turb::forcing_for(mach, cs);
    return scene;
}

std::unique_ptr<engine::Simulation<3>> make_run(int n, std::optional<engine::ResistivitySwitch> res,
                                                double b0 = 1.4142e-5, int clean_subcycles = 0,
                                                int timestep_levels = 0) {
    return std::make_unique<engine::Simulation<3>>(
        turbulence_scene(res, clean_subcycles, timestep_levels),
        turb::make_lattice(n, 1.2, res ? std::optional<double>(b0) : std::nullopt));
}

TEST(TurbulenceSetup, TurnoverTimeAndLattice) {
    EXPECT_DOUBLE_EQ(T, 0.05); // docs/references.md: T = L / (2 M c_s) = 0.05
    const auto p = turb::make_lattice(8, 1.2, std::nullopt);
    EXPECT_EQ(p.size(), 512u);
    double mass = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        mass += p.col(Field::mass)[i];
    EXPECT_NEAR(mass, turb::rho0 * 1.0, 1e-14);
    EXPECT_THROW(turb::make_lattice(4, 1.2, std::nullopt), std::invalid_argument);
}

// The growth fit recovers a known exponential, stops where the ratio passes
// the saturation level, and refuses too few samples.
TEST(TurbulenceSetup, GrowthFitRecoversAKnownRate) {
    std::vector<std::pair<double, double>> ratio;
    for (int k = 0; k <= 300; ++k) {
        const double t = 0.05 * k * T; // 0..15 T, levelling off at 0.02 from 10.8 T
        ratio.emplace_back(t, std::min(1e-10 * std::exp(1.7 * t / T), 0.02));
    }
    const auto fit = turb::fit_growth(ratio, T, 2.0, 1e-3);
    ASSERT_TRUE(fit.has_value());
    EXPECT_NEAR(fit->rate, 1.7, 1e-9);
    EXPECT_NEAR(fit->log_amplitude, std::log(1e-10), 1e-8);
    EXPECT_NEAR(fit->t_start, 2.0, 1e-12);
    // ln(1e-3 / 1e-10) / 1.7 = 9.48 T: the first sample above 1e-3 ends the fit.
    EXPECT_NEAR(fit->t_end, 9.5, 1e-9);
    EXPECT_FALSE(turb::fit_growth({{0.0, 1e-10}, {T, 2e-10}}, T, 0.0, 1e-3).has_value());
    // Levelling off at 2e-5 (pm05 at 32^3): the fit ends at 2e-6, not on the plateau.
    for (auto& [t, r] : ratio)
        r = std::min(r, 2e-5);
    const auto early = turb::fit_growth(ratio, T, 2.0, 1e-3);
    ASSERT_TRUE(early.has_value());
    EXPECT_NEAR(early->rate, 1.7, 1e-9);
    EXPECT_NEAR(early->t_end, 5.85, 1e-9); // ln(2e-6 / 1e-10) / 1.7 = 5.83: the next sample
}

// A hydro scene carries no magnetic array and runs no magnetic effect.
TEST(TurbulenceSetup, HydroSceneHasNoMagneticFields) {
    auto sim = make_run(8, std::nullopt);
    for (Field f : {Field::B, Field::B_over_rho, Field::alpha_B, Field::psi_ch, Field::div_B})
        EXPECT_FALSE(sim->particles().has(f)) << field_name(f);
    EXPECT_FALSE(sim->particles().has(Field::internal_energy)); // isothermal
    EXPECT_TRUE(sim->particles().has(Field::drive_acceleration));
}

// The forced box from rest: the mean driving force is removed every step, and
// pair forces are antisymmetric, so sum m v stays at round-off (against
// sum m |v|, which grows to ~M c_s).
TEST(TurbulenceDriving, TotalMomentumStaysZero) {
    auto sim = make_run(10, std::nullopt);
    sim->initialise();
    double worst = 0;
    for (int s = 0; s < 60; ++s) {
        sim->step(1.0);
        const auto& p = sim->particles();
        double momentum[3] = {0, 0, 0}, scale = 0, drive_mean[3] = {0, 0, 0}, drive_scale = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double m = p.col(Field::mass)[i];
            double speed = 0, drive = 0;
            for (int d = 0; d < 3; ++d) {
                momentum[d] += m * p.col(Field::velocity, d)[i];
                drive_mean[d] += m * p.col(Field::drive_acceleration, d)[i];
                speed += std::pow(p.col(Field::velocity, d)[i], 2);
                drive += std::pow(p.col(Field::drive_acceleration, d)[i], 2);
            }
            scale += m * std::sqrt(speed);
            drive_scale += m * std::sqrt(drive);
        }
        for (int d = 0; d < 3; ++d) {
            worst = std::max(worst, std::abs(momentum[d]) / scale);
            EXPECT_LT(std::abs(drive_mean[d]), 1e-13 * drive_scale) << "step " << s;
        }
    }
    std::printf("driven 10^3 box, 60 steps: |sum m v| / sum m|v| at most %.2e\n", worst);
    EXPECT_LT(worst, 1e-12);
    EXPECT_GT(sim->diagnostics()["kinetic"], 0);
    EXPECT_GT(sim->diagnostics()["driving_power"], 0); // the driving puts energy in
}

// The driving needs only positions: its node shares no field with the density
// solve, so the graph runs them side by side; the force walk waits for the
// global mean removal.
TEST(TurbulenceDriving, RunsBesideTheDensitySolve) {
    auto sim = make_run(12, std::nullopt);
    sim->initialise();
    const auto& g = sim->graph();
    auto index_of = [&](const std::string& name) {
        for (std::size_t s = 0; s < g.stage_count(); ++s)
            if (g.stages()[s].name == name) return s;
        ADD_FAILURE() << "no stage " << name;
        return std::size_t(0);
    };
    const std::size_t external = index_of("external"), reduce = index_of("external reduce"),
                      density = index_of("density"), forces = index_of("forces");
    EXPECT_TRUE(g.stages()[reduce].global);
    for (std::size_t b = 0; b < g.block_count(); ++b)
        for (const auto& [stage, block] : g.predecessors(density, b))
            EXPECT_NE(stage, external) << "density waits for the driving in block " << b;
    bool forces_wait_for_mean = false;
    for (const auto& [stage, block] : g.predecessors(forces, 0))
        forces_wait_for_mean |= stage == reduce;
    EXPECT_TRUE(forces_wait_for_mean);
}

// Same inputs, same bits, whatever the thread count: the driving included.
TEST(TurbulenceDriving, SameBitsForOneAndTwoThreads) {
    auto run_with = [](int threads) {
        tbb::task_arena arena(threads);
        std::vector<double> out;
        arena.execute([&] {
            auto sim = make_run(10, engine::ResistivityTP13{});
            sim->initialise();
            for (int s = 0; s < 15; ++s)
                sim->step(1.0);
            const auto& p = sim->particles();
            for (Field f : {Field::position, Field::velocity, Field::B_over_rho})
                for (int d = 0; d < 3; ++d)
                    out.insert(out.end(), p.col(f, d), p.col(f, d) + p.size());
        });
        return out;
    };
    EXPECT_EQ(run_with(1), run_with(2));
}

// The mean removal weights each particle by its impulse m dt: with steps of
// 1, 1/2 and 1/4 the kicks it leaves add no momentum (plain mass weights
// would leave sum m dt a_x = 0.25 here), and equal steps give mass weights.
TEST(TurbulenceDriving, MeanRemovalBalancesTheKicksOfUnequalSteps) {
    const std::vector<double> m{1, 1, 2}, step{1, 0.5, 0.25};
    std::vector<double> ax{1, -1, 0.5}, ay{0, 0, 0}, az{2, 2, 2};
    const std::vector<std::uint32_t> active{0, 1, 2};
    physics::BlockContext<3> ctx;
    ctx.active = active;
    ctx.step = step.data();
    physics::remove_mean_impulse(ctx, m.data(), {ax.data(), ay.data(), az.data()});
    double px = 0, pz = 0;
    for (std::size_t i = 0; i < 3; ++i) {
        px += m[i] * step[i] * ax[i];
        pz += m[i] * step[i] * az[i];
    }
    EXPECT_NEAR(px, 0, 1e-15);
    EXPECT_NEAR(pz, 0, 1e-15);
    EXPECT_NEAR(ax[0] - ax[1], 2, 1e-15); // a shift, not a rescaling
    ctx.step = nullptr;
    ctx.dt = 0.1;
    std::vector<double> bx{1, -1, 0.5};
    physics::remove_mean_impulse(ctx, m.data(), {bx.data(), ay.data(), az.data()});
    EXPECT_NEAR(m[0] * bx[0] + m[1] * bx[1] + m[2] * bx[2], 0, 1e-15);
}

// One timestep level is the global scheme bit for bit, the driving's global
// node included (it sees every particle, each with weight m exactly).
TEST(TurbulenceDriving, OneTimestepLevelIsTheGlobalSchemeBitForBit) {
    auto run = [](int levels) {
        auto sim = make_run(16, std::nullopt, 0, 0, levels);
        sim->initialise();
        for (int s = 0; s < 8; ++s)
            sim->step(1.0);
        return sim;
    };
    const auto global = run(0), one_level = run(1);
    ASSERT_EQ(global->time(), one_level->time());
    for (Field f : {Field::position, Field::velocity, Field::drive_acceleration})
        for (int d = 0; d < 3; ++d)
            for (std::size_t i = 0; i < global->particles().size(); ++i)
                ASSERT_EQ(global->particles().col(f, d)[i], one_level->particles().col(f, d)[i])
                    << field_name(f) << " of particle " << i;
}

// With individual timesteps the pair forces act on a and b at different
// times, so the momentum is no longer conserved to round-off. Phantom's
// linear momentum error with its individual steps reached 4e-3 of sum m|v|
// after one turnover time at 32^3 (3e-4 with global steps, measured on this
// machine): the engine's may be no worse over one turnover at 12^3, where
// the particles spread over several levels.
TEST(TurbulenceDriving, IndividualTimestepsKeepTheMomentumWithinPhantomsError) {
    auto sim = make_run(12, std::nullopt, 0, 0, 31);
    sim->initialise();
    double worst = 0;
    std::size_t substeps = 0;
    while (sim->time() < T - 1e-12) {
        sim->step(T - sim->time());
        ++substeps;
        if (!sim->synchronised()) continue;
        const auto& p = sim->particles();
        double momentum[3] = {0, 0, 0}, scale = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double m = p.col(Field::mass)[i];
            double speed = 0;
            for (int d = 0; d < 3; ++d) {
                momentum[d] += m * p.col(Field::velocity, d)[i];
                speed += std::pow(p.col(Field::velocity, d)[i], 2);
            }
            scale += m * std::sqrt(speed);
        }
        worst = std::max(worst, std::hypot(momentum[0], momentum[1], momentum[2]) / scale);
    }
    const double updates =
        sim->stats().particle_updates / static_cast<double>(sim->particles().size());
    std::printf("driven 12^3 box, individual steps, 1 T: %zu substeps, %.1f updates per particle, "
                "|sum m v| / sum m|v| at most %.2e\n",
                substeps, updates, worst);
    EXPECT_LT(updates, static_cast<double>(substeps)); // the particles did spread over levels
    EXPECT_LT(worst, 4e-3);
    EXPECT_GT(sim->diagnostics()["driving_power"], 0);
}

// The checkpoint holds the pattern itself (OU values, generator, update
// count), not just the seed: a restored run does not replay the updates.
TEST(TurbulenceDriving, EngineStateHoldsThePattern) {
    auto sim = make_run(8, std::nullopt);
    sim->initialise();
    for (int s = 0; s < 10; ++s)
        sim->step(1.0);
    const auto state = sim->save_state();
    const std::vector<double>* pattern = nullptr;
    for (const auto& [name, values] : state.effects)
        if (name == "turbulence driving.pattern") pattern = &values;
    ASSERT_NE(pattern, nullptr);
    const auto updates = std::bit_cast<std::uint64_t>(pattern->front());
    const double update_interval = turb::forcing_for(mach, cs).update_interval;
    EXPECT_EQ(updates, static_cast<std::uint64_t>(std::floor(sim->time() / update_interval)));
    EXPECT_GT(updates, 0u);
    EXPECT_EQ(pattern->size(), 5u + 6u * 43u); // count, generator, 43 weighted modes
    auto restored = make_run(8, std::nullopt);
    restored->restore_state(state);
    EXPECT_EQ(restored->save_state().effects, state.effects);
}

// One 16^3 Mach 10 run with the Tricco-Price switch for 2 T, shared by the
// tests below (a few seconds).
struct ShortRun {
    std::unique_ptr<engine::Simulation<3>> sim;
    double mach_reached_by_2T = 0, divb_mean_max = 0, divb_mean_final = 0;
    bool finite = true;
    double alpha_b_densest = 0;
    double emag_final = 0;
};

ShortRun run_16_cubed(engine::ResistivitySwitch res, double t_end_T, int clean_subcycles = 0) {
    ShortRun r;
    r.sim = make_run(16, res, 1.4142e-5, clean_subcycles);
    r.sim->initialise();
    while (r.sim->time() < t_end_T * T - 1e-12) {
        r.sim->step(t_end_T * T - r.sim->time());
        const auto stats = turb::flow_statistics(r.sim->particles(), cs);
        r.mach_reached_by_2T = std::max(r.mach_reached_by_2T, stats.mach_rms_mass);
        const double divb = r.sim->diagnostics()["divb_error_mean"];
        r.finite = r.finite && std::isfinite(divb) && std::isfinite(stats.mach_rms_mass);
        if (r.sim->time() > 0.25 * T) r.divb_mean_max = std::max(r.divb_mean_max, divb);
        r.divb_mean_final = divb;
    }
    r.alpha_b_densest = turb::mean_alpha_b_in_densest(r.sim->particles(), 0.05);
    r.emag_final = r.sim->diagnostics()["magnetic"];
    return r;
}

const ShortRun& tp13_run() {
    static const ShortRun r = run_16_cubed(engine::ResistivityTP13{}, 2.0);
    return r;
}
const ShortRun& tp13_subcycled_run() {
    static const ShortRun r = run_16_cubed(engine::ResistivityTP13{}, 2.0, 4);
    return r;
}
const ShortRun& pm05_run() {
    static const ShortRun r = run_16_cubed(engine::ResistivityPM05{}, 2.0);
    return r;
}

// docs/references.md: the driving brings the flow to steady state after ~2 T at
// rms Mach ~10; by 2 T it must be well supersonic (the bound, Mach > 3).
TEST(TurbulenceShortRun, StaysFiniteAndReachesMach3) {
    const auto& r = tp13_run();
    std::printf("16^3 Mach 10, tp13, 2 T: rms Mach reached %.3g, mean h|div B|/|B| final %.3g, "
                "max after 0.25 T %.3g\n",
                r.mach_reached_by_2T, r.divb_mean_final, r.divb_mean_max);
    EXPECT_TRUE(r.finite);
    EXPECT_GT(r.mach_reached_by_2T, 3.0);
}

// The bound: mean h|div B|/|B| < 0.05 over a 16^3 run. The real-time
// cleaning alone does not meet it: the weak field is folded to the kernel
// scale (tp13's h|grad B|/|B| averages 0.75) and the error stays near 0.11
// with c_h = 10 v_fast (0.18 with c_h = v_fast). Four cleaning subcycles per
// step (each round spreads and damps the divergence over ~0.3 h of pseudo
// time at every particle) bring it to ~0.024, for about 1.8 times the step cost.
TEST(TurbulenceShortRun, KeepsMeanDivBBelowFivePerCentWithFourCleaningSubcycles) {
    const auto& r = tp13_subcycled_run();
    std::printf("16^3, tp13, 4 cleaning subcycles: mean h|div B|/|B| max after 0.25 T %.3g "
                "(without subcycles %.3g), rms Mach %.3g\n",
                r.divb_mean_max, tp13_run().divb_mean_max, r.mach_reached_by_2T);
    EXPECT_TRUE(r.finite);
    EXPECT_LT(r.divb_mean_max, 0.05);
    EXPECT_GT(r.mach_reached_by_2T, 3.0);
    // The rounds remove the field's divergent part, not the field: a scheme
    // that lowered h|div B|/|B| by diffusing B itself away would lose most of
    // E_mag. The divergent part is a few tens of per cent of |B| at most when
    // h|div B|/|B| ~ 0.1 (measured at 32^3: 15 % of E_mag at 2 T).
    std::printf("E_mag at 2 T: %.4g with subcycles, %.4g without\n", r.emag_final,
                tp13_run().emag_final);
    EXPECT_GT(r.emag_final, 0.5 * tp13_run().emag_final);
}

// What the resistivity switch buys for div B: without resistivity (pm05's
// alpha_B stays ~1e-5, below) the folded field's divergence error runs away
// (0.75 at 2 T at 16^3); the Tricco-Price switch diffuses the kernel-scale
// folds and keeps it several times lower.
TEST(TurbulenceShortRun, TriccoPriceKeepsDivBFarBelowPriceMonaghan) {
    std::printf("mean h|div B|/|B| at 2 T: tp13 %.3g, pm05 %.3g\n", tp13_run().divb_mean_final,
                pm05_run().divb_mean_final);
    EXPECT_LT(tp13_run().divb_mean_final, 0.5 * pm05_run().divb_mean_final);
    EXPECT_LT(tp13_run().divb_mean_max, 0.2); // well below O(1), where B is noise
}

// The seed's claim: at B0 = 1.4142e-5 the Tricco-Price switch turns on in the
// shocks (h|grad B|/|B| is scale free), while the Price-Monaghan switch's
// source max(|div B|, |curl B|)/sqrt(rho) scales with |B| and leaves alpha_B
// near its floor (0): its equilibrium is ~10 v_A / v_sig ~ 1e-5 here.
TEST(TurbulenceShortRun, TriccoPriceSwitchesOnInShocksPriceMonaghanDoesNot) {
    const double tp13 = tp13_run().alpha_b_densest, pm05 = pm05_run().alpha_b_densest;
    std::printf("mean alpha_B in the densest 5 %% at 2 T: tp13 %.3g, pm05 %.3g\n", tp13, pm05);
    EXPECT_GT(tp13, 0.1);
    EXPECT_LT(pm05, 1e-3);
}

} // namespace
