// Physics checks of whole-engine evaluations through the public API only
// (Scene, Simulation, the particle store and the neighbour lists): every
// derived quantity the checks need (the symmetric div B, the decay rate of
// the cleaning field) is recomputed here from the simulation's particle
// state with the pure functions of physics/, not read from engine-internal
// diagnostics.
//
//   1. Borve et al. (2001) tensile correction with div B != 0 and its beta ramp
//      (docs/design.md section 4, "Momentum").
//   2. Damping of the cleaning field psi/c_h at the rate sigma c_h / h
//      (Tricco, Price & Bate 2016; docs/design.md section 4, "Cleaning").
//   3. Cullen & Dehnen (2010) switch in the Gresho-Chan vortex (docs/references.md,
//      "Stability cases"), against a converging flow where it must switch on.
//   4. Energy budget of one force evaluation, sum m (v.a + du/dt) = 0, for
//      pressure, viscosity and conduction (docs/references.md, "Derivative checks").
#include "physics/hydro.hpp"
#include "physics/kernels.hpp"
#include "physics/mhd.hpp"
#include "support/lattice.hpp"
#include "support/reference_sums.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>

namespace {

using engine::Field;
using Kernel = physics::CubicSpline; // NumericsConfig's default kernel
constexpr double gamma_ = 5.0 / 3.0;

engine::MhdConfig ideal_mhd() {
    engine::MhdConfig m;
    m.resistivity = engine::ResistivityConst{0.0};
    m.cleaning = false;
    m.tensile_correction = false;
    return m;
}

// ---------------------------------------------------------------------------
// 1. Borve tensile correction.
//
// docs/design.md section 4: dv_a/dt contains -f(beta_a) B_a (div B)_a^sym / rho_a with
// f = 1 for beta < 2, (10 - beta)/8 for 2 <= beta < 10 and 0 above, beta = 2P/B^2
// (magnetic pressure B^2/2). Two evaluations that differ only in the switch
// must differ by exactly that term, particle by particle.
//
// The lattice is stretched along x (rho varies by +-10 %): on a uniform
// lattice sum_b grad W_ab = 0, so the symmetric and the difference div B
// agree to round-off and the check could not tell them apart.

// The ramp as docs/design.md states it (not physics::borve_weight: that is under test).
double borve_ramp(double beta) {
    return beta < 2.0 ? 1.0 : beta < 10.0 ? (10.0 - beta) / 8.0 : 0.0;
}

constexpr double kwave = 2.0 * std::numbers::pi;
constexpr int slab_n = 128, slab_cross = 8;
// B = (B0 + dB sin kx, By, 0): div B = dB k cos kx, B^2 in [1.06, 1.46].
constexpr double B0 = 1.0, dB = 0.1, By = 0.5;
// x = x0 + s sin(k x0) / k: rho = 1 / (1 + s cos k x0).
constexpr double stretch = 0.1;

std::unique_ptr<engine::Simulation<3>> divb_slab(double P, bool tensile) {
    auto p = testing_support::cubic_lattice(slab_n, 1.0, 1.2, {Field::B}, slab_cross, slab_cross);
    p.set_velocity_components(3);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double& x = p.col(Field::position, 0)[i];
        const double x0 = x;
        x = x0 + stretch * std::sin(kwave * x0) / kwave;
        p.col(Field::B, 0)[i] = B0 + dB * std::sin(kwave * x);
        p.col(Field::B, 1)[i] = By;
        const double rho = 1.0 / (1.0 + stretch * std::cos(kwave * x0));
        p.col(Field::internal_energy)[i] = P / ((gamma_ - 1.0) * rho); // uniform P
    }
    engine::Scene<3> scene;
    scene.box = testing_support::slab_box(slab_n, slab_cross, slab_cross);
    scene.eos = engine::Adiabatic{gamma_};
    scene.viscosity = engine::ViscosityConst{0.0};
    scene.numerics.beta = 0.0;
    auto cfg = ideal_mhd();
    cfg.tensile_correction = tensile;
    scene.mhd = cfg;
    auto sim = std::make_unique<engine::Simulation<3>>(scene, std::move(p));
    sim->initialise();
    return sim;
}

struct TensileCase {
    double P;                // uniform gas pressure
    double beta_lo, beta_hi; // the ramp branch every particle's beta must lie in
};

class TensileCorrection : public ::testing::TestWithParam<TensileCase> {};

TEST_P(TensileCorrection, RemovesFBetaTimesBDivBSymOverRho) {
    const auto tc = GetParam();
    const auto on = divb_slab(tc.P, true);
    const auto off = divb_slab(tc.P, false);
    const auto& a = on->particles();
    const auto& b = off->particles();
    ASSERT_EQ(a.ids(), b.ids());

    double beta_min = 1e300, beta_max = 0, f_min = 1e300, f_max = -1e300;
    double worst = 0, worst_raw_diff = 0, scale = 0, divb_err = 0, sym_vs_diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const auto g = testing_support::reference_div_b<3, Kernel>(*on, i);
        const double div_sym = g.symmetric;
        sym_vs_diff = std::max(sym_vs_diff, std::fabs(g.symmetric - g.difference));
        const double x = a.col(Field::position, 0)[i];
        divb_err = std::max(divb_err, std::fabs(div_sym - dB * kwave * std::cos(kwave * x)));
        double B[3], B2 = 0;
        for (int c = 0; c < 3; ++c)
            B[c] = a.col(Field::B, c)[i], B2 += B[c] * B[c];
        const double beta = 2.0 * a.col(Field::pressure)[i] / B2;
        const double f = borve_ramp(beta);
        beta_min = std::min(beta_min, beta), beta_max = std::max(beta_max, beta);
        f_min = std::min(f_min, f), f_max = std::max(f_max, f);
        const double rho = a.col(Field::density)[i];
        for (int c = 0; c < 3; ++c) {
            const double diff = a.col(Field::acceleration, c)[i] - b.col(Field::acceleration, c)[i];
            const double expected = -f * B[c] * div_sym / rho;
            worst = std::max(worst, std::fabs(diff - expected));
            worst_raw_diff = std::max(worst_raw_diff, std::fabs(diff));
            scale = std::max(scale, std::fabs(B[c] * div_sym / rho));
        }
    }
    std::printf("P = %g: beta in [%.3f, %.3f], f in [%.3f, %.3f], max |B div B_sym/rho| = %.4e, "
                "max |(a_on - a_off) - expected| = %.3e (%.2e relative), max |a_on - a_off| = "
                "%.3e, div B_sym vs d k cos kx: %.2e relative, vs the difference div B %.2e\n",
                tc.P, beta_min, beta_max, f_min, f_max, scale, worst, worst / scale, worst_raw_diff,
                divb_err / (dB * kwave), sym_vs_diff / (dB * kwave));
    // The set-up reaches the branch it is meant to exercise, everywhere.
    EXPECT_GE(beta_min, tc.beta_lo);
    EXPECT_LT(beta_max, tc.beta_hi);
    // div B_sym is the field's divergence only roughly here: where rho varies
    // it carries an error ~ B.grad rho (5 % of dB k on this lattice, against
    // 5e-4 on the uniform one), since it is the operator conjugate to the
    // Maxwell-stress force, not an accurate gradient. Sanity only: 10 %. It
    // must differ from the difference div B, so that using the wrong one fails.
    EXPECT_LT(divb_err, 0.1 * dB * kwave);
    EXPECT_GT(sym_vs_diff, 1e-2 * dB * kwave);
    EXPECT_GT(scale, 0.5 * B0 * dB * kwave); // the term is not negligible
    // Only round-off separates the two evaluations from the term: a_on is
    // a_off minus the term, both O(B dB k), so 1e-12 leaves a factor 1e3.
    EXPECT_LT(worst, 1e-12 * scale);
    if (tc.beta_lo >= 10.0) {
        EXPECT_EQ(worst_raw_diff, 0.0); // f = 0: bitwise no change
    }
}

// beta = 2P/B^2 with B^2 in [1.06, 1.46]: P = 0.5, 3.8, 12.5 put every
// particle in one branch of the ramp (beta ~ 0.8, ~6, ~20).
INSTANTIATE_TEST_SUITE_P(PhysicsChecks, TensileCorrection,
                         ::testing::Values(TensileCase{0.5, 0.0, 2.0}, TensileCase{3.8, 2.0, 10.0},
                                           TensileCase{12.5, 10.0, 1e300}));

// ---------------------------------------------------------------------------
// 2. Cleaning damping.
//
// d(psi/c_h)/dt = -c_h div B - (psi/c_h)/tau - 1/2 (psi/c_h) div v with
// tau = h/(sigma c_h), c_h = f sqrt(c_s^2 + v_A^2) (docs/design.md section 4). With
// uniform rho, P, B and v = 0, div B = div v = 0 and psi/c_h decays as
// exp(-sigma c_h t / h). The leapfrog (kick, drift with the last rate, rate
// at the predicted value, kick) is second order: with x = sigma c_h dt / h =
// 0.01 and 150 steps (x t / dt = 1.5) its error is ~ x^2 (kt) / 2 ~ 1e-4, so
// the 1e-3 bound on exp(-kt) leaves room while a rate off by 0.1 % (kt error
// 1.5e-3) fails. The same recursion run here with the rate sigma c_h / h of
// each step's state (h creeps by ~1e-10 as the density solve settles) must
// then match the engine to 1e-10, which pins the rate far more tightly.
struct CleaningCase {
    double sigma, clean_factor;
};

class CleaningDamping : public ::testing::TestWithParam<CleaningCase> {};

TEST_P(CleaningDamping, PsiDecaysAtSigmaChOverH) {
    const auto cc = GetParam();
    constexpr int n = 8; // the state is uniform: size does not matter, h = 0.15
    constexpr double psi0 = 1e-3, Bx = 0.6, Byy = 0.3;
    auto p = testing_support::cubic_lattice(n, 1.0, 1.2, {Field::B, Field::psi_ch});
    p.set_velocity_components(3);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.col(Field::B, 0)[i] = Bx;
        p.col(Field::B, 1)[i] = Byy;
        p.col(Field::psi_ch)[i] = psi0;
        p.col(Field::internal_energy)[i] = 1.5; // P = 1
    }
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{gamma_};
    scene.viscosity = engine::ViscosityConst{0.0};
    scene.numerics.beta = 0.0;
    auto cfg = ideal_mhd();
    cfg.cleaning = true;
    cfg.sigma = cc.sigma;
    cfg.clean_factor = cc.clean_factor;
    scene.mhd = cfg;
    engine::Simulation<3> sim(scene, std::move(p));
    sim.initialise();
    const auto& q = sim.particles();

    // The initial psi survives initialise() (dt = 0 there).
    for (std::size_t i = 0; i < q.size(); ++i)
        ASSERT_EQ(q.col(Field::psi_ch)[i], psi0) << "initialise() changed the initial psi/c_h";

    // The damping rate from the particle state, and its uniformity.
    auto rate = [&](std::size_t i) {
        double B2 = 0;
        for (int c = 0; c < 3; ++c)
            B2 += q.col(Field::B, c)[i] * q.col(Field::B, c)[i];
        const double cs = q.col(Field::sound_speed)[i], rho = q.col(Field::density)[i];
        const double ch = cc.clean_factor * std::sqrt(cs * cs + B2 / rho);
        return cc.sigma * ch / q.col(Field::smoothing_length)[i];
    };
    const double k = rate(0);
    for (std::size_t i = 0; i < q.size(); ++i)
        ASSERT_NEAR(rate(i), k, 1e-10 * k);

    const double dt_max = 0.01 / k;
    double worst = 0, worst_discrete = 0, drift = 0;
    double psi = psi0, rate_psi = -k * psi0; // the leapfrog's own recursion
    int steps = 0;
    while (k * sim.time() < 1.5) {
        const double dt = sim.step(dt_max);
        ASSERT_EQ(dt, dt_max); // the Courant condition (0.3 h / c_h) is not binding
        ++steps;
        const double half = psi + 0.5 * dt * rate_psi, pred = half + 0.5 * dt * rate_psi;
        const double kn = rate(0); // this step's force evaluation: h may move by round-off
        drift = std::max(drift, std::fabs(kn / k - 1.0));
        rate_psi = -kn * pred;
        psi = half + 0.5 * dt * rate_psi;
        const double exact = psi0 * std::exp(-k * sim.time());
        for (std::size_t i = 0; i < q.size(); ++i) {
            worst = std::max(worst, std::fabs(q.col(Field::psi_ch)[i] / exact - 1.0));
            worst_discrete =
                std::max(worst_discrete, std::fabs(q.col(Field::psi_ch)[i] / psi - 1.0));
        }
    }
    // The state stayed uniform and at rest, so the rate did not change.
    EXPECT_LT(drift, 1e-8);
    std::printf("sigma = %g, f = %g: rate sigma c_h/h = %.5f, %d steps to t = %.4f, psi/c_h = "
                "%.6e vs exact %.6e: worst relative error %.2e (vs the leapfrog recursion "
                "%.1e; the rate drifted by %.1e)\n",
                cc.sigma, cc.clean_factor, k, steps, sim.time(), q.col(Field::psi_ch)[0],
                psi0 * std::exp(-k * sim.time()), worst, worst_discrete, drift);
    EXPECT_LT(worst, 1e-3);
    EXPECT_LT(worst_discrete, 1e-10);
}

// sigma 0.3 and 1 (2D and 3D optimal values, docs/references.md) with f = 1, and
// f = 2 to check that c_h, not the sound speed, sets the rate.
INSTANTIATE_TEST_SUITE_P(PhysicsChecks, CleaningDamping,
                         ::testing::Values(CleaningCase{0.3, 1.0}, CleaningCase{1.0, 1.0},
                                           CleaningCase{1.0, 2.0}));

// ---------------------------------------------------------------------------
// 3. Cullen & Dehnen's switch in the Gresho-Chan vortex.
//
// The vortex is stationary: div v = 0 and d(div v)/dt = div a - tr(grad v grad v)
// = 0 (in the core div a = -2 omega^2 = tr(grad v grad v), omega = 5), so
// alpha_loc = alpha_max H^2 A / (c_s^2 + H^2 A), A = xi max(-d(div v)/dt, 0),
// is driven by discretisation noise only, and the shear limiter xi damps the
// noise further where the ring's shear S:S dominates (div v)^2. Even noise as
// large as the terms themselves, |d(div v)/dt| ~ 2 * 2 omega^2 = 100, with
// xi = 1 gives alpha_loc <= H^2 100 / c_s^2 = 0.0375^2 * 100 / 8.3 = 0.017
// (H = 2h, h = 1.2/64, c_s^2 = gamma P >= 8.3): a mean alpha above 0.05 in the
// vortex means the switch reacts to something CD10's rule does not (an alpha
// that starts at alpha_max or fails to decay, a |div v| source, a wrong v_sig).
// The converging flow below shows that the same measurement does exceed 0.05
// when the rule asks for viscosity. Measured (64^2, 60 steps, t ~ 0.1): mean
// alpha 1.6e-3. Recomputing alpha_loc from that state with physics/ gives a
// mean 5e-4 with the limiter and 1.2e-3 with xi = 1: at this Mach number
// (~0.3) alpha is small mostly because H^2 A << c_s^2, the limiter adds a
// factor ~2, so this bounds the switch in the vortex rather than isolating xi.

constexpr int vortex_n = 64;

double gresho_vphi(double r) {
    return r < 0.2 ? 5.0 * r : r < 0.4 ? 2.0 - 5.0 * r : 0.0;
}
double gresho_pressure(double r) {
    if (r < 0.2) return 5.0 + 12.5 * r * r;
    if (r < 0.4) return 9.0 + 12.5 * r * r - 20.0 * r + 4.0 * std::log(5.0 * r);
    return 3.0 + 4.0 * std::log(2.0);
}

// n x n square lattice in the periodic unit box, rho = 1; v(x, y) and P(x, y)
// relative to the centre (0.5, 0.5).
template <class V, class P>
engine::Particles<2> square_lattice(int n, V velocity, P pressure) {
    engine::Particles<2> p(static_cast<std::size_t>(n) * n,
                           {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                            Field::internal_energy});
    const double dx = 1.0 / n;
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b, ++i) {
            const double x = (a + 0.5) * dx, y = (b + 0.5) * dx;
            p.col(Field::position, 0)[i] = x;
            p.col(Field::position, 1)[i] = y;
            const auto v = velocity(x - 0.5, y - 0.5);
            p.col(Field::velocity, 0)[i] = v[0];
            p.col(Field::velocity, 1)[i] = v[1];
            p.col(Field::mass)[i] = dx * dx;
            p.col(Field::smoothing_length)[i] = 1.2 * dx;
            p.col(Field::internal_energy)[i] = pressure(x - 0.5, y - 0.5) / (gamma_ - 1.0);
        }
    return p;
}

struct AlphaStats {
    double mean = 0, max = 0;
    std::size_t count = 0;
};

// alpha over the particles now within r < 0.4 of the box centre.
AlphaStats alpha_in_vortex(const engine::Simulation<2>& sim) {
    const auto& p = sim.particles();
    AlphaStats s;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.col(Field::position, 0)[i] - 0.5, y = p.col(Field::position, 1)[i] - 0.5;
        if (x * x + y * y >= 0.16) continue;
        const double a = p.col(Field::alpha_visc)[i];
        s.mean += a, s.max = std::max(s.max, a), ++s.count;
    }
    s.mean /= double(s.count);
    return s;
}

engine::Scene<2> cd10_scene() {
    engine::Scene<2> scene;
    scene.box = {{0, 0}, {1, 1}, {true, true}};
    scene.eos = engine::Adiabatic{gamma_};
    scene.viscosity = engine::ViscosityCD10{{0.0, 1.0, 0.1}};
    return scene;
}

constexpr int vortex_steps = 60;

TEST(PhysicsChecks, CullenDehnenStaysOffInTheGreshoVortex) {
    auto p = square_lattice(
        vortex_n,
        [](double x, double y) {
            const double r = std::hypot(x, y);
            const double v = r > 0 ? gresho_vphi(r) / r : 0.0;
            return std::array<double, 2>{-v * y, v * x};
        },
        [](double x, double y) { return gresho_pressure(std::hypot(x, y)); });
    engine::Simulation<2> sim(cd10_scene(), std::move(p));
    sim.initialise();
    AlphaStats worst;
    for (int s = 0; s < vortex_steps; ++s) {
        sim.step(1.0);
        const auto a = alpha_in_vortex(sim);
        if (a.mean > worst.mean) worst.mean = a.mean;
        worst.max = std::max(worst.max, a.max);
    }
    const auto last = alpha_in_vortex(sim);
    // |div v| noise the limiter has to see through (its own corrected estimate).
    const double* div_c = sim.particles().col(Field::div_v_corrected);
    double divv = 0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
        divv = std::max(divv, std::fabs(div_c[i]));
    std::printf("Gresho %d^2, %d steps to t = %.4f: mean alpha (r < 0.4) %.3e at the end, "
                "largest mean %.3e, largest alpha %.3e; max |div v| %.3f (vorticity 10)\n",
                vortex_n, vortex_steps, sim.time(), last.mean, worst.mean, worst.max, divv);
    EXPECT_GT(divv, 0.0);
    EXPECT_LT(worst.mean, 0.05);
}

// The same lattice, measurement and steps, in a converging flow: the switch
// must rise above the vortex bound, or the vortex check proves nothing. Near
// the centre v = -C (x, y): div v = -2C, R = -1, S = 0, so xi = 1 and, with
// a = 0 at the start, d(div v)/dt = -tr(grad v grad v) = -2C^2; a cold gas
// (c_s^2 = gamma P0 = 0.0167) gives alpha_loc = H^2 2C^2 / (c_s^2 + H^2 2C^2)
// = 0.4 there for C = 2, and alpha = 0 where the flow diverges (|x| or |y|
// beyond 1/4), so the mean over r < 0.4 should be 0.1-0.2 (measured 0.20).
TEST(PhysicsChecks, CullenDehnenSwitchesOnInAConvergingFlow) {
    constexpr double C = 2.0, P0 = 0.01;
    const double k = 2.0 * std::numbers::pi;
    auto p = square_lattice(
        vortex_n,
        [&](double x, double y) {
            // v ~ -C (x, y) near the centre, smooth and periodic.
            return std::array<double, 2>{-C * std::sin(k * x) / k, -C * std::sin(k * y) / k};
        },
        [&](double, double) { return P0; });
    engine::Simulation<2> sim(cd10_scene(), std::move(p));
    sim.initialise();
    AlphaStats first = alpha_in_vortex(sim), worst;
    for (int s = 0; s < vortex_steps; ++s) {
        sim.step(1.0);
        const auto a = alpha_in_vortex(sim);
        worst.mean = std::max(worst.mean, a.mean);
    }
    std::printf("converging flow: mean alpha (r < 0.4) %.3f after initialise, largest %.3f over "
                "%d steps to t = %.4f\n",
                first.mean, worst.mean, vortex_steps, sim.time());
    EXPECT_GT(first.mean, 0.05);
    EXPECT_GT(worst.mean, 0.05);
}

// ---------------------------------------------------------------------------
// 4. Energy budget of one force evaluation.
//
// With the pair-symmetric forms of docs/design.md section 4, the pressure terms of
// dv/dt and du/dt cancel in sum_a m_a (v_a.a_a + du_a/dt) pair by pair (each
// side with its own h, Omega), and so does the viscous pair force against its
// heating; conduction is antisymmetric in (u_a - u_b), so sum m du/dt_cond = 0.
// What is left is round-off: docs/references.md gives ~1e-12 (Phantom's test).
// The forces are evaluated at velocity_pred, which equals velocity here.

// A stirred 16^3 lattice with jittered positions and masses +-30 % (so h,
// Omega and rho vary and m_a, m_b differ: an equal-mass shortcut would show).
engine::Particles<3> stirred_lattice(bool random_u) {
    constexpr int n = 16;
    auto p = testing_support::cubic_lattice(n, 1.0, 1.2);
    testing_support::perturb_velocities(p, 0.3, 42);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> jitter(-0.15 / n, 0.15 / n), unit(-1.0, 1.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (int d = 0; d < 3; ++d)
            p.col(Field::position, d)[i] += jitter(rng);
        p.col(Field::mass)[i] *= 1.0 + 0.3 * unit(rng);
        const double u = 1.0 + 0.5 * unit(rng);
        if (random_u) p.col(Field::internal_energy)[i] = u;
    }
    return p;
}

std::unique_ptr<engine::Simulation<3>> stirred_run(double alpha, double beta, bool conduction,
                                                   bool random_u) {
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{gamma_};
    scene.viscosity = engine::ViscosityConst{alpha};
    scene.numerics.beta = beta;
    if (conduction) scene.conductivity = engine::ConductivityConst{1.0};
    auto sim = std::make_unique<engine::Simulation<3>>(scene, stirred_lattice(random_u));
    sim->initialise();
    return sim;
}

struct EnergyBudget {
    double sum = 0;     // sum m (v.a + du/dt)
    double scale = 0;   // sum m |v.a|
    double heating = 0; // sum m |du/dt|
};

EnergyBudget energy_budget(const engine::Simulation<3>& sim) {
    const auto& p = sim.particles();
    EnergyBudget e;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double m = p.col(Field::mass)[i];
        double va = 0;
        for (int d = 0; d < 3; ++d)
            va += p.col(Field::velocity_pred, d)[i] * p.col(Field::acceleration, d)[i];
        const double dudt = p.col(Field::dudt)[i];
        e.sum += m * (va + dudt);
        e.scale += m * std::fabs(va);
        e.heating += m * std::fabs(dudt);
    }
    return e;
}

TEST(PhysicsChecks, ForceEvaluationConservesEnergy) {
    struct Case {
        const char* name;
        double alpha, beta;
        bool conduction, random_u;
    };
    for (const Case c : {Case{"pressure + viscosity (alpha 1, beta 2)", 1.0, 2.0, false, false},
                         Case{"pressure alone", 0.0, 0.0, false, false},
                         Case{"pressure + viscosity + conduction", 1.0, 2.0, true, true}}) {
        const auto sim = stirred_run(c.alpha, c.beta, c.conduction, c.random_u);
        const auto& p = sim->particles();
        for (int d = 0; d < 3; ++d)
            for (std::size_t i = 0; i < p.size(); ++i)
                ASSERT_EQ(p.col(Field::velocity_pred, d)[i], p.col(Field::velocity, d)[i]);
        const auto e = energy_budget(*sim);
        std::printf("%s: sum m (v.a + du/dt) = %.3e, sum m |v.a| = %.4e, sum m |du/dt| = %.4e, "
                    "relative %.2e\n",
                    c.name, e.sum, e.scale, e.heating, std::fabs(e.sum) / e.scale);
        EXPECT_GT(e.scale, 0.0);
        EXPECT_GT(e.heating, 0.0);
        EXPECT_LT(std::fabs(e.sum), 1e-12 * e.scale) << c.name;
    }
}

TEST(PhysicsChecks, ConductionOnlyRedistributesInternalEnergy) {
    // The same state with and without conduction: accelerations identical,
    // the difference in du/dt is the conductive term and sums to zero.
    const auto on = stirred_run(1.0, 2.0, true, true);
    const auto off = stirred_run(1.0, 2.0, false, true);
    const auto& a = on->particles();
    const auto& b = off->particles();
    ASSERT_EQ(a.ids(), b.ids());
    double sum = 0, scale = 0, worst_acc = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double m = a.col(Field::mass)[i];
        const double du = a.col(Field::dudt)[i] - b.col(Field::dudt)[i];
        sum += m * du;
        scale += m * std::fabs(du);
        for (int d = 0; d < 3; ++d)
            worst_acc = std::max(worst_acc, std::fabs(a.col(Field::acceleration, d)[i] -
                                                      b.col(Field::acceleration, d)[i]));
    }
    std::printf("conduction: sum m du/dt_cond = %.3e, sum m |du/dt_cond| = %.4e, relative %.2e; "
                "max |a_on - a_off| = %.1e\n",
                sum, scale, std::fabs(sum) / scale, worst_acc);
    EXPECT_GT(scale, 0.0);
    EXPECT_EQ(worst_acc, 0.0);
    EXPECT_LT(std::fabs(sum), 1e-12 * scale);
}

} // namespace
