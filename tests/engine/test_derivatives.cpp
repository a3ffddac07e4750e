// SPH derivatives on a periodic 3D lattice with analytic sinusoidal velocity
// and internal energy, against the analytic values with the tolerances of
// Phantom's own test suite (docs/references.md "Derivative checks").
//
// The SPH gradient of sin(kx) on a lattice is k cos(kx) (1 - c (kh)^2) with
// c ~ 0.14 for the cubic kernel, so a 1e-3 tolerance needs kh < 0.08: the
// fields vary along x only, on a thin periodic slab with 128 particles per
// wavelength (a 128^3 cube would cost 250 times more for the same check).
#include "support/lattice.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace {

using engine::Field;
constexpr double k = 2.0 * std::numbers::pi; // one wavelength across the box
constexpr double v0 = 1e-2, u0 = 1.0, du = 1e-2, gamma_ = 5.0 / 3.0;

// v = v0 (sin kx, sin kx, cos kx): div v = v0 k cos kx, curl v = v0 k (0, sin kx, cos kx)
// u = u0 + du sin kx on uniform density: a = -(gamma-1) du k cos kx xhat,
// du/dt = -(gamma-1) u div v.
std::unique_ptr<engine::Simulation<3>>
lattice_run(int n, engine::ViscositySwitch viscosity = engine::ViscosityMM97{{0.0, 0.0, 0.1}}) {
    constexpr int cross = 8; // periodic cross-section wider than two search radii
    auto p = testing_support::cubic_lattice(n, 1.0, 1.2, {}, cross, cross);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.col(Field::position, 0)[i];
        p.col(Field::velocity, 0)[i] = v0 * std::sin(k * x);
        p.col(Field::velocity, 1)[i] = v0 * std::sin(k * x);
        p.col(Field::velocity, 2)[i] = v0 * std::cos(k * x);
        p.col(Field::internal_energy)[i] = u0 + du * std::sin(k * x);
    }
    engine::Scene<3> scene;
    scene.box = testing_support::slab_box(n, cross, cross);
    scene.eos = engine::Adiabatic{gamma_};
    // A switch held at alpha = 0: no dissipation, but the gradient walk sums div v.
    scene.viscosity = viscosity;
    scene.numerics.beta = 0.0;
    auto sim = std::make_unique<engine::Simulation<3>>(scene, std::move(p));
    sim->initialise();
    return sim;
}

struct LatticeDerivatives : ::testing::Test {
    static constexpr int n = 128;
    std::unique_ptr<engine::Simulation<3>> sim;

    void SetUp() override { sim = lattice_run(n); }
    const double* f(Field fld, int c = 0) const { return sim->particles().col(fld, c); }
    double x(std::size_t i) const { return f(Field::position, 0)[i]; }

    // Largest |numerical - analytic| over particles, relative to `scale`.
    template <class Fn>
    double max_error(const double* numeric, Fn analytic, double scale) const {
        double e = 0;
        for (std::size_t i = 0; i < sim->particles().size(); ++i)
            e = std::max(e, std::fabs(numeric[i] - analytic(i)));
        return e / scale;
    }
};

TEST_F(LatticeDerivatives, DensityAndSmoothingLength) {
    const double dx = 1.0 / n;
    // rho = 1 to the accuracy of the lattice kernel sum; h = 1.2 dx (rho0/rho)^(1/3).
    EXPECT_LT(max_error(
                  f(Field::density), [](std::size_t) { return 1.0; }, 1.0),
              1e-3);
    EXPECT_LT(max_error(
                  f(Field::smoothing_length), [&](std::size_t) { return 1.2 * dx; }, 1.2 * dx),
              3.6e-4);
    // rho(h) and the kernel sum agree (h is reset from rho after convergence).
    for (std::size_t i = 0; i < sim->particles().size(); i += 101)
        EXPECT_NEAR(f(Field::smoothing_length)[i],
                    1.2 * std::cbrt(f(Field::mass)[i] / f(Field::density)[i]), 1e-15);
}

TEST_F(LatticeDerivatives, DivergenceOfVelocity) {
    const double e = max_error(
        f(Field::div_v), [&](std::size_t i) { return v0 * k * std::cos(k * x(i)); }, v0 * k);
    EXPECT_LT(e, 1e-3);
}

// The Cullen-Dehnen gradient stage's shear S:S, S the trace-free symmetric part
// of grad v. Here grad v has only its x column, v0 k (cos, cos, -sin) kx, so
// S:S = (7/6) (v0 k cos kx)^2 + (v0 k sin kx)^2 / 2. The corrected gradients are
// exact for linear fields, so each component's error is of order (k h)^2 =
// 3.5e-3 at n = 128 (h = 1.2/128); S:S is quadratic in them, about twice that.
TEST(LatticeShear, CullenDehnenShearOfVelocity) {
    constexpr int n = 128;
    auto sim = lattice_run(n, engine::ViscosityCD10{{0.0, 0.0, 0.1}});
    const auto& p = sim->particles();
    const double* x = p.col(Field::position, 0);
    const double* shear2 = p.col(Field::shear2);
    const double scale = v0 * k * v0 * k;
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double c = v0 * k * std::cos(k * x[i]), s = v0 * k * std::sin(k * x[i]);
        e = std::max(e, std::fabs(shear2[i] - (7.0 / 6.0 * c * c + 0.5 * s * s)) / scale);
    }
    std::printf("cd10 S:S on a %d lattice: largest error %.3e of (v0 k)^2\n", n, e);
    EXPECT_LT(e, 1e-2);
}

TEST_F(LatticeDerivatives, PressureForce) {
    const double amp = (gamma_ - 1.0) * du * k;
    EXPECT_LT(max_error(
                  f(Field::acceleration, 0),
                  [&](std::size_t i) { return -amp * std::cos(k * x(i)); }, amp),
              1e-3);
    EXPECT_LT(max_error(
                  f(Field::acceleration, 1), [](std::size_t) { return 0.0; }, amp),
              1e-3);
}

TEST_F(LatticeDerivatives, InternalEnergyEquation) {
    const double* u = f(Field::internal_energy);
    const double amp = (gamma_ - 1.0) * u0 * v0 * k;
    EXPECT_LT(
        max_error(
            f(Field::dudt),
            [&](std::size_t i) { return -(gamma_ - 1.0) * u[i] * v0 * k * std::cos(k * x(i)); },
            amp),
        1e-3);
}

} // namespace

namespace {
// The error is the kernel's truncation error: it falls as h^2.
TEST(LatticeDerivativeConvergence, SecondOrderInH) {
    auto error = [](int n) {
        const auto sim = lattice_run(n);
        const auto& p = sim->particles();
        double e = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
            e = std::max(e, std::fabs(p.col(Field::div_v)[i] -
                                      v0 * k * std::cos(k * p.col(Field::position, 0)[i])));
        return e;
    };
    const double order = std::log2(error(32) / error(64));
    EXPECT_NEAR(order, 2.0, 0.1);
}
} // namespace
