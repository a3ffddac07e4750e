// The turbulence forcing (physics/turbulence_forcing.hpp) against what it
// promises: Federrath et al. (2010)'s mode set, the OU statistics, the
// solenoidal projection and the zeta-independent normalisation.
#include "physics/turbulence_forcing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

namespace {

using physics::ForcingConfig;
using physics::ForcingPattern;

// Integer wave vectors with 1 <= |n| <= 3: the lattice points of the ball of
// radius 3 (r_3(0..9) = 1, 6, 12, 8, 6, 24, 24, 0, 12, 30, total 123) less the
// origin, 122 vectors, 61 +-k pairs. Phantom reports 112 modes for L = 1
// because it loops over non-negative (kx, ky, kz), 28 triples, and adds the
// four variants (kx, +-ky, +-kz) of each: 4 x 28 = 112 entries, which repeat
// the vectors with a zero component and list both k and -k when kx = 0
// (75 distinct vectors). The sum over +-k pairs here counts each wave once.
TEST(ForcingModes, CountsEveryWaveVectorOfTheShellOnce) {
    const auto modes = physics::forcing_modes(1, 3, 1.0);
    EXPECT_EQ(modes.size(), 61u);
    std::set<std::tuple<int, int, int>> vectors;
    for (const auto& m : modes) {
        vectors.insert({m.n[0], m.n[1], m.n[2]});
        vectors.insert({-m.n[0], -m.n[1], -m.n[2]});
        const int n2 = m.n[0] * m.n[0] + m.n[1] * m.n[1] + m.n[2] * m.n[2];
        EXPECT_GE(n2, 1);
        EXPECT_LE(n2, 9);
        EXPECT_NEAR(m.k[0], 2 * std::numbers::pi * m.n[0], 1e-12);
    }
    EXPECT_EQ(vectors.size(), 122u);
}

TEST(ForcingModes, ParabolaPeaksAtTwoAndVanishesAtTheEdges) {
    EXPECT_DOUBLE_EQ(physics::parabolic_amplitude(2, 1, 3), 1.0);
    EXPECT_DOUBLE_EQ(physics::parabolic_amplitude(1, 1, 3), 0.0);
    EXPECT_DOUBLE_EQ(physics::parabolic_amplitude(3, 1, 3), 0.0);
    EXPECT_NEAR(physics::parabolic_amplitude(std::sqrt(2.0), 1, 3),
                1 - (std::sqrt(2.0) - 2) * (std::sqrt(2.0) - 2), 1e-15);
    // |n| = 1 (3 pairs) and |n| = 3 (15 pairs: (3,0,0) x 3, (2,2,1) x 12) carry no weight.
    ForcingPattern p(ForcingConfig{});
    EXPECT_EQ(p.modes().size(), 61u - 3u - 15u);
}

TEST(ForcingPattern, SolenoidalModesAreTransverseToRoundOff) {
    ForcingConfig cfg;
    cfg.solenoidal_weight = 1;
    ForcingPattern p(cfg);
    for (int update = 0; update < 20; ++update) {
        p.advance_to((update + 1) * cfg.update_interval);
        const auto& c = p.coefficients();
        for (std::size_t m = 0; m < p.modes().size(); ++m) {
            const auto& k = p.modes()[m].k;
            const double kn = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
            for (int part = 0; part < 2; ++part) {
                const double* a = &c[6 * m + 3 * part];
                const double an = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
                EXPECT_LT(std::abs(k[0] * a[0] + k[1] * a[1] + k[2] * a[2]), 1e-14 * kn * an);
            }
        }
    }
    // And the field itself: div F by central differences is tiny against |curl F|.
    const double h = 1e-5;
    const std::array<double, 3> x{0.31, 0.57, 0.83};
    double div = 0, curl_x = 0;
    for (int d = 0; d < 3; ++d) {
        auto xp = x, xm = x;
        xp[d] += h;
        xm[d] -= h;
        div += (p.acceleration(xp)[d] - p.acceleration(xm)[d]) / (2 * h);
    }
    {
        auto yp = x, ym = x, zp = x, zm = x;
        yp[1] += h, ym[1] -= h, zp[2] += h, zm[2] -= h;
        curl_x = (p.acceleration(yp)[2] - p.acceleration(ym)[2]) / (2 * h) -
                 (p.acceleration(zp)[1] - p.acceleration(zm)[1]) / (2 * h);
    }
    EXPECT_LT(std::abs(div), 1e-6 * std::abs(curl_x));
}

// A compressive pattern (zeta = 0) is longitudinal: a parallel to k.
TEST(ForcingPattern, CompressiveModesAreLongitudinal) {
    ForcingConfig cfg;
    cfg.solenoidal_weight = 0;
    ForcingPattern p(cfg);
    const auto& c = p.coefficients();
    for (std::size_t m = 0; m < p.modes().size(); ++m) {
        const auto& k = p.modes()[m].k;
        const double* a = &c[6 * m];
        const double cross = std::hypot(k[1] * a[2] - k[2] * a[1], k[2] * a[0] - k[0] * a[2],
                                        k[0] * a[1] - k[1] * a[0]);
        EXPECT_LT(cross, 1e-13 * std::hypot(k[0], k[1], k[2]) * std::hypot(a[0], a[1], a[2]));
    }
}

// The OU process is stationary with variance sigma^2 and autocorrelation
// exp(-lag / T). 4000 updates of dt = T/4 give, for 258 components, about
// 2.3e5 effectively independent samples: the variance to ~0.3 %, so 3 % can
// only fail when the update is wrong (a missing sqrt(1 - f^2) would be 2.1x).
TEST(ForcingPattern, OrnsteinUhlenbeckVarianceAndCorrelationTime) {
    ForcingConfig cfg;
    cfg.correlation_time = 1.0;
    cfg.update_interval = 0.25;
    cfg.seed = 7;
    ForcingPattern p(cfg);
    const double sigma2 = p.ou_sigma() * p.ou_sigma();
    std::vector<double> previous = p.ou_values();
    double sum2 = 0, lag = 0;
    std::size_t count = 0;
    const int updates = 4000;
    std::vector<std::vector<double>> history;
    for (int u = 1; u <= updates; ++u) {
        p.advance_to(u * cfg.update_interval);
        const auto& x = p.ou_values();
        for (std::size_t i = 0; i < x.size(); ++i)
            sum2 += x[i] * x[i];
        count += x.size();
        history.push_back(x);
        if (history.size() > 5) history.erase(history.begin());
        if (history.size() == 5) { // the front is 4 updates (= T) back
            const auto& old = history.front();
            for (std::size_t i = 0; i < x.size(); ++i)
                lag += x[i] * old[i];
        }
    }
    EXPECT_EQ(p.updates(), static_cast<std::uint64_t>(updates));
    const double variance = sum2 / static_cast<double>(count);
    EXPECT_NEAR(variance / sigma2, 1.0, 0.03);
    const double correlation =
        lag / (static_cast<double>(updates - 4) * static_cast<double>(p.ou_values().size())) /
        variance;
    // lag T: exp(-1) = 0.368 (AR(1) with f = exp(-1/4), four steps).
    EXPECT_NEAR(correlation, std::exp(-1.0), 0.03);
}

// <|F|^2> over the box and over time is rms_acceleration^2 for any zeta.
double measured_rms(double zeta) {
    ForcingConfig cfg;
    cfg.correlation_time = 1.0;
    cfg.update_interval = 0.5; // nearly independent patterns
    cfg.rms_acceleration = 3.0;
    cfg.solenoidal_weight = zeta;
    cfg.seed = 11;
    ForcingPattern p(cfg);
    physics::Random points(5);
    double sum = 0;
    std::size_t count = 0;
    for (int u = 1; u <= 3000; ++u) {
        p.advance_to(u * cfg.update_interval);
        for (int k = 0; k < 16; ++k) {
            const std::array<double, 3> x{points.uniform_open_zero(), points.uniform_open_zero(),
                                          points.uniform_open_zero()};
            const auto f = p.acceleration(x);
            sum += f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
            ++count;
        }
    }
    return std::sqrt(sum / static_cast<double>(count));
}

TEST(ForcingPattern, RmsForceIsTheSameForEverySolenoidalWeight) {
    const double solenoidal = measured_rms(1.0), mixed = measured_rms(0.5),
                 compressive = measured_rms(0.0);
    EXPECT_NEAR(solenoidal / 3.0, 1.0, 0.03);
    EXPECT_NEAR(mixed / solenoidal, 1.0, 0.03);
    EXPECT_NEAR(compressive / solenoidal, 1.0, 0.03);
}

TEST(ForcingPattern, SavedStateContinuesBitwise) {
    ForcingConfig cfg;
    ForcingPattern a(cfg);
    a.advance_to(10 * cfg.update_interval);
    const auto saved = a.save();
    a.advance_to(30 * cfg.update_interval);
    ForcingPattern b(cfg);
    b.restore(saved);
    b.advance_to(30 * cfg.update_interval);
    EXPECT_EQ(a.save(), b.save());
    const std::array<double, 3> x{0.1, 0.2, 0.3};
    EXPECT_EQ(a.acceleration(x), b.acceleration(x));
    EXPECT_THROW(b.restore({1.0, 2.0}), std::invalid_argument);
}

TEST(ForcingPattern, RefusesBadConfigurations) {
    ForcingConfig cfg;
    cfg.solenoidal_weight = 1.5;
    EXPECT_THROW(ForcingPattern{cfg}, std::invalid_argument);
    cfg = {};
    cfg.correlation_time = 0;
    EXPECT_THROW(ForcingPattern{cfg}, std::invalid_argument);
    cfg = {};
    cfg.k_max = 12;
    EXPECT_THROW(ForcingPattern{cfg}, std::invalid_argument);
}

} // namespace
