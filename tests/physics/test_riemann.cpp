// Tests for the exact Riemann solver (physics/exact/riemann.hpp): published
// star states, sampling, continuity of rarefaction fans, jump conditions and
// conservation of the sampled solution.
#include "physics/exact/riemann.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace {

using physics::exact::GasState;
using physics::exact::RiemannSolver;
using physics::exact::WaveType;

// Conserved densities and fluxes of the 1D Euler equations.
struct Conserved {
    double mass, momentum, energy;
};

Conserved conserved(const GasState& w, double gamma) {
    return {w.rho, w.rho * w.u, w.p / (gamma - 1.0) + 0.5 * w.rho * w.u * w.u};
}

Conserved flux(const GasState& w, double gamma) {
    const Conserved q = conserved(w, gamma);
    return {w.rho * w.u, w.rho * w.u * w.u + w.p, w.u * (q.energy + w.p)};
}

void expect_state_eq(const GasState& a, const GasState& b) {
    EXPECT_EQ(a.rho, b.rho);
    EXPECT_EQ(a.u, b.u);
    EXPECT_EQ(a.p, b.p);
}

void expect_state_near(const GasState& a, const GasState& b, double tol) {
    EXPECT_NEAR(a.rho, b.rho, tol);
    EXPECT_NEAR(a.u, b.u, tol);
    EXPECT_NEAR(a.p, b.p, tol);
}

// Sod: left (rho, p, u) = (1, 1, 0), right (0.125, 0.1, 0). GasState is {rho, u, p}.
constexpr GasState kSodLeft{1.0, 0.0, 1.0};
constexpr GasState kSodRight{0.125, 0.0, 0.1};

struct SodReference {
    double gamma, p, u, rho_left, rho_right, shock_speed;
};

// Published values from docs/references.md, "Sod shock tube" table,
// printed to 5 decimals, so compare with a half-unit-in-the-last-place margin.
constexpr double kPrintedTol = 6e-6;

class SodStar : public ::testing::TestWithParam<SodReference> {};

TEST_P(SodStar, MatchesPublishedValues) {
    const SodReference ref = GetParam();
    const RiemannSolver rs(kSodLeft, kSodRight, ref.gamma);
    EXPECT_NEAR(rs.star().p, ref.p, kPrintedTol);
    EXPECT_NEAR(rs.star().u, ref.u, kPrintedTol);
    EXPECT_NEAR(rs.star().rho_left, ref.rho_left, kPrintedTol);
    EXPECT_NEAR(rs.star().rho_right, ref.rho_right, kPrintedTol);
    EXPECT_NEAR(rs.star().shock_or_tail_speed_right, ref.shock_speed, kPrintedTol);

    // Sod has a left rarefaction and a right shock.
    EXPECT_EQ(rs.left_wave().type, WaveType::Rarefaction);
    EXPECT_EQ(rs.right_wave().type, WaveType::Shock);
    EXPECT_EQ(rs.right_wave().head, rs.right_wave().tail);
    // Rarefaction head moves at u_L - c_L; the tail at u* - c*_L.
    const double c_left = std::sqrt(ref.gamma * kSodLeft.p / kSodLeft.rho);
    EXPECT_DOUBLE_EQ(rs.left_wave().head, kSodLeft.u - c_left);
    const double c_star = std::sqrt(ref.gamma * rs.star().p / rs.star().rho_left);
    EXPECT_NEAR(rs.left_wave().tail, rs.star().u - c_star, 1e-14);
    EXPECT_EQ(rs.star().shock_or_tail_speed_left, rs.left_wave().tail);
}

INSTANTIATE_TEST_SUITE_P(
    Gammas, SodStar,
    ::testing::Values(SodReference{1.4, 0.30313, 0.92745, 0.42632, 0.26557, 1.75216},
                      SodReference{5.0 / 3.0, 0.29395, 0.84119, 0.47969, 0.22981, 1.84447}));

TEST(Riemann, FarFieldReturnsInitialStates) {
    const RiemannSolver rs(kSodLeft, kSodRight, 1.4);
    expect_state_eq(rs.sample(-10.0), kSodLeft);
    expect_state_eq(rs.sample(10.0), kSodRight);
    expect_state_eq(rs.at(-0.9, 0.2), kSodLeft);
    expect_state_eq(rs.at(0.9, 0.2), kSodRight);
    // t = 0 gives the initial discontinuity at x0.
    expect_state_eq(rs.at(0.49, 0.0, 0.5), kSodLeft);
    expect_state_eq(rs.at(0.51, 0.0, 0.5), kSodRight);
    // at() is sample() in the similarity variable.
    expect_state_eq(rs.at(0.7, 0.2, 0.5), rs.sample((0.7 - 0.5) / 0.2));
}

TEST(Riemann, StarRegionIsSampled) {
    const RiemannSolver rs(kSodLeft, kSodRight, 1.4);
    const double u = rs.star().u;
    // Just either side of the contact: same p and u, the two star densities.
    expect_state_eq(rs.sample(u - 1e-3), GasState{rs.star().rho_left, u, rs.star().p});
    expect_state_eq(rs.sample(u + 1e-3), GasState{rs.star().rho_right, u, rs.star().p});
}

// The fan must join the outer state at its head and the star state at its
// tail without a jump; differences across +-eps are O(eps).
void expect_fan_continuous(const RiemannSolver& rs, const physics::exact::Wave& w,
                           const GasState& outer, const GasState& star) {
    ASSERT_EQ(w.type, WaveType::Rarefaction);
    const double eps = 1e-9;
    const double tol = 1e-7;
    const double inner_sign = w.tail > w.head ? 1.0 : -1.0; // direction into the fan
    expect_state_near(rs.sample(w.head - inner_sign * eps), outer, tol);
    expect_state_near(rs.sample(w.head + inner_sign * eps), outer, tol);
    expect_state_near(rs.sample(w.tail - inner_sign * eps), star, tol);
    expect_state_near(rs.sample(w.tail + inner_sign * eps), star, tol);
    // Inside the fan the solution lies strictly between the two states.
    const GasState mid = rs.sample(0.5 * (w.head + w.tail));
    EXPECT_LT(mid.p, outer.p);
    EXPECT_GT(mid.p, star.p);
}

TEST(Riemann, SodRarefactionFanIsContinuous) {
    const RiemannSolver rs(kSodLeft, kSodRight, 1.4);
    const GasState star_l{rs.star().rho_left, rs.star().u, rs.star().p};
    expect_fan_continuous(rs, rs.left_wave(), kSodLeft, star_l);
}

// Inside a left (right) fan the Riemann invariant u + 2c/(g-1) (u - 2c/(g-1))
// is constant and the flow is isentropic.
TEST(Riemann, FanKeepsRiemannInvariantAndEntropy) {
    const double g = 1.4;
    const RiemannSolver rs(kSodLeft, kSodRight, g);
    const double c_l = std::sqrt(g * kSodLeft.p / kSodLeft.rho);
    const double j_l = kSodLeft.u + 2.0 * c_l / (g - 1.0);
    const double s_l = kSodLeft.p / std::pow(kSodLeft.rho, g);
    for (int k = 1; k < 10; ++k) {
        const double xi =
            rs.left_wave().head + 0.1 * k * (rs.left_wave().tail - rs.left_wave().head);
        const GasState w = rs.sample(xi);
        const double c = std::sqrt(g * w.p / w.rho);
        EXPECT_NEAR(w.u + 2.0 * c / (g - 1.0), j_l, 1e-13);
        EXPECT_NEAR(w.p / std::pow(w.rho, g), s_l, 1e-13);
        // A fan is a C characteristic family: xi = u - c inside it.
        EXPECT_NEAR(w.u - c, xi, 1e-13);
    }
}

// Rankine-Hugoniot: in the frame of a shock moving at s, the fluxes of the
// conserved variables are continuous: F(W_a) - s U(W_a) = F(W_b) - s U(W_b).
void expect_rankine_hugoniot(const GasState& a, const GasState& b, double s, double gamma) {
    const Conserved ua = conserved(a, gamma), ub = conserved(b, gamma);
    const Conserved fa = flux(a, gamma), fb = flux(b, gamma);
    const double scale = std::fabs(fa.energy) + std::fabs(fb.energy) + std::fabs(s * ua.energy) +
                         std::fabs(s * ub.energy) + 1.0;
    EXPECT_NEAR(fa.mass - s * ua.mass, fb.mass - s * ub.mass, 1e-12 * scale);
    EXPECT_NEAR(fa.momentum - s * ua.momentum, fb.momentum - s * ub.momentum, 1e-12 * scale);
    EXPECT_NEAR(fa.energy - s * ua.energy, fb.energy - s * ub.energy, 1e-12 * scale);
}

TEST(Riemann, SodShockSatisfiesRankineHugoniot) {
    for (double g : {1.4, 5.0 / 3.0}) {
        const RiemannSolver rs(kSodLeft, kSodRight, g);
        const GasState star_r{rs.star().rho_right, rs.star().u, rs.star().p};
        expect_rankine_hugoniot(star_r, kSodRight, rs.right_wave().head, g);
    }
}

// Toro (2009), Riemann Solvers and Numerical Methods for Fluid Dynamics,
// 3rd ed., Table 4.3, test 5: two strong shocks colliding. The table's p* and
// u* differ from the exact root of the same (rounded) inputs by ~4e-6
// relative: a 40-digit mpmath bisection gives p* = 1691.646955399, u* =
// 8.689774411632, presumably the table carries its iteration tolerance. So
// check the table at 1e-5 relative and the high-precision root tightly.
TEST(Riemann, ToroTest5TwoShocks) {
    const GasState left{5.99924, 19.5975, 460.894};
    const GasState right{5.99242, -6.19633, 46.0950};
    const RiemannSolver rs(left, right, 1.4);
    EXPECT_NEAR(rs.star().p, 1691.64, 1e-5 * 1691.64);
    EXPECT_NEAR(rs.star().u, 8.68975, 1e-5 * 8.68975);
    EXPECT_NEAR(rs.star().rho_left, 14.2823, 1e-5 * 14.2823);
    EXPECT_NEAR(rs.star().rho_right, 31.0426, 1e-5 * 31.0426);
    EXPECT_NEAR(rs.star().p, 1691.646955399126, 1e-12 * 1691.65);
    EXPECT_NEAR(rs.star().u, 8.689774411632381, 1e-12 * 8.69);
    EXPECT_EQ(rs.left_wave().type, WaveType::Shock);
    EXPECT_EQ(rs.right_wave().type, WaveType::Shock);
    EXPECT_LT(rs.left_wave().head, rs.star().u);
    EXPECT_GT(rs.right_wave().head, rs.star().u);

    const GasState star_l{rs.star().rho_left, rs.star().u, rs.star().p};
    const GasState star_r{rs.star().rho_right, rs.star().u, rs.star().p};
    expect_rankine_hugoniot(left, star_l, rs.left_wave().head, 1.4);
    expect_rankine_hugoniot(star_r, right, rs.right_wave().head, 1.4);
    // Shocks are discontinuities: sampled states jump exactly at the speed.
    expect_state_eq(rs.sample(rs.left_wave().head - 1e-9), left);
    expect_state_eq(rs.sample(rs.left_wave().head + 1e-9), star_l);
    expect_state_eq(rs.sample(rs.right_wave().head - 1e-9), star_r);
    expect_state_eq(rs.sample(rs.right_wave().head + 1e-9), right);
}

// Toro (2009), Table 4.3, test 2 ("123 problem"): two strong rarefactions
// with a near-vacuum star region.
TEST(Riemann, ToroTest2TwoRarefactions) {
    const GasState left{1.0, -2.0, 0.4};
    const GasState right{1.0, 2.0, 0.4};
    const RiemannSolver rs(left, right, 1.4);
    EXPECT_NEAR(rs.star().p, 0.00189, 6e-6);
    EXPECT_NEAR(rs.star().u, 0.0, 1e-14); // symmetric problem
    EXPECT_NEAR(rs.star().rho_left, 0.02185, 6e-6);
    EXPECT_NEAR(rs.star().rho_right, 0.02185, 6e-6);
    EXPECT_GT(rs.star().p, 0.0);
    EXPECT_EQ(rs.left_wave().type, WaveType::Rarefaction);
    EXPECT_EQ(rs.right_wave().type, WaveType::Rarefaction);

    const GasState star_l{rs.star().rho_left, rs.star().u, rs.star().p};
    const GasState star_r{rs.star().rho_right, rs.star().u, rs.star().p};
    expect_fan_continuous(rs, rs.left_wave(), left, star_l);
    expect_fan_continuous(rs, rs.right_wave(), right, star_r);
}

// Mirroring x -> -x (and u -> -u) mirrors the solution.
TEST(Riemann, MirrorSymmetry) {
    const RiemannSolver rs(kSodLeft, kSodRight, 1.4);
    const RiemannSolver mirrored(GasState{kSodRight.rho, -kSodRight.u, kSodRight.p},
                                 GasState{kSodLeft.rho, -kSodLeft.u, kSodLeft.p}, 1.4);
    EXPECT_NEAR(mirrored.star().p, rs.star().p, 1e-14);
    EXPECT_NEAR(mirrored.star().u, -rs.star().u, 1e-14);
    EXPECT_NEAR(mirrored.star().rho_left, rs.star().rho_right, 1e-14);
    EXPECT_NEAR(mirrored.star().rho_right, rs.star().rho_left, 1e-14);
    for (double xi : {-1.5, -1.0, -0.5, -0.1, 0.3, 0.8, 1.2, 1.7, 2.0}) {
        const GasState a = rs.sample(xi);
        const GasState b = mirrored.sample(-xi);
        EXPECT_NEAR(a.rho, b.rho, 1e-13);
        EXPECT_NEAR(a.u, -b.u, 1e-13);
        EXPECT_NEAR(a.p, b.p, 1e-13);
    }
}

// Cold gas (p = 0) colliding with a wall-like mirror image: strong shocks
// with density ratio (g+1)/(g-1), speed (g-1)/2 v and p* = (g+1)/2 rho v^2.
// Exercises the p_K = 0 branches.
TEST(Riemann, ColdGasCollision) {
    const double g = 1.4;
    const RiemannSolver rs(GasState{1.0, 1.0, 0.0}, GasState{1.0, -1.0, 0.0}, g);
    EXPECT_NEAR(rs.star().p, 0.5 * (g + 1.0), 1e-13);
    EXPECT_NEAR(rs.star().u, 0.0, 1e-13);
    EXPECT_NEAR(rs.star().rho_left, (g + 1.0) / (g - 1.0), 1e-12);
    EXPECT_NEAR(rs.star().rho_right, (g + 1.0) / (g - 1.0), 1e-12);
    EXPECT_NEAR(rs.right_wave().head, 0.5 * (g - 1.0), 1e-13);
    EXPECT_NEAR(rs.left_wave().head, -0.5 * (g - 1.0), 1e-13);

    // Cold gas at rest on both sides is a stationary contact, not a vacuum.
    const RiemannSolver contact(GasState{1.0, 0.0, 0.0}, GasState{2.0, 0.0, 0.0}, g);
    EXPECT_EQ(contact.star().p, 0.0);
    expect_state_eq(contact.sample(-1e-3), GasState{1.0, 0.0, 0.0});
    expect_state_eq(contact.sample(1e-3), GasState{2.0, 0.0, 0.0});
}

TEST(Riemann, InvalidInputThrows) {
    EXPECT_THROW(RiemannSolver(kSodLeft, kSodRight, 1.0), std::invalid_argument);
    EXPECT_THROW(RiemannSolver(kSodLeft, kSodRight, 0.5), std::invalid_argument);
    EXPECT_THROW(RiemannSolver(GasState{0.0, 0.0, 1.0}, kSodRight, 1.4), std::invalid_argument);
    EXPECT_THROW(RiemannSolver(kSodLeft, GasState{-1.0, 0.0, 0.1}, 1.4), std::invalid_argument);
    EXPECT_THROW(RiemannSolver(GasState{1.0, 0.0, -1.0}, kSodRight, 1.4), std::invalid_argument);
    EXPECT_THROW(RiemannSolver(kSodLeft, GasState{0.125, 0.0, -0.1}, 1.4), std::invalid_argument);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(RiemannSolver(GasState{1.0, nan, 1.0}, kSodRight, 1.4), std::invalid_argument);
    EXPECT_THROW(RiemannSolver(kSodLeft, kSodRight, nan), std::invalid_argument);
    // Vacuum generation: 2/(g-1) (c_L + c_R) = 5 * 2 * 0.748 = 7.48 <= u_R - u_L.
    EXPECT_THROW(RiemannSolver(GasState{1.0, -4.0, 0.4}, GasState{1.0, 4.0, 0.4}, 1.4),
                 std::invalid_argument);
    EXPECT_THROW(RiemannSolver(GasState{1.0, -1.0, 0.0}, GasState{1.0, 1.0, 0.0}, 1.4),
                 std::invalid_argument);
    const RiemannSolver rs(kSodLeft, kSodRight, 1.4);
    EXPECT_THROW(rs.at(0.0, -0.1), std::invalid_argument);
}

// Integrate the sampled Sod solution over [-1, 1] at t = 0.2. All waves stay
// inside the interval, so d/dt of each total equals the flux in at x = -1
// minus the flux out at x = 1, both evaluated on the constant initial states.
// Mass and energy fluxes vanish (u = 0 on both sides); momentum grows by
// (p_L - p_R) t = 0.18.
TEST(Riemann, SodSampledSolutionConserves) {
    for (double g : {1.4, 5.0 / 3.0}) {
        const RiemannSolver rs(kSodLeft, kSodRight, g);
        const double a = -1.0, b = 1.0, t = 0.2;
        ASSERT_GT(rs.left_wave().head * t, a);
        ASSERT_LT(rs.right_wave().head * t, b);

        // Trapezoid rule on 200001 points: each discontinuity costs at most
        // jump * dx / 2, i.e. a few 1e-6 here.
        const int n = 200001;
        const double dx = (b - a) / (n - 1);
        Conserved total{0.0, 0.0, 0.0};
        for (int i = 0; i < n; ++i) {
            const double w = (i == 0 || i == n - 1) ? 0.5 * dx : dx;
            const Conserved q = conserved(rs.at(a + i * dx, t), g);
            total.mass += w * q.mass;
            total.momentum += w * q.momentum;
            total.energy += w * q.energy;
        }

        const Conserved ql = conserved(kSodLeft, g), qr = conserved(kSodRight, g);
        const Conserved fl = flux(kSodLeft, g), fr = flux(kSodRight, g);
        const double x0 = 0.0;
        const Conserved expected{
            ql.mass * (x0 - a) + qr.mass * (b - x0) + t * (fl.mass - fr.mass),
            ql.momentum * (x0 - a) + qr.momentum * (b - x0) + t * (fl.momentum - fr.momentum),
            ql.energy * (x0 - a) + qr.energy * (b - x0) + t * (fl.energy - fr.energy)};
        EXPECT_NEAR(expected.momentum, 0.18, 1e-15); // (1 - 0.1) * 0.2

        const double tol = 2e-5;
        EXPECT_NEAR(total.mass, expected.mass, tol);
        EXPECT_NEAR(total.momentum, expected.momentum, tol);
        EXPECT_NEAR(total.energy, expected.energy, tol);
    }
}

} // namespace
