// Small numerical helpers shared by the per-particle kernels.
#pragma once

namespace physics {

// x^N for a compile-time N, as plain multiplications (vectorises, unlike pow).
template <int N>
constexpr double ipow(double x) {
    double r = 1.0;
    for (int k = 0; k < N; ++k)
        r *= x;
    return r;
}

} // namespace physics
