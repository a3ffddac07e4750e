// physics/gradients.hpp: Cullen & Dehnen's matrix-corrected gradients are exact
// for linear fields on any particle arrangement, so on a random cloud with
// random masses, a general (non-symmetric) velocity gradient and an
// acceleration gradient, div v, d(div v)/dt and S:S must come out to round-off.
// A kernel-weighted sum without the correction is off by tens of per cent
// here; a wrong inverse, sign or component is off by O(1). Linear exactness
// holds for any pair weights, so a nonlinear flow is also checked against
// the definition summed here from the kernel itself: that catches a missing
// mass or a wrong kernel gradient. (The three outputs are invariant under
// transposing grad v, so a transposed product would pass both.)
#include "physics/gradients.hpp"
#include "physics/kernels.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <vector>

namespace {

template <int Dim>
struct LinearFlow {
    using Mat = Eigen::Matrix<double, Dim, Dim>;
    Mat A, B; // grad v and grad a
    std::array<std::vector<double>, Dim> x;
    std::array<std::vector<double>, 3> v, a;
    std::vector<double> m, h;
    std::vector<std::uint32_t> nbr;
};

// N particles uniformly at random in [-1, 1]^Dim; particle 0 at the origin,
// h = 0.35 everywhere (support 0.7), every other particle listed as a neighbour of 0.
template <int Dim>
LinearFlow<Dim> random_linear_flow(std::size_t N, unsigned seed) {
    LinearFlow<Dim> f;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), mass(0.5, 2.0);
    for (int r = 0; r < Dim; ++r)
        for (int c = 0; c < Dim; ++c) {
            f.A(r, c) = 3.0 * u(rng);
            f.B(r, c) = 10.0 * u(rng);
        }
    for (auto& c : f.x)
        c.resize(N);
    for (auto& c : f.v)
        c.assign(N, 0.0);
    for (auto& c : f.a)
        c.assign(N, 0.0);
    for (std::size_t k = 0; k < N; ++k) {
        for (int d = 0; d < Dim; ++d)
            f.x[d][k] = k == 0 ? 0.0 : u(rng);
        f.m.push_back(mass(rng));
        f.h.push_back(0.35);
        if (k > 0) f.nbr.push_back(static_cast<std::uint32_t>(k));
    }
    const double v0[3] = {0.3, -0.7, 1.1}, a0[3] = {-2.0, 0.5, 4.0};
    for (std::size_t k = 0; k < N; ++k)
        for (int r = 0; r < Dim; ++r) {
            double vr = v0[r], ar = a0[r];
            for (int c = 0; c < Dim; ++c) {
                vr += f.A(r, c) * f.x[c][k];
                ar += f.B(r, c) * f.x[c][k];
            }
            f.v[r][k] = vr;
            f.a[r][k] = ar;
        }
    return f;
}

template <int Dim>
void expect_exact_on_random_cloud(std::size_t N, unsigned seed) {
    const auto f = random_linear_flow<Dim>(N, seed);
    std::array<const double*, Dim> x;
    for (int d = 0; d < Dim; ++d)
        x[d] = f.x[d].data();
    physics::KernelPairs<Dim> pairs;
    physics::gather_kernel_pairs<Dim, physics::CubicSpline>(0, f.nbr, x, f.h.data(),
                                                            physics::PeriodicWrap<Dim>{}, pairs);
    ASSERT_GT(pairs.count, 3u * Dim);     // a well-conditioned T
    ASSERT_LT(pairs.count, f.nbr.size()); // the support cuts the cloud
    const std::array<const double*, 3> v{f.v[0].data(), f.v[1].data(), f.v[2].data()};
    const std::array<const double*, 3> a{f.a[0].data(), f.a[1].data(), f.a[2].data()};
    const auto g = physics::corrected_velocity_gradients<Dim>(pairs, v, a, f.m.data());

    using Mat = typename LinearFlow<Dim>::Mat;
    const double div = f.A.trace();
    const double rate = f.B.trace() - (f.A * f.A).trace();
    const Mat S = 0.5 * (f.A + f.A.transpose()) - (div / Dim) * Mat::Identity();
    const double shear2 = S.squaredNorm();
    // Scales: |A| ~ 3, |B| ~ 10; round-off in sums of ~100 terms and one 3 x 3 inverse.
    EXPECT_NEAR(g.div_v, div, 1e-11 * 3.0 * Dim);
    EXPECT_NEAR(g.ddivv_dt, rate, 1e-11 * 30.0 * Dim * Dim);
    EXPECT_NEAR(g.shear2, shear2, 1e-11 * 10.0 * Dim * Dim);
    if constexpr (Dim > 1) {
        EXPECT_GT(shear2, 0.1); // the test has a shear to find
    }
}

TEST(CorrectedVelocityGradients, ExactForALinearFlowOnARandomCloud1D) {
    for (unsigned seed = 1; seed <= 5; ++seed)
        expect_exact_on_random_cloud<1>(60, seed);
}

TEST(CorrectedVelocityGradients, ExactForALinearFlowOnARandomCloud2D) {
    for (unsigned seed = 1; seed <= 5; ++seed)
        expect_exact_on_random_cloud<2>(400, seed);
}

TEST(CorrectedVelocityGradients, ExactForALinearFlowOnARandomCloud3D) {
    for (unsigned seed = 1; seed <= 5; ++seed)
        expect_exact_on_random_cloud<3>(3000, seed);
}

// A quadratic flow (no longer exact): the outputs equal D T^{-1}, with
// D = sum_b m_b (v_b - v_a) grad W_ab(h_a)^T and T likewise for x, summed
// here straight from CubicSpline::F, masses included.
TEST(CorrectedVelocityGradients, EqualTheDefinitionForANonlinearFlow3D) {
    using Mat = Eigen::Matrix3d;
    auto f = random_linear_flow<3>(3000, 7);
    for (std::size_t k = 0; k < f.m.size(); ++k) { // curvature: v_0 += 4 x_1^2, a_2 += 5 x_0 x_1
        f.v[0][k] += 4.0 * f.x[1][k] * f.x[1][k];
        f.a[2][k] += 5.0 * f.x[0][k] * f.x[1][k];
    }
    Mat T = Mat::Zero(), Dv = Mat::Zero(), Da = Mat::Zero();
    for (const std::uint32_t j : f.nbr) {
        Eigen::Vector3d dx, dv, da; // b - a, with a = particle 0
        for (int d = 0; d < 3; ++d) {
            dx[d] = f.x[d][j] - f.x[d][0];
            dv[d] = f.v[d][j] - f.v[d][0];
            da[d] = f.a[d][j] - f.a[d][0];
        }
        const double r = dx.norm();
        if (r >= 2.0 * f.h[0]) continue;
        const Eigen::Vector3d gradW =
            -physics::CubicSpline::F<3>(r, f.h[0]) / r * dx; // grad_a W_ab
        T += f.m[j] * dx * gradW.transpose();
        Dv += f.m[j] * dv * gradW.transpose();
        Da += f.m[j] * da * gradW.transpose();
    }
    const Mat gv = Dv * T.inverse(), ga = Da * T.inverse();
    const double div = gv.trace(), rate = ga.trace() - (gv * gv).trace();
    const Mat S = 0.5 * (gv + gv.transpose()) - (div / 3.0) * Mat::Identity();

    std::array<const double*, 3> x{f.x[0].data(), f.x[1].data(), f.x[2].data()};
    physics::KernelPairs<3> pairs;
    physics::gather_kernel_pairs<3, physics::CubicSpline>(0, f.nbr, x, f.h.data(),
                                                          physics::PeriodicWrap<3>{}, pairs);
    const auto g = physics::corrected_velocity_gradients<3>(
        pairs, {f.v[0].data(), f.v[1].data(), f.v[2].data()},
        {f.a[0].data(), f.a[1].data(), f.a[2].data()}, f.m.data());
    // The curvature moves the estimates away from the linear part's values...
    EXPECT_GT(std::fabs(rate - (f.B.trace() - (f.A * f.A).trace())), 1e-3);
    // ... and the engine's sums follow the definition to round-off.
    EXPECT_NEAR(g.div_v, div, 1e-11 * (1.0 + std::fabs(div)));
    EXPECT_NEAR(g.ddivv_dt, rate, 1e-10 * (1.0 + std::fabs(rate)));
    EXPECT_NEAR(g.shear2, S.squaredNorm(), 1e-10 * (1.0 + S.squaredNorm()));
}

// Fewer than Dim independent separations: T is singular and the walk gives no signal.
TEST(CorrectedVelocityGradients, GivesNoSignalWhenTheNeighboursAreCollinear) {
    std::array<std::vector<double>, 3> xs;
    std::vector<double> m, h;
    std::vector<std::uint32_t> nbr;
    for (int k = 0; k < 9; ++k) { // a line through the origin along (1, 1, 1)
        const double s = 0.1 * (k - 4);
        for (auto& c : xs)
            c.push_back(s);
        m.push_back(1.0);
        h.push_back(0.5);
        if (k != 4) nbr.push_back(static_cast<std::uint32_t>(k));
    }
    std::vector<double> vx(9), zero(9, 0.0);
    for (int k = 0; k < 9; ++k)
        vx[k] = 2.0 * xs[0][k];
    const std::array<const double*, 3> x{xs[0].data(), xs[1].data(), xs[2].data()};
    physics::KernelPairs<3> pairs;
    physics::gather_kernel_pairs<3, physics::CubicSpline>(4, nbr, x, h.data(),
                                                          physics::PeriodicWrap<3>{}, pairs);
    ASSERT_EQ(pairs.count, 8u);
    const auto g =
        physics::corrected_velocity_gradients<3>(pairs, {vx.data(), zero.data(), zero.data()},
                                                 {zero.data(), zero.data(), zero.data()}, m.data());
    EXPECT_EQ(g.div_v, 0.0);
    EXPECT_EQ(g.ddivv_dt, 0.0);
    EXPECT_EQ(g.shear2, 0.0);
}

} // namespace
