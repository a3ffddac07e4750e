// Circularly polarised Alfven wave: second-order convergence, Phantom's
// published 3D error (docs/references.md), and the Tricco-Price switch reading
// h k dB / |B| on the smooth wave.
#include "apps/alfven_wave/alfven_wave.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using engine::Field;

template <int Dim>
std::unique_ptr<engine::Simulation<Dim>> wave(int n, physics::AnyKernel kernel, int modes = 1) {
    engine::Scene<Dim> scene;
    scene.box = apps::alfven::box<Dim>();
    scene.eos = engine::Adiabatic{apps::alfven::gamma};
    scene.viscosity = engine::ViscosityConst{0.0};
    scene.numerics.kernel = kernel;
    scene.mhd = engine::MhdConfig{};
    const double hfact = physics::kernel_default_hfact(kernel);
    auto sim = std::make_unique<engine::Simulation<Dim>>(
        scene, apps::alfven::make_wave<Dim>(n, hfact, modes));
    sim->initialise();
    return sim;
}

template <int Dim>
apps::alfven::WaveErrors after_one_period(int n, physics::AnyKernel kernel) {
    auto sim = wave<Dim>(n, kernel);
    while (sim->time() < 1.0 - 1e-12)
        sim->step(1.0 - sim->time());
    return apps::alfven::l1_errors<Dim>(*sim);
}

TEST(AlfvenWave, SecondOrderConvergenceIn2D) {
    // Quintic kernel, as in Phantom's convergence study: the cubic spline's
    // lattice error at hfact 1.2 floors L1 near 3e-3 (measured).
    const auto coarse = after_one_period<2>(32, physics::QuinticSpline{});
    const auto fine = after_one_period<2>(64, physics::QuinticSpline{});
    const double order_B = std::log2(coarse.l1_B / fine.l1_B);
    const double order_v = std::log2(coarse.l1_v / fine.l1_v);
    std::printf("2D Alfven wave L1(B_perp): n=32 %.3e, n=64 %.3e, order %.2f (v: %.2f)\n",
                coarse.l1_B, fine.l1_B, order_B, order_v);
    EXPECT_GE(order_B, 1.8);
    EXPECT_GE(order_v, 1.8);
}

TEST(AlfvenWave, ThreeDimensionalErrorWithinTwiceThePublishedPhantomValue) {
    // docs/references.md, Phantom 3D quintic at t = 1: L1 = 2.37e-2 at n_x = 32.
    const auto e = after_one_period<3>(32, physics::QuinticSpline{});
    std::printf("3D Alfven wave n=32: L1(B_perp) %.3e (Phantom 2.37e-2)\n", e.l1_B);
    EXPECT_LT(e.l1_B, 2.0 * 2.37e-2);
    EXPECT_GT(e.l1_B, 2.37e-2 / 2.0);
}

TEST(AlfvenWave, TriccoPriceSwitchReadsHkDeltaBOverB) {
    const auto sim = wave<2>(64, physics::CubicSpline{});
    const auto& p = sim->particles();
    double worst = 0, mean = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double expected =
            apps::alfven::expected_tp13_alpha(p.col(Field::smoothing_length)[i]);
        worst = std::max(worst, std::fabs(p.col(Field::alpha_B)[i] / expected - 1.0));
        mean += p.col(Field::alpha_B)[i];
    }
    mean /= static_cast<double>(p.size());
    std::printf("tp13 alpha_B on the wave at n = 64: mean %.4f, worst relative deviation %.3f\n",
                mean, worst);
    EXPECT_LT(worst, 0.10);
}

TEST(AlfvenWave, ModeAmplitudeReadsTheWaveAndOnlyItsOwnWavenumber) {
    // The projection on exp(i k.x) gives the set amplitude at any phase, and
    // nothing of a wave with another wavenumber (the decay rates of
    // bench/dissipation rest on it).
    for (int modes : {1, 2}) {
        const auto sim = wave<2>(32, physics::QuinticSpline{}, modes);
        const auto own = apps::alfven::mode_amplitudes<2>(*sim, modes);
        const auto other = apps::alfven::mode_amplitudes<2>(*sim, 3 - modes);
        EXPECT_NEAR(own.B, apps::alfven::amplitude, 1e-6) << "modes " << modes;
        EXPECT_NEAR(own.v, apps::alfven::amplitude, 1e-12) << "modes " << modes;
        EXPECT_LT(other.B, 1e-6) << "modes " << modes;
        EXPECT_LT(other.v, 1e-12) << "modes " << modes;
    }
}

TEST(AlfvenWave, ExplicitResistivityDampsTheWaveAtEtaKSquaredOverTwo) {
    // Gamma = eta k^2 / 2 for the wave's amplitude (B and v share the loss);
    // quintic kernel: without dissipation the wave keeps its amplitude to 1e-4.
    auto damped = [](double eta) {
        engine::Scene<2> scene;
        scene.box = apps::alfven::box<2>();
        scene.eos = engine::Adiabatic{apps::alfven::gamma};
        scene.viscosity = engine::ViscosityConst{0.0};
        scene.numerics.kernel = physics::QuinticSpline{};
        scene.mhd = engine::MhdConfig{};
        scene.mhd->resistivity = engine::ResistivityConst{0.0};
        if (eta > 0) scene.ohmic_resistivity = engine::ExplicitResistivity{eta};
        engine::Simulation<2> sim(scene, apps::alfven::make_wave<2>(32, 1.0));
        sim.initialise();
        while (sim.time() < 1.0 - 1e-12)
            sim.step(1.0 - sim.time());
        const auto a = apps::alfven::mode_amplitudes<2>(sim);
        return std::sqrt(0.5 * (a.B * a.B + a.v * a.v));
    };
    const double eta = 2e-3, k = 2 * std::numbers::pi;
    const double rate = std::log(damped(0.0) / damped(eta));
    std::printf("explicit eta = %.0e: the wave decays at %.5f over a period (eta k^2 / 2 = %.5f)\n",
                eta, rate, eta * k * k / 2);
    EXPECT_NEAR(rate / (eta * k * k / 2), 1.0, 0.05);
}

} // namespace
