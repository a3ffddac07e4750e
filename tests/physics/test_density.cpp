// physics/density.hpp: the h iteration. Newton-Raphson on a lattice converges
// without the fallback; with Newton switched off the bisection finds the same
// h and says it ran; broken inputs (a NaN mass) end in a failed solve, not a
// hang or a made-up h.
#include "physics/density.hpp"
#include "physics/kernels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace {

struct Line {
    std::vector<double> x, m;
    std::vector<std::uint32_t> nbr;
    physics::DensityInputs<1> in;
};

// 41 unit masses at unit spacing; particle 20 in the middle, every other one its neighbour.
Line line() {
    Line l;
    for (int k = 0; k < 41; ++k) {
        l.x.push_back(k);
        l.m.push_back(1.0);
        if (k != 20) l.nbr.push_back(static_cast<std::uint32_t>(k));
    }
    l.in.x[0] = l.x.data();
    l.in.m = l.m.data();
    return l;
}

physics::DensityResult solve(const Line& l, const physics::DensityParams& p, double h_guess) {
    std::vector<double> r2(l.nbr.size());
    return physics::solve_density<1, physics::CubicSpline>(20, l.nbr.data(), l.nbr.size(), l.in,
                                                           h_guess, p, r2.data());
}

TEST(DensitySolve, NewtonConvergesOnALatticeWithoutTheFallback) {
    const auto l = line();
    physics::DensityParams p;
    p.h_max = 10;
    const auto r = solve(l, p, 1.5);
    EXPECT_TRUE(r.converged);
    EXPECT_FALSE(r.bisected);
    // Self-consistent: h = hfact m / rho, and rho is the kernel sum at that h
    // to the iteration's tolerance (1e-4 in h, so about 1e-4 in rho in 1D).
    EXPECT_NEAR(r.h, 1.2 / r.rho, 1e-12);
    double sum = physics::CubicSpline::W<1>(0.0, r.h);
    for (const auto k : l.nbr)
        sum += physics::CubicSpline::W<1>(std::fabs(l.x[k] - 20.0), r.h);
    EXPECT_NEAR(r.rho, sum, 2e-4 * sum);
    EXPECT_NEAR(r.rho, 1.0, 5e-3); // unit spacing, unit masses
}

TEST(DensitySolve, BisectionFallbackFindsTheSameSmoothingLength) {
    const auto l = line();
    physics::DensityParams p;
    p.h_max = 10;
    const auto newton = solve(l, p, 1.5);
    p.max_newton = 0; // straight to the fallback
    const auto r = solve(l, p, 1.5);
    EXPECT_TRUE(r.converged);
    EXPECT_TRUE(r.bisected);
    EXPECT_NEAR(r.h, newton.h, 2e-4 * newton.h); // both to the tolerance 1e-4
}

TEST(DensitySolve, NanInputEndsInAFailedSolve) {
    auto l = line();
    l.m[19] = std::numeric_limits<double>::quiet_NaN();
    physics::DensityParams p;
    p.h_max = 1e6; // Newton's +20 % steps stay below it: the bisection is reached
    const auto r = solve(l, p, 1.5);
    EXPECT_FALSE(r.converged);
    EXPECT_FALSE(r.h_limited);
    EXPECT_TRUE(r.bisected);
}

} // namespace
