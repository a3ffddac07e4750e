// Kernel normalisation, central values and derivatives (DESIGN section 4).
#include "physics/kernels.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

namespace {

// 10-point Gauss-Legendre on each half-unit interval: the kernels are
// piecewise polynomials with knots at multiples of 1/2, so this is exact to
// round-off (degree <= 19 per piece).
double integrate_pieces(double R, auto&& f) {
    static constexpr std::array<double, 5> x = {0.1488743389816312, 0.4333953941292472,
                                                0.6794095682990244, 0.8650633666889845,
                                                0.9739065285171717};
    static constexpr std::array<double, 5> w = {0.2955242247147529, 0.2692667193099963,
                                                0.2190863625159820, 0.1494513491505806,
                                                0.0666713443086881};
    double total = 0;
    for (double a = 0; a < R - 1e-12; a += 0.5) {
        const double mid = a + 0.25, half = 0.25;
        for (int k = 0; k < 5; ++k)
            total += half * w[k] * (f(mid + half * x[k]) + f(mid - half * x[k]));
    }
    return total;
}

template <class K, int Dim>
double normalisation() {
    constexpr double pi = std::numbers::pi;
    return integrate_pieces(K::radius, [](double q) {
        const double shell = Dim == 1 ? 2.0 : Dim == 2 ? 2.0 * pi * q : 4.0 * pi * q * q;
        return shell * K::template W<Dim>(q, 1.0);
    });
}

template <class K>
class KernelTest : public ::testing::Test {};
using Kernels =
    ::testing::Types<physics::CubicSpline, physics::QuarticSpline, physics::QuinticSpline,
                     physics::WendlandC2, physics::WendlandC4, physics::WendlandC6>;
TYPED_TEST_SUITE(KernelTest, Kernels);

TYPED_TEST(KernelTest, NormalisedInOneTwoThreeDimensions) {
    EXPECT_NEAR((normalisation<TypeParam, 1>()), 1.0, 1e-10);
    EXPECT_NEAR((normalisation<TypeParam, 2>()), 1.0, 1e-10);
    EXPECT_NEAR((normalisation<TypeParam, 3>()), 1.0, 1e-10);
}

TYPED_TEST(KernelTest, ScalesAsHToTheMinusD) {
    // W(r, h) = h^-d W(r/h, 1): a kernel of twice the width is 2^d lower.
    EXPECT_NEAR((TypeParam::template W<3>(0.6, 2.0)), (TypeParam::template W<3>(0.3, 1.0)) / 8.0,
                1e-15);
    EXPECT_NEAR((normalisation<TypeParam, 2>()), 1.0, 1e-10);
}

TYPED_TEST(KernelTest, CompactSupportAndSmoothEdge) {
    using K = TypeParam;
    EXPECT_EQ((K::template W<3>(K::radius, 1.0)), 0.0);
    EXPECT_EQ((K::template W<3>(K::radius * 1.01, 1.0)), 0.0);
    EXPECT_EQ((K::template F<3>(K::radius * 1.01, 1.0)), 0.0);
    EXPECT_GT((K::template W<3>(0.0, 1.0)), 0.0);
    EXPECT_EQ((K::template F<3>(0.0, 1.0)), 0.0); // flat at the centre
}

TYPED_TEST(KernelTest, DerivativeMatchesFiniteDifferences) {
    using K = TypeParam;
    const double h = 0.7, eps = 1e-6;
    for (double q = 0.05; q < K::radius; q += 0.0731) {
        const double r = q * h;
        const double fd1 =
            (K::template W<1>(r + eps, h) - K::template W<1>(r - eps, h)) / (2 * eps);
        const double fd3 =
            (K::template W<3>(r + eps, h) - K::template W<3>(r - eps, h)) / (2 * eps);
        EXPECT_NEAR((K::template F<1>(r, h)), fd1, 1e-7 * (1 + std::fabs(fd1))) << "q = " << q;
        EXPECT_NEAR((K::template F<3>(r, h)), fd3, 1e-7 * (1 + std::fabs(fd3))) << "q = " << q;
        const double fdh =
            (K::template W<3>(r, h + eps) - K::template W<3>(r, h - eps)) / (2 * eps);
        EXPECT_NEAR((K::template dW_dh<3>(r, h)), fdh, 1e-7 * (1 + std::fabs(fdh))) << "q = " << q;
    }
}

TEST(Kernels, CentralValues) {
    constexpr double pi = std::numbers::pi;
    // w(0) for the unnormalised shapes, and W(0, 1) = C_d w(0).
    EXPECT_DOUBLE_EQ(physics::CubicSpline::w(0.0), 1.0);
    EXPECT_DOUBLE_EQ(physics::CubicSpline::W<3>(0.0, 1.0), 1.0 / pi);
    EXPECT_DOUBLE_EQ(physics::CubicSpline::W<1>(0.0, 1.0), 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(physics::QuarticSpline::w(0.0), 230.0 / 16.0);
    EXPECT_DOUBLE_EQ(physics::QuinticSpline::w(0.0), 66.0);
    EXPECT_DOUBLE_EQ(physics::WendlandC2::W<3>(0.0, 1.0), 21.0 / (16.0 * pi));
}

TEST(Kernels, SelectedByName) {
    EXPECT_EQ(physics::kernel_name(physics::kernel_from_name("quintic")), "quintic");
    EXPECT_EQ(physics::kernel_radius(physics::kernel_from_name("wendland-c4")), 2.0);
    EXPECT_EQ(physics::kernel_default_hfact(physics::kernel_from_name("cubic")), 1.2);
    try {
        physics::kernel_from_name("gaussian");
        FAIL() << "an unknown kernel must throw";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("--kernel"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("wendland-c6"), std::string::npos);
    }
}

} // namespace
