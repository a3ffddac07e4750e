// Minimum-image separation in a box periodic along any subset of axes.
//
//   physics::PeriodicWrap<2> wrap({1.0, 0.0});   // periodic in x only
//   double dx = wrap.apply(xa - xb, 0);
#pragma once

#include <array>
#include <limits>

namespace physics {

template <int Dim>
struct PeriodicWrap {
    std::array<double, Dim> length{}; // 0 on a non-periodic axis
    std::array<double, Dim> half{};

    PeriodicWrap() { half.fill(std::numeric_limits<double>::infinity()); }
    explicit PeriodicWrap(const std::array<double, Dim>& period) : length(period) {
        for (int d = 0; d < Dim; ++d)
            half[d] = period[d] > 0 ? 0.5 * period[d] : std::numeric_limits<double>::infinity();
    }
    // Branch-free so that neighbour loops vectorise; valid while |dx| < 1.5 L.
    double apply(double dx, int d) const {
        return dx -
               length[d] * (static_cast<double>(dx > half[d]) - static_cast<double>(dx < -half[d]));
    }
};

} // namespace physics
