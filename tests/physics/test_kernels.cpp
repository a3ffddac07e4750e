// Kernel normalisation, central values and derivatives (docs/design.md section 4).
#include "physics/kernels.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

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

// gamma_K = H / (2 sigma) with sigma^2 = (1/D) int r^2 W dV, H = radius * h (h = 1):
// the second moment is computed here from the kernel itself (exact Gauss-Legendre on
// the polynomial pieces), so a wrong entry in the kernel_gamma table fails.
template <class K, int Dim>
double gamma_from_moment() {
    constexpr double pi = std::numbers::pi;
    const double second_moment = integrate_pieces(K::radius, [](double q) {
        const double shell = Dim == 1 ? 2.0 : Dim == 2 ? 2.0 * pi * q : 4.0 * pi * q * q;
        return shell * q * q * K::template W<Dim>(q, 1.0);
    });
    return K::radius / (2.0 * std::sqrt(second_moment / Dim));
}

TYPED_TEST(KernelTest, GammaIsSupportOverTwoSigma) {
    const physics::AnyKernel k = TypeParam{};
    EXPECT_NEAR(physics::kernel_gamma(k, 1), (gamma_from_moment<TypeParam, 1>()), 1e-11);
    EXPECT_NEAR(physics::kernel_gamma(k, 2), (gamma_from_moment<TypeParam, 2>()), 1e-11);
    EXPECT_NEAR(physics::kernel_gamma(k, 3), (gamma_from_moment<TypeParam, 3>()), 1e-11);
    EXPECT_THROW(physics::kernel_gamma(k, 4), std::invalid_argument);
}

// The H/h column of Dehnen & Aly (2012), MNRAS 425, 1068, Table 1 (six digits).
TEST(Kernels, GammaMatchesDehnenAly2012) {
    using physics::kernel_gamma;
    const auto k = [](const char* name) { return physics::kernel_from_name(name); };
    EXPECT_NEAR(kernel_gamma(k("cubic"), 1), 1.732051, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("cubic"), 2), 1.778002, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("cubic"), 3), 1.825742, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("quartic"), 1), 1.936492, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("quartic"), 2), 1.977173, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("quartic"), 3), 2.018932, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("quintic"), 1), 2.121321, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("quintic"), 2), 2.158131, 2e-6);
    EXPECT_NEAR(kernel_gamma(k("quintic"), 3), 2.195775, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("wendland-c2"), 2), 1.897367, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("wendland-c2"), 3), 1.936492, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("wendland-c4"), 2), 2.171239, 3e-6);
    EXPECT_NEAR(kernel_gamma(k("wendland-c4"), 3), 2.207940, 1e-6);
    EXPECT_NEAR(kernel_gamma(k("wendland-c6"), 2), 2.415230, 2e-6);
    EXPECT_NEAR(kernel_gamma(k("wendland-c6"), 3), 2.449490, 1e-6);
}

// Integral of W(r, h) over all space at h = 0.37, done in r (not q): Gauss-Legendre on
// each interval [k h/2, (k+1) h/2], where the kernels' polynomial pieces join, so the
// quadrature is exact to round-off; 1D over the line, 2D and 3D in radial shells.
template <class K, int Dim>
double normalisation_in_r(double h) {
    static constexpr std::array<double, 5> x = {0.1488743389816312, 0.4333953941292472,
                                                0.6794095682990244, 0.8650633666889845,
                                                0.9739065285171717};
    static constexpr std::array<double, 5> w = {0.2955242247147529, 0.2692667193099963,
                                                0.2190863625159820, 0.1494513491505806,
                                                0.0666713443086881};
    constexpr double pi = std::numbers::pi;
    auto f = [h](double r) {
        const double shell = Dim == 1 ? 2.0 : Dim == 2 ? 2.0 * pi * r : 4.0 * pi * r * r;
        return shell * K::template W<Dim>(r, h);
    };
    const int pieces = static_cast<int>(std::lround(2.0 * K::radius));
    double total = 0;
    for (int k = 0; k < pieces; ++k) {
        const double a = 0.5 * h * k, b = 0.5 * h * (k + 1);
        const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
        for (int j = 0; j < 5; ++j)
            total += half * w[j] * (f(mid + half * x[j]) + f(mid - half * x[j]));
    }
    return total;
}

TYPED_TEST(KernelTest, NormalisedAtNonUnitSmoothingLength) {
    EXPECT_NEAR((normalisation_in_r<TypeParam, 1>(0.37)), 1.0, 1e-12);
    EXPECT_NEAR((normalisation_in_r<TypeParam, 2>(0.37)), 1.0, 1e-12);
    EXPECT_NEAR((normalisation_in_r<TypeParam, 3>(0.37)), 1.0, 1e-12);
    // Nothing outside the support radius R h.
    EXPECT_EQ((TypeParam::template W<2>(TypeParam::radius * 0.37 * (1 + 1e-12), 0.37)), 0.0);
}

// W(r, h) at h != 1 against the published normalisations, written out by hand.
// M4, M5, M6 (Monaghan 1992 form, support 2h, 2.5h, 3h): sigma_1D, sigma_2D, sigma_3D from
// Price (2012), JCP 231, 759, table 1:
//   M4: 2/3, 10/(7 pi), 1/pi;  w(q) = (2-q)^3/4 - (1-q)^3, w(0) = 1, w(1) = 1/4, w(3/2) = 1/32.
//   M5: 1/24, 96/(1199 pi), 1/(20 pi);  w = (5/2-q)^4 - 5 (3/2-q)^4 + 10 (1/2-q)^4,
//       w(0) = 625/16 - 405/16 + 10/16 = 230/16, w(1/2) = 16 - 5 = 11, w(3/2) = 1.
//   M6: 1/120, 7/(478 pi), 1/(120 pi);  w = (3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5,
//       w(0) = 243 - 192 + 15 = 66, w(1) = 32 - 6 = 26, w(2) = 1.
// Wendland (Dehnen & Aly 2012, MNRAS 425, 1068, table 1), in s = r/H with H = 2h, so the
// 1D, 2D, 3D constants C/H^d become C/(2h), C/(4h^2), C/(8h^3):
//   C2: 5/4 (1-s)^3 (1+3s) in 1D; 7/pi, 21/(2 pi) times (1-s)^4 (1+4s) in 2D, 3D.
//   C4: 3/2 in 1D; 9/pi, 495/(32 pi) in 2D, 3D.   C6: 55/32 in 1D; 78/(7 pi), 1365/(64 pi).
//   All have w(0) = 1; C2 at s = 1/2: 3D (1/2)^4 * 3 = 3/16, 1D (1/2)^3 * 5/2 = 5/16.
TEST(Kernels, PublishedValuesAtNonUnitH) {
    // Off-centre values go through r/h, (2 - q)^n, ...: relative 1e-13, not 4 ulp.
#define EXPECT_REL(a, b) EXPECT_NEAR((a), (b), 1e-13 * std::fabs(b))
    using namespace physics;
    constexpr double pi = std::numbers::pi;
    const double h = 0.37, h2 = h * h, h3 = h2 * h;
    // M4
    EXPECT_DOUBLE_EQ(CubicSpline::W<1>(0.0, h), 2.0 / (3.0 * h));
    EXPECT_DOUBLE_EQ(CubicSpline::W<2>(0.0, h), 10.0 / (7.0 * pi * h2));
    EXPECT_DOUBLE_EQ(CubicSpline::W<3>(0.0, h), 1.0 / (pi * h3));
    EXPECT_REL(CubicSpline::W<3>(h, h), 1.0 / (4.0 * pi * h3));
    EXPECT_REL(CubicSpline::W<1>(1.5 * h, h), 2.0 / 3.0 / 32.0 / h);
    EXPECT_REL(CubicSpline::W<2>(1.5 * h, h), 10.0 / (7.0 * pi * h2) / 32.0);
    // M5
    EXPECT_DOUBLE_EQ(QuarticSpline::W<1>(0.0, h), 230.0 / (16.0 * 24.0 * h));
    EXPECT_DOUBLE_EQ(QuarticSpline::W<2>(0.0, h), 96.0 * 230.0 / (16.0 * 1199.0 * pi * h2));
    EXPECT_DOUBLE_EQ(QuarticSpline::W<3>(0.0, h), 230.0 / (16.0 * 20.0 * pi * h3));
    EXPECT_REL(QuarticSpline::W<3>(0.5 * h, h), 11.0 / (20.0 * pi * h3));
    EXPECT_REL(QuarticSpline::W<1>(1.5 * h, h), 1.0 / (24.0 * h));
    // M6
    EXPECT_DOUBLE_EQ(QuinticSpline::W<1>(0.0, h), 66.0 / (120.0 * h));
    EXPECT_DOUBLE_EQ(QuinticSpline::W<2>(0.0, h), 66.0 * 7.0 / (478.0 * pi * h2));
    EXPECT_DOUBLE_EQ(QuinticSpline::W<3>(0.0, h), 66.0 / (120.0 * pi * h3));
    EXPECT_REL(QuinticSpline::W<3>(h, h), 26.0 / (120.0 * pi * h3));
    EXPECT_REL(QuinticSpline::W<2>(2.0 * h, h), 7.0 / (478.0 * pi * h2));
    // Wendland C2, C4, C6 (support 2h)
    EXPECT_DOUBLE_EQ(WendlandC2::W<1>(0.0, h), 5.0 / (8.0 * h));
    EXPECT_DOUBLE_EQ(WendlandC2::W<2>(0.0, h), 7.0 / (4.0 * pi * h2));
    EXPECT_DOUBLE_EQ(WendlandC2::W<3>(0.0, h), 21.0 / (16.0 * pi * h3));
    EXPECT_REL(WendlandC2::W<3>(h, h), 21.0 / (16.0 * pi * h3) * 3.0 / 16.0);
    EXPECT_REL(WendlandC2::W<1>(h, h), 5.0 / (8.0 * h) * 5.0 / 16.0);
    EXPECT_DOUBLE_EQ(WendlandC4::W<1>(0.0, h), 3.0 / (4.0 * h));
    EXPECT_DOUBLE_EQ(WendlandC4::W<2>(0.0, h), 9.0 / (4.0 * pi * h2));
    EXPECT_DOUBLE_EQ(WendlandC4::W<3>(0.0, h), 495.0 / (256.0 * pi * h3));
    EXPECT_DOUBLE_EQ(WendlandC6::W<1>(0.0, h), 55.0 / (64.0 * h));
    EXPECT_DOUBLE_EQ(WendlandC6::W<2>(0.0, h), 78.0 / (28.0 * pi * h2));
    EXPECT_DOUBLE_EQ(WendlandC6::W<3>(0.0, h), 1365.0 / (512.0 * pi * h3));
#undef EXPECT_REL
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
