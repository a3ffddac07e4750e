// The per-particle switch rules (physics/switches.hpp, physics/mhd.hpp) checked
// against independent values: the analytic solution of the switch ODEs, and
// numbers worked out by hand in the comments (docs/design.md section 4, switch table).
//
// Every evolved switch has the form dalpha/dt = S - (alpha - alpha_floor)/tau. With
// S and tau constant the exact solution is
//   alpha(t) = alpha_eq + (alpha_0 - alpha_eq) exp(-t/tau),  alpha_eq = alpha_floor + S tau.
// A backward-Euler step gives alpha_n - alpha_eq = (alpha_0 - alpha_eq) (1 + dt/tau)^-n, so
// with x = dt/tau and t/tau <= 4 the error is at most |alpha_0 - alpha_eq| x / 2 (from
// x - x^2/2 <= ln(1 + x) <= x), it lags the exact curve (|alpha_n - alpha_eq| >= exact), and it
// is first order in dt.
#include "physics/mhd.hpp"
#include "physics/switches.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace {

using physics::SwitchLimits;

// alpha_eq + (alpha_0 - alpha_eq) exp(-t/tau): the exact solution quoted above.
double relax_exact(double alpha0, double alpha_eq, double t, double tau) {
    return alpha_eq + (alpha0 - alpha_eq) * std::exp(-t / tau);
}

// One call of a switch rule: alpha_new = step(alpha_old, dt).
using Step = std::function<double(double, double)>;

double advance(const Step& step, double alpha0, double dt, int n) {
    double a = alpha0;
    for (int i = 0; i < n; ++i)
        a = step(a, dt);
    return a;
}

// Calls `step` n times with dt = tau / steps_per_tau from alpha0 and compares every
// value with the exact curve: within the backward-Euler bound |alpha_0 - alpha_eq| dt /
// (2 tau), and lagging it (never closer to alpha_eq than the exact solution).
void expect_backward_euler_curve(const Step& step, double alpha0, double alpha_eq, double tau,
                                 int steps_per_tau, int n_tau) {
    const double dt = tau / steps_per_tau;
    const double bound = 0.5 * std::fabs(alpha0 - alpha_eq) * dt / tau;
    double a = alpha0;
    double worst = 0;
    for (int i = 1; i <= steps_per_tau * n_tau; ++i) {
        a = step(a, dt);
        const double exact = relax_exact(alpha0, alpha_eq, i * dt, tau);
        worst = std::fmax(worst, std::fabs(a - exact));
        ASSERT_LE(std::fabs(a - exact), bound) << "t/tau = " << i * dt / tau;
        ASSERT_GE(std::fabs(a - alpha_eq), std::fabs(exact - alpha_eq) - 1e-15)
            << "backward Euler lags the exact curve; t/tau = " << i * dt / tau;
    }
    // The curve has been followed, not just bounded: the error is a real O(dt) one.
    EXPECT_GT(worst, 0.1 * bound);
    // After n_tau decay times the value has moved by 1 - e^-n_tau of the way.
    EXPECT_NEAR(a, relax_exact(alpha0, alpha_eq, n_tau * tau, tau), bound);
}

// Observed orders log2(e(dt) / e(dt/2)) at the fixed time T = 2 tau for dt = tau/10 ... tau/80.
void expect_first_order(const Step& step, double alpha0, double alpha_eq, double tau) {
    const double T = 2.0 * tau;
    const double exact = relax_exact(alpha0, alpha_eq, T, tau);
    std::vector<double> err;
    for (int n = 20; n <= 160; n *= 2)
        err.push_back(std::fabs(advance(step, alpha0, T / n, n) - exact));
    for (std::size_t j = 0; j + 1 < err.size(); ++j) {
        ASSERT_GT(err[j + 1], 0.0);
        const double order = std::log2(err[j] / err[j + 1]);
        EXPECT_GE(order, 0.8) << "dt = tau/" << (10 << j);
        EXPECT_LE(order, 1.2) << "dt = tau/" << (10 << j);
    }
}

// Exponential relaxation: exact to round-off for any dt, compared at every step.
void expect_exact_relaxation(const Step& step, double alpha0, double floor, double tau) {
    for (double dt_over_tau : {0.01, 0.1, 0.37, 1.0, 2.5}) {
        const double dt = dt_over_tau * tau;
        const int n = static_cast<int>(std::ceil(6.0 / dt_over_tau));
        double a = alpha0;
        for (int i = 1; i <= n; ++i) {
            a = step(a, dt);
            ASSERT_NEAR(a, relax_exact(alpha0, floor, i * dt, tau), 1e-13)
                << "dt/tau = " << dt_over_tau << ", step " << i;
        }
    }
}

// ---------------------------------------------------------------------------
// Morris & Monaghan (1997), J. Comput. Phys. 136, 41: dalpha/dt = max(-div v, 0) - (alpha -
// alpha_min)/tau, tau = h / (sigma v_sig). Here h = 0.1, v_sig = 2, sigma = 0.1: tau = 0.1 / 0.2 =
// 0.5. div v = -1 gives S = 1 and alpha_eq = 0.1 + 1 * 0.5 = 0.6.
constexpr SwitchLimits kMM{0.1, 1.0, 0.1};
constexpr double kMMh = 0.1, kMMvsig = 2.0, kMMtau = 0.5;

Step mm97(double div_v, SwitchLimits lim = kMM) {
    return
        [=](double a, double dt) { return physics::mm97_alpha(a, dt, kMMh, div_v, kMMvsig, lim); };
}

TEST(MorrisMonaghan97, RiseFromAlphaMinFollowsTheAnalyticCurve) {
    expect_backward_euler_curve(mm97(-1.0), 0.1, 0.6, kMMtau, 1000, 4);
}

TEST(MorrisMonaghan97, DecayWithoutCompressionFollowsTheAnalyticCurve) {
    // Expansion (div v = +0.5) switches the source off: decay from 0.9 to alpha_min = 0.1.
    expect_backward_euler_curve(mm97(+0.5), 0.9, 0.1, kMMtau, 1000, 4);
    expect_backward_euler_curve(mm97(0.0), 0.9, 0.1, kMMtau, 1000, 4);
}

TEST(MorrisMonaghan97, FirstOrderInDt) {
    expect_first_order(mm97(-1.0), 0.1, 0.6, kMMtau);
    expect_first_order(mm97(+0.5), 0.9, 0.1, kMMtau);
}

TEST(MorrisMonaghan97, ReachesTheSteadyStateExactly) {
    // 4000 steps of tau/10 (t = 400 tau): (1.1)^-4000 underflows, alpha = alpha_eq to round-off.
    // (The rounded map's fixed point sits a few ulp / (dt/tau) away: 1e-14.)
    EXPECT_NEAR(advance(mm97(-1.0), 0.1, 0.05, 4000), 0.6, 1e-14);
    EXPECT_NEAR(advance(mm97(+0.5), 0.9, 0.05, 4000), 0.1, 1e-14);
    // alpha_eq is a fixed point of one step of any length.
    EXPECT_NEAR(physics::mm97_alpha(0.6, 0.01, kMMh, -1.0, kMMvsig, kMM), 0.6, 1e-15);
    EXPECT_NEAR(physics::mm97_alpha(0.6, 7.0, kMMh, -1.0, kMMvsig, kMM), 0.6, 1e-15);
    // One huge step lands on alpha_eq without overshoot: (0.1 + 1e6 (1 + 2 * 0.1)) / (1 + 2e6).
    EXPECT_NEAR(physics::mm97_alpha(0.1, 1e6, kMMh, -1.0, kMMvsig, kMM), 0.6, 1e-6);
    EXPECT_NEAR(physics::mm97_alpha(0.9, 1e6, kMMh, 0.0, kMMvsig, kMM), 0.1, 1e-6);
}

TEST(MorrisMonaghan97, ClippedToLimits) {
    // div v = -10: alpha_eq = 0.1 + 10 * 0.5 = 5.1 > alpha_max; the value stops at 1 exactly.
    const Step strong = mm97(-10.0);
    double a = 0.1;
    for (int i = 0; i < 2000; ++i) {
        a = strong(a, 0.005);
        ASSERT_LE(a, 1.0);
    }
    EXPECT_EQ(a, 1.0);
    EXPECT_EQ(physics::mm97_alpha(0.1, 10.0, kMMh, -10.0, kMMvsig, kMM), 1.0);
    // Below alpha_min (an old value from a run with a lower floor): one short step
    // gives (0 + 1e-3 * 2 * 0.1) / (1 + 2e-3) < 0.1, clipped up to 0.1.
    EXPECT_EQ(physics::mm97_alpha(0.0, 1e-3, kMMh, 0.0, kMMvsig, kMM), 0.1);
    EXPECT_EQ(physics::mm97_alpha(1.7, 1e-3, kMMh, 0.0, kMMvsig, kMM), 1.0);
}

// ---------------------------------------------------------------------------
// Price & Monaghan (2005), MNRAS 364, 384 (eq. 35; docs/design.md switch table):
// dalpha_B/dt = max(|div B|, |curl B|)/sqrt(rho) - alpha_B/tau, tau = h / (0.1 v_sig).
// Here h = 0.2, v_sig = 1: tau = 2, so alpha_eq = 2 S.
constexpr double kPMh = 0.2, kPMvsig = 1.0, kPMtau = 2.0;

Step pm05(double rho, double div_b, double curl_b, double amin = 0.0, double amax = 1.0) {
    return [=](double a, double dt) {
        return physics::pm05_alpha_b(a, dt, kPMh, rho, physics::pm05_source(div_b, curl_b), kPMvsig,
                                     amin, amax);
    };
}

TEST(PriceMonaghan05, RiseFollowsTheAnalyticCurve) {
    // |div B| = 0.3 (given negative: only its size counts), |curl B| = 0.4, rho = 1:
    // S = 0.4, alpha_eq = 0.8.
    expect_backward_euler_curve(pm05(1.0, -0.3, 0.4), 0.0, 0.8, kPMtau, 1000, 4);
}

TEST(PriceMonaghan05, DecayWithoutSourceFollowsTheAnalyticCurve) {
    // No alpha_min term in the ODE: decay to 0.
    expect_backward_euler_curve(pm05(1.0, 0.0, 0.0), 0.9, 0.0, kPMtau, 1000, 4);
}

TEST(PriceMonaghan05, FirstOrderInDt) {
    expect_first_order(pm05(1.0, -0.3, 0.4), 0.0, 0.8, kPMtau);
    expect_first_order(pm05(1.0, 0.0, 0.0), 0.9, 0.0, kPMtau);
}

TEST(PriceMonaghan05, SourceIsTheLargerOfDivAndCurlOverSqrtRho) {
    // The steady state is S tau = 2 S; reached after 4000 steps of tau/10.
    auto steady = [](double rho, double div_b, double curl_b) {
        return advance(pm05(rho, div_b, curl_b), 0.0, 0.2, 4000);
    };
    EXPECT_NEAR(steady(1.0, 0.3, 0.4), 0.8, 1e-14);  // curl larger: S = 0.4
    EXPECT_NEAR(steady(1.0, 0.4, 0.3), 0.8, 1e-14);  // div larger: S = 0.4
    EXPECT_NEAR(steady(1.0, -0.4, 0.3), 0.8, 1e-14); // |div B|
    EXPECT_NEAR(steady(1.0, 0.0, 0.1), 0.2, 1e-14);  // curl alone: S = 0.1
    EXPECT_NEAR(steady(4.0, 0.3, 0.4), 0.4, 1e-14);  // rho = 4 halves S: 0.4 / 2 = 0.2
    EXPECT_NEAR(steady(16.0, 0.3, 0.4), 0.2, 1e-14); // rho = 16 quarters it
    EXPECT_NEAR(steady(0.25, 0.1, 0.2), 0.8, 1e-14); // rho = 1/4 doubles it: 0.2 * 2 = 0.4
    EXPECT_NEAR(steady(4.0, -0.5, 0.4), 0.5, 1e-14); // |div B| = 0.5 > 0.4, / 2 = 0.25
}

TEST(PriceMonaghan05, ClippedToLimits) {
    // S = 2 (alpha_eq = 4) saturates at alpha_max = 1 exactly.
    EXPECT_EQ(advance(pm05(1.0, 0.0, 2.0), 0.0, 0.2, 200), 1.0);
    EXPECT_EQ(advance(pm05(1.0, 0.0, 2.0, 0.0, 0.5), 0.0, 0.2, 200), 0.5);
    // The ODE decays towards 0, so a positive alpha_min is a hard floor.
    EXPECT_EQ(advance(pm05(1.0, 0.0, 0.0, 0.05, 1.0), 0.9, 0.2, 400), 0.05);
    // S tau = 0.02 below alpha_min = 0.05: clipped.
    EXPECT_EQ(advance(pm05(1.0, 0.0, 0.01, 0.05, 1.0), 0.9, 0.2, 400), 0.05);
}

// ---------------------------------------------------------------------------
// Price (2008), JCP 227, 10040: dalpha_u/dt = h |lap u| / sqrt(u) - (alpha_u - alpha_min)/tau,
// tau = h / (sigma v_sig). h = 0.1, v_sig = 1, sigma = 0.1: tau = 1.
// lap u = -10, u = 4: S = 0.1 * 10 / 2 = 0.5; alpha_min = 0.05: alpha_eq = 0.55.
constexpr SwitchLimits kP08{0.05, 1.0, 0.1};
constexpr double kP08h = 0.1, kP08vsig = 1.0, kP08tau = 1.0;

Step price08(double lap_u, double u, SwitchLimits lim = kP08) {
    return [=](double a, double dt) {
        return physics::price08_alpha_u(a, dt, kP08h, lap_u, u, kP08vsig, lim);
    };
}

TEST(Price08, RiseFollowsTheAnalyticCurve) {
    expect_backward_euler_curve(price08(-10.0, 4.0), 0.05, 0.55, kP08tau, 1000, 4);
    expect_backward_euler_curve(price08(+10.0, 4.0), 0.05, 0.55, kP08tau, 1000, 4);
}

TEST(Price08, DecayWithoutSourceFollowsTheAnalyticCurve) {
    expect_backward_euler_curve(price08(0.0, 4.0), 0.9, 0.05, kP08tau, 1000, 4);
    // u = 0 has no sqrt(u) to divide by: no source.
    expect_backward_euler_curve(price08(-10.0, 0.0), 0.9, 0.05, kP08tau, 1000, 4);
}

TEST(Price08, FirstOrderInDt) {
    expect_first_order(price08(-10.0, 4.0), 0.05, 0.55, kP08tau);
    expect_first_order(price08(0.0, 4.0), 0.9, 0.05, kP08tau);
}

TEST(Price08, ReachesTheSteadyStateExactly) {
    EXPECT_NEAR(advance(price08(-10.0, 4.0), 0.05, 0.1, 4000), 0.55, 1e-14);
    // u = 16: S = 0.1 * 10 / 4 = 0.25, alpha_eq = 0.3.
    EXPECT_NEAR(advance(price08(-10.0, 16.0), 0.05, 0.1, 4000), 0.3, 1e-14);
    // lap u = -2, u = 0.01: S = 0.1 * 2 / 0.1 = 2 -> alpha_eq 2.05 is clipped to 1.
    EXPECT_EQ(advance(price08(-2.0, 0.01), 0.05, 0.1, 4000), 1.0);
    EXPECT_NEAR(physics::price08_alpha_u(0.55, 3.0, kP08h, -10.0, 4.0, kP08vsig, kP08), 0.55,
                1e-15);
}

TEST(Price08, ClippedToLimits) {
    EXPECT_EQ(physics::price08_alpha_u(0.0, 1e-3, kP08h, 0.0, 4.0, kP08vsig, kP08), 0.05);
    EXPECT_EQ(physics::price08_alpha_u(1.5, 1e-3, kP08h, 0.0, 4.0, kP08vsig, kP08), 1.0);
}

// ---------------------------------------------------------------------------
// The gradient form (docs/design.md switch table, "this seed"): alpha = -h div v / v_sig where that
// is larger, else dalpha/dt = -(alpha - alpha_min)/tau, integrated exactly (exponential).
// h = 0.1, v_sig = 1, sigma = 0.1: tau = 1.
constexpr SwitchLimits kGrad{0.1, 1.0, 0.1};
constexpr double kGh = 0.1, kGvsig = 1.0, kGtau = 1.0;

Step gradient(double div_v) {
    return [=](double a, double dt) {
        return physics::gradient_alpha(a, dt, kGh, div_v, kGvsig, kGrad);
    };
}

TEST(GradientAlpha, DecayIsExactForAnyDt) {
    // Expansion (div v = +1): the local value -0.1 never wins; alpha = 0.1 + 0.8 e^-t.
    expect_exact_relaxation(gradient(+1.0), 0.9, 0.1, kGtau);
    expect_exact_relaxation(gradient(0.0), 0.9, 0.1, kGtau);
}

TEST(GradientAlpha, RisesInstantlyAndHoldsTheLocalValue) {
    // div v = -3: alpha_loc = 0.1 * 3 / 1 = 0.3.
    EXPECT_NEAR(physics::gradient_alpha(0.1, 0.01, kGh, -3.0, kGvsig, kGrad), 0.3, 1e-15);
    // From 0.9 with dt = 0.25: alpha = max(0.3, 0.1 + 0.8 e^-t); the decay crosses 0.3 at
    // t = ln 4 = 1.386, so steps 1-5 decay and from step 6 the value holds at 0.3.
    double a = 0.9;
    for (int i = 1; i <= 40; ++i) {
        a = gradient(-3.0)(a, 0.25);
        ASSERT_NEAR(a, std::fmax(0.3, 0.1 + 0.8 * std::exp(-0.25 * i)), 1e-14) << "step " << i;
    }
    EXPECT_NEAR(a, 0.3, 1e-15);
}

TEST(GradientAlpha, SteadyStateAndClipping) {
    EXPECT_NEAR(advance(gradient(+1.0), 0.9, 0.5, 100), 0.1, 1e-15); // 0.8 e^-50 ~ 2e-22
    EXPECT_EQ(physics::gradient_alpha(0.5, 0.01, kGh, -20.0, kGvsig, kGrad), 1.0); // local 2
    EXPECT_EQ(physics::gradient_alpha(1.5, 1e-3, kGh, 1.0, kGvsig, kGrad), 1.0);
    EXPECT_EQ(physics::gradient_alpha(0.0, 1e-3, kGh, 1.0, kGvsig, kGrad), 0.1);
}

// ---------------------------------------------------------------------------
// Cullen & Dehnen (2010), MNRAS 408, 669, eq. 13-18.
//
// Limiter xi = |2 (1-R)^4 div v|^2 / (|2 (1-R)^4 div v|^2 + S:S), worked by hand:
//   div v = -2, R = -1: (1-R)^4 = 16, 2 * 16 * (-2) = -64, squared 4096; S:S = 0 -> 1;
//                       S:S = 4096 -> 1/2.
//   div v = -2, R = 0:  2 * 1 * (-2) = -4, squared 16; S:S = 16 -> 1/2; S:S = 48 -> 1/4.
//   div v = -2, R = 1/2: (1/2)^4 = 1/16, 2 / 16 * (-2) = -1/4, squared 1/16;
//                       S:S = 3/16 -> (1/16)/(4/16) = 1/4.
//   div v = +1, R = 0:  4 / (4 + 12) = 1/4 (the limiter does not look at the sign).
//   R = 1 or div v = 0: 0.
TEST(CullenDehnen10, LimiterHandValues) {
    EXPECT_DOUBLE_EQ(physics::cd10_limiter(-2.0, -1.0, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(physics::cd10_limiter(-2.0, -1.0, 4096.0), 0.5);
    EXPECT_DOUBLE_EQ(physics::cd10_limiter(-2.0, 0.0, 16.0), 0.5);
    EXPECT_DOUBLE_EQ(physics::cd10_limiter(-2.0, 0.0, 48.0), 0.25);
    EXPECT_DOUBLE_EQ(physics::cd10_limiter(-2.0, 0.5, 0.1875), 0.25);
    EXPECT_DOUBLE_EQ(physics::cd10_limiter(1.0, 0.0, 12.0), 0.25);
    EXPECT_EQ(physics::cd10_limiter(-2.0, 1.0, 1.0), 0.0);
    EXPECT_EQ(physics::cd10_limiter(0.0, 0.0, 0.0), 0.0);
    EXPECT_EQ(physics::cd10_limiter(0.0, -1.0, 5.0), 0.0);
}

// alpha_loc = alpha_max H^2 A / (v_sig^2 + H^2 A), A = xi max(-d(div v)/dt, 0):
//   H = 0.2, xi = 1, d(div v)/dt = -50, v_sig = 1: H^2 A = 0.04 * 50 = 2 -> 2/3 alpha_max;
//     alpha_max = 1.5 -> 1.0.
//   H = 0.2, xi = 0.5, d(div v)/dt = -100: A = 50 again -> 2/3.
//   H = 0.2, xi = 1, d(div v)/dt = -100, v_sig = 2: H^2 A = 4, 4 / (4 + 4) = 1/2.
//   H = 0.1, xi = 0.25, d(div v)/dt = -400, v_sig = 1: 0.01 * 100 = 1 -> 1/2.
//   d(div v)/dt >= 0 (compression slowing down) or xi = 0: 0.
TEST(CullenDehnen10, LocalAlphaHandValues) {
    EXPECT_DOUBLE_EQ(physics::cd10_alpha_loc(0.2, -50.0, 1.0, 1.0, 1.0), 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(physics::cd10_alpha_loc(0.2, -50.0, 1.0, 1.0, 1.5), 1.0);
    EXPECT_DOUBLE_EQ(physics::cd10_alpha_loc(0.2, -100.0, 0.5, 1.0, 1.0), 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(physics::cd10_alpha_loc(0.2, -100.0, 1.0, 2.0, 1.0), 0.5);
    EXPECT_DOUBLE_EQ(physics::cd10_alpha_loc(0.1, -400.0, 0.25, 1.0, 1.0), 0.5);
    EXPECT_EQ(physics::cd10_alpha_loc(0.2, 50.0, 1.0, 1.0, 1.0), 0.0);
    EXPECT_EQ(physics::cd10_alpha_loc(0.2, 0.0, 1.0, 1.0, 1.0), 0.0);
    EXPECT_EQ(physics::cd10_alpha_loc(0.2, -50.0, 0.0, 1.0, 1.0), 0.0);
}

// CD10 eq. 14: alpha = alpha_loc if alpha < alpha_loc, else alpha_loc + (alpha - alpha_loc)
// e^{-dt/tau} (here with alpha_min as a floor on alpha_loc). h = 0.1, v_sig = 1, sigma = 0.1:
// tau = 1.
constexpr SwitchLimits kCD{0.1, 1.0, 0.1};

Step cd10(double alpha_loc) {
    return
        [=](double a, double dt) { return physics::cd10_alpha(a, dt, 0.1, alpha_loc, 1.0, kCD); };
}

TEST(CullenDehnen10, DecayIsExactForAnyDt) {
    expect_exact_relaxation(cd10(0.3), 0.9, 0.3, 1.0); // towards alpha_loc = 0.3
    expect_exact_relaxation(cd10(0.0), 0.9, 0.1, 1.0); // towards alpha_min = 0.1
    expect_exact_relaxation(cd10(0.05), 0.9, 0.1, 1.0);
}

TEST(CullenDehnen10, RisesInstantlyToAlphaLoc) {
    EXPECT_DOUBLE_EQ(physics::cd10_alpha(0.2, 1e-3, 0.1, 0.7, 1.0, kCD), 0.7);
    EXPECT_DOUBLE_EQ(physics::cd10_alpha(0.7, 1e-3, 0.1, 0.7, 1.0, kCD), 0.7);
    EXPECT_DOUBLE_EQ(physics::cd10_alpha(0.05, 1e-3, 0.1, 0.0, 1.0, kCD), 0.1);
}

TEST(CullenDehnen10, SteadyStateAndClipping) {
    EXPECT_NEAR(advance(cd10(0.3), 0.9, 0.5, 100), 0.3, 1e-15);
    EXPECT_NEAR(advance(cd10(0.0), 0.9, 0.5, 100), 0.1, 1e-15);
    EXPECT_EQ(physics::cd10_alpha(0.2, 1e-3, 0.1, 1.5, 1.0, kCD), 1.0);
    EXPECT_EQ(physics::cd10_alpha(1.5, 1e-3, 0.1, 0.3, 1.0, kCD), 1.0);
}

// ---------------------------------------------------------------------------
// Borve, Omang & Trulsen (2001), ApJ 561, 82, tensile-correction weight as in docs/design.md
// section 4: f = 1 for beta < 2, (10 - beta)/8 for 2 <= beta < 10, 0 above, beta = 2P/B^2.
TEST(BorveWeight, RampInPlasmaBeta) {
    EXPECT_EQ(physics::borve_weight(1.0, 2.0), 1.0);              // beta = 1
    EXPECT_EQ(physics::borve_weight(0.0, 2.0), 1.0);              // beta = 0
    EXPECT_EQ(physics::borve_weight(0.995, 1.0), 1.0);            // beta = 1.99
    EXPECT_EQ(physics::borve_weight(2.0, 2.0), 1.0);              // beta = 2: 8/8, continuous
    EXPECT_EQ(physics::borve_weight(3.0, 1.0), 0.5);              // beta = 6: 4/8
    EXPECT_NEAR(physics::borve_weight(4.95, 1.0), 0.0125, 1e-15); // beta = 9.9: 0.1/8
    EXPECT_EQ(physics::borve_weight(5.0, 1.0), 0.0);              // beta = 10
    EXPECT_EQ(physics::borve_weight(5e9, 1.0), 0.0);              // beta = 1e10
    EXPECT_EQ(physics::borve_weight(1.0, 0.0), 0.0);              // B = 0: beta infinite
    EXPECT_EQ(physics::borve_weight(0.0, 0.0), 0.0);
    // Scale free: only the ratio 2P/B^2 matters (beta = 6 at field 1e-5).
    EXPECT_NEAR(physics::borve_weight(3e-10, 1e-10), 0.5, 1e-15);
}

} // namespace
