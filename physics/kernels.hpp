// SPH smoothing kernels W(r, h) = C_d h^-d w(q), q = r/h, support radius R h.
//
//   physics::CubicSpline k;
//   double w = k.W<3>(r, h);       // kernel value
//   double f = k.F<3>(r, h);       // grad_a W_ab = rhat_ab * F, F <= 0
//   physics::AnyKernel any = physics::kernel_from_name("quintic");
//   std::visit([](auto kern) { /* templated stage on decltype(kern) */ }, any);
//
// Each kernel is a small literal type with static members so that stages can
// be instantiated per kernel (std::visit once per stage, not per pair) and the
// inner loops vectorise.
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

namespace physics {

namespace detail {
constexpr double pos(double x) {
    return x > 0.0 ? x : 0.0;
}
constexpr double pow_n(double x, int n) {
    double r = 1.0;
    for (int i = 0; i < n; ++i)
        r *= x;
    return r;
}
} // namespace detail

// CRTP base: derived kernels give radius, default hfact, shape w(q), dw/dq and
// the normalisation per dimension; the base adds the dimensional forms.
template <class Derived>
struct KernelBase {
    template <int Dim>
    static double norm_h(double h) {
        return Derived::template norm<Dim>() / detail::pow_n(h, Dim);
    }
    // Shape w(q) and dw/dq; only the Wendland family differs in 1D.
    template <int Dim>
    static double shape(double q) {
        return Derived::w(q);
    }
    template <int Dim>
    static double dshape(double q) {
        return Derived::dw(q);
    }
    template <int Dim>
    static double W(double r, double h) {
        return norm_h<Dim>(h) * Derived::template shape<Dim>(r / h);
    }
    // Radial derivative dW/dr (<= 0): grad_a W_ab = rhat_ab * F.
    template <int Dim>
    static double F(double r, double h) {
        return norm_h<Dim>(h) / h * Derived::template dshape<Dim>(r / h);
    }
    // dW/dh at fixed r, for the grad-h term.
    template <int Dim>
    static double dW_dh(double r, double h) {
        const double q = r / h;
        return -norm_h<Dim>(h) / h *
               (Dim * Derived::template shape<Dim>(q) + q * Derived::template dshape<Dim>(q));
    }
};

// Cubic M4 B-spline (Monaghan & Lattanzio 1985).
struct CubicSpline : KernelBase<CubicSpline> {
    static constexpr const char* name = "cubic";
    static constexpr double radius = 2.0;
    static constexpr double hfact = 1.2;
    static double w(double q) {
        using detail::pos;
        const double a = pos(2.0 - q), b = pos(1.0 - q);
        return 0.25 * a * a * a - b * b * b;
    }
    static double dw(double q) {
        using detail::pos;
        const double a = pos(2.0 - q), b = pos(1.0 - q);
        return -0.75 * a * a + 3.0 * b * b;
    }
    template <int Dim>
    static constexpr double norm() {
        constexpr double pi = std::numbers::pi;
        return Dim == 1 ? 2.0 / 3.0 : Dim == 2 ? 10.0 / (7.0 * pi) : 1.0 / pi;
    }
    // H / (2 sigma), see kernel_gamma below.
    template <int Dim>
    static constexpr double gamma() {
        return Dim == 1 ? 1.732050807569 : Dim == 2 ? 1.778001778003 : 1.825741858351;
    }
};

// Quartic M5 B-spline.
struct QuarticSpline : KernelBase<QuarticSpline> {
    static constexpr const char* name = "quartic";
    static constexpr double radius = 2.5;
    static constexpr double hfact = 1.1;
    static double w(double q) {
        using detail::pos;
        const double a = pos(2.5 - q), b = pos(1.5 - q), c = pos(0.5 - q);
        const double a2 = a * a, b2 = b * b, c2 = c * c;
        return a2 * a2 - 5.0 * b2 * b2 + 10.0 * c2 * c2;
    }
    static double dw(double q) {
        using detail::pos;
        const double a = pos(2.5 - q), b = pos(1.5 - q), c = pos(0.5 - q);
        return -4.0 * a * a * a + 20.0 * b * b * b - 40.0 * c * c * c;
    }
    template <int Dim>
    static constexpr double norm() {
        constexpr double pi = std::numbers::pi;
        return Dim == 1 ? 1.0 / 24.0 : Dim == 2 ? 96.0 / (1199.0 * pi) : 1.0 / (20.0 * pi);
    }
    template <int Dim>
    static constexpr double gamma() {
        return Dim == 1 ? 1.936491673104 : Dim == 2 ? 1.977172731308 : 2.018932132718;
    }
};

// Quintic M6 B-spline.
struct QuinticSpline : KernelBase<QuinticSpline> {
    static constexpr const char* name = "quintic";
    static constexpr double radius = 3.0;
    static constexpr double hfact = 1.0;
    static double w(double q) {
        using detail::pos;
        const double a = pos(3.0 - q), b = pos(2.0 - q), c = pos(1.0 - q);
        const double a2 = a * a, b2 = b * b, c2 = c * c;
        return a2 * a2 * a - 6.0 * b2 * b2 * b + 15.0 * c2 * c2 * c;
    }
    static double dw(double q) {
        using detail::pos;
        const double a = pos(3.0 - q), b = pos(2.0 - q), c = pos(1.0 - q);
        const double a2 = a * a, b2 = b * b, c2 = c * c;
        return -5.0 * a2 * a2 + 30.0 * b2 * b2 - 75.0 * c2 * c2;
    }
    template <int Dim>
    static constexpr double norm() {
        constexpr double pi = std::numbers::pi;
        return Dim == 1 ? 1.0 / 120.0 : Dim == 2 ? 7.0 / (478.0 * pi) : 1.0 / (120.0 * pi);
    }
    template <int Dim>
    static constexpr double gamma() {
        return Dim == 1 ? 2.121320343560 : Dim == 2 ? 2.158129829143 : 2.195775164134;
    }
};

// Wendland kernels (Wendland 1995; Dehnen & Aly 2012), support 2h, written in
// s = q/2 in [0, 1]. 1D uses the 1D Wendland functions, 2D and 3D share theirs.
template <int Order>
struct Wendland : KernelBase<Wendland<Order>> {
    static_assert(Order == 2 || Order == 4 || Order == 6);
    static constexpr const char* name = Order == 2   ? "wendland-c2"
                                        : Order == 4 ? "wendland-c4"
                                                     : "wendland-c6";
    static constexpr double radius = 2.0;
    static constexpr double hfact = Order == 2 ? 1.3 : Order == 4 ? 1.5 : 1.6;

    static double w_multi(double q) {
        const double s = q * 0.5, t = detail::pos(1.0 - s);
        if constexpr (Order == 2)
            return detail::pow_n(t, 4) * (1.0 + 4.0 * s);
        else if constexpr (Order == 4)
            return detail::pow_n(t, 6) * (1.0 + 6.0 * s + 35.0 / 3.0 * s * s);
        else
            return detail::pow_n(t, 8) * (1.0 + 8.0 * s + 25.0 * s * s + 32.0 * s * s * s);
    }
    // d/dq = (1/2) d/ds.
    static double dw_multi(double q) {
        const double s = q * 0.5, t = detail::pos(1.0 - s);
        if constexpr (Order == 2)
            return 0.5 * (-20.0 * s * detail::pow_n(t, 3));
        else if constexpr (Order == 4)
            return 0.5 * (-56.0 / 3.0 * s * (1.0 + 5.0 * s) * detail::pow_n(t, 5));
        else
            return 0.5 * (-22.0 * s * (1.0 + 7.0 * s + 16.0 * s * s) * detail::pow_n(t, 7));
    }
    static double w_1d(double q) {
        const double s = q * 0.5, t = detail::pos(1.0 - s);
        if constexpr (Order == 2)
            return detail::pow_n(t, 3) * (1.0 + 3.0 * s);
        else if constexpr (Order == 4)
            return detail::pow_n(t, 5) * (1.0 + 5.0 * s + 8.0 * s * s);
        else
            return detail::pow_n(t, 7) * (1.0 + 7.0 * s + 19.0 * s * s + 21.0 * s * s * s);
    }
    static double dw_1d(double q) {
        const double s = q * 0.5, t = detail::pos(1.0 - s);
        if constexpr (Order == 2)
            return 0.5 * (-12.0 * s * t * t);
        else if constexpr (Order == 4)
            return 0.5 * (-14.0 * s * (1.0 + 4.0 * s) * detail::pow_n(t, 4));
        else
            return 0.5 * (-6.0 * s * (3.0 + 18.0 * s + 35.0 * s * s) * detail::pow_n(t, 6));
    }

    // Normalisation in units of h (support H = 2h, hence the 2^-d).
    template <int Dim>
    static constexpr double norm() {
        constexpr double pi = std::numbers::pi;
        if constexpr (Dim == 1)
            return (Order == 2 ? 5.0 / 4.0 : Order == 4 ? 1.5 : 55.0 / 32.0) / 2.0;
        else if constexpr (Dim == 2)
            return (Order == 2 ? 7.0 / pi : Order == 4 ? 9.0 / pi : 78.0 / (7.0 * pi)) / 4.0;
        else
            return (Order == 2   ? 21.0 / (2.0 * pi)
                    : Order == 4 ? 495.0 / (32.0 * pi)
                                 : 1365.0 / (64.0 * pi)) /
                   8.0;
    }
    // 1D from the 1D Wendland functions (which Dehnen & Aly 2012 do not list).
    template <int Dim>
    static constexpr double gamma() {
        constexpr std::array<std::array<double, 3>, 3> table{{
            {1.620185174602, 1.897366596101, 1.936491673104}, // C2
            {1.936491673104, 2.171240593367, 2.207940216582}, // C4
            {2.207940216582, 2.415229457698, 2.449489742783}, // C6
        }};
        return table[Order / 2 - 1][Dim - 1];
    }

    // 1D has its own Wendland functions; 2D and 3D share theirs.
    template <int Dim>
    static double shape(double q) {
        if constexpr (Dim == 1)
            return w_1d(q);
        else
            return w_multi(q);
    }
    template <int Dim>
    static double dshape(double q) {
        if constexpr (Dim == 1)
            return dw_1d(q);
        else
            return dw_multi(q);
    }
};

using WendlandC2 = Wendland<2>;
using WendlandC4 = Wendland<4>;
using WendlandC6 = Wendland<6>;

using AnyKernel =
    std::variant<CubicSpline, QuarticSpline, QuinticSpline, WendlandC2, WendlandC4, WendlandC6>;

inline constexpr std::string_view kernel_names =
    "cubic, quartic, quintic, wendland-c2, wendland-c4, wendland-c6";

// Throws std::invalid_argument naming the allowed values.
inline AnyKernel kernel_from_name(std::string_view name) {
    if (name == "cubic" || name == "m4") return CubicSpline{};
    if (name == "quartic" || name == "m5") return QuarticSpline{};
    if (name == "quintic" || name == "m6") return QuinticSpline{};
    if (name == "wendland-c2" || name == "c2") return WendlandC2{};
    if (name == "wendland-c4" || name == "c4") return WendlandC4{};
    if (name == "wendland-c6" || name == "c6") return WendlandC6{};
    throw std::invalid_argument("--kernel: unknown kernel '" + std::string(name) +
                                "'; allowed: " + std::string(kernel_names));
}

inline double kernel_radius(const AnyKernel& k) {
    return std::visit([](auto kern) { return decltype(kern)::radius; }, k);
}
inline double kernel_default_hfact(const AnyKernel& k) {
    return std::visit([](auto kern) { return decltype(kern)::hfact; }, k);
}
inline std::string kernel_name(const AnyKernel& k) {
    return std::visit([](auto kern) { return std::string(decltype(kern)::name); }, k);
}

// gamma_K = H / (2 sigma): the support radius H = kernel_radius * h over
// twice the kernel's standard deviation, sigma^2 = (1/D) int r^2 W dV. SWIFT
// (after Dehnen & Aly 2012, Table 1) stores h_swift = 2 sigma = H / gamma_K;
// yt reads the support radius H. Throws std::invalid_argument for dim not 1-3.
inline double kernel_gamma(const AnyKernel& k, int dim) {
    if (dim < 1 || dim > 3)
        throw std::invalid_argument("kernel_gamma: dimension must be 1, 2 or 3, not " +
                                    std::to_string(dim));
    return std::visit(
        [dim](auto kern) {
            using K = decltype(kern);
            return dim == 1   ? K::template gamma<1>()
                   : dim == 2 ? K::template gamma<2>()
                              : K::template gamma<3>();
        },
        k);
}

} // namespace physics
