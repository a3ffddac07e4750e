// Tests for the Sedov-Taylor similarity solution (physics/exact/sedov_taylor.hpp):
// the published xi0, the swept-up mass and the blast energy held by the
// sampled profile, the strong-shock state behind the front and the central
// limit of the velocity.
#include "physics/exact/sedov_taylor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

using physics::exact::SedovTaylor;

constexpr double kGamma = 5.0 / 3.0;

// xi0 = 1.1517 for gamma = 5/3 in 3D (docs/references.md, "Stability cases"),
// given there to four decimals: the energy integral must reproduce it.
TEST(SedovTaylor, EnergyIntegralGivesThePublishedXi0) {
    const SedovTaylor blast(kGamma);
    EXPECT_NEAR(blast.xi0(), 1.1517, 1e-4);
}

// The shock sweeps up all the gas inside R, so int_0^1 g xi^2 dxi = 1/3
// exactly, whatever gamma; the mass equation alone does not guarantee it.
TEST(SedovTaylor, ProfileHoldsTheSweptUpMass) {
    for (double gamma : {kGamma, 1.4, 1.2}) {
        const SedovTaylor blast(gamma);
        EXPECT_NEAR(blast.mass_integral(), 1.0 / 3.0, 1e-6) << "gamma " << gamma;
    }
}

// The profile sampled in physical units holds the blast energy E and the mass
// 4/3 pi R^3 rho0 (a midpoint sum over 20,000 shells): this checks the
// scalings of v, rho and p by R' = 2R / (5t), not only the table.
TEST(SedovTaylor, SampledProfileHoldsTheBlastEnergyAndMass) {
    const SedovTaylor blast(kGamma);
    const double t = 0.05, energy = 2.5, rho0 = 1.5;
    const double R = blast.shock_radius(t, energy, rho0);
    const int shells = 20000;
    double e = 0, m = 0;
    for (int k = 0; k < shells; ++k) {
        const double r = R * (k + 0.5) / shells, dV = 4 * M_PI * r * r * R / shells;
        const auto s = blast.at(r, t, energy, rho0);
        e += (0.5 * s.rho * s.u * s.u + s.p / (kGamma - 1)) * dV;
        m += s.rho * dV;
    }
    EXPECT_NEAR(e / energy, 1.0, 1e-4);
    EXPECT_NEAR(m / (4.0 / 3.0 * M_PI * R * R * R * rho0), 1.0, 1e-4);
}

// Just behind the front: the strong-shock jump conditions; ahead of it the
// gas at rest.
TEST(SedovTaylor, FrontCarriesTheStrongShockState) {
    const SedovTaylor blast(kGamma);
    const double t = 0.1, energy = 1, rho0 = 1;
    const double R = blast.shock_radius(t, energy, rho0), Rdot = 0.4 * R / t;
    const auto behind = blast.at(R * (1 - 1e-9), t, energy, rho0);
    EXPECT_NEAR(behind.rho, 4 * rho0, 1e-6);
    EXPECT_NEAR(behind.u, 2 * Rdot / (kGamma + 1), 1e-6 * Rdot);
    EXPECT_NEAR(behind.p, 2 * rho0 * Rdot * Rdot / (kGamma + 1), 1e-6 * Rdot * Rdot);
    const auto ahead = blast.at(R * 1.001, t, energy, rho0);
    EXPECT_EQ(ahead.rho, rho0);
    EXPECT_EQ(ahead.u, 0.0);
}

// Near the centre the gas moves homologously, v -> (2 r / 5 t) / gamma, and
// the density vanishes while the pressure stays finite.
TEST(SedovTaylor, CentreIsHotEmptyAndHomologous) {
    const SedovTaylor blast(kGamma);
    const auto s = blast.similarity(1e-3);
    EXPECT_NEAR(s.f / 1e-3, 1 / kGamma, 1e-3);
    EXPECT_LT(s.g, 1e-10);
    EXPECT_GT(s.h, 0.2 * blast.similarity(1).h);
}

TEST(SedovTaylor, RejectsGammaOutsideItsRange) {
    EXPECT_THROW(SedovTaylor(1.0), std::invalid_argument);
    EXPECT_THROW(SedovTaylor(3.5), std::invalid_argument);
}

} // namespace
