// Cullen & Dehnen's (2010) neighbour sign ratio R, the one switch input that
// needs the neighbours' gradients (so the switch stage walks the halo for it).
//
//   double R = physics::cd10_sign_ratio<3, physics::CubicSpline>(i, nbr, x, h, m, rho_i, divv,
//   wrap); double xi = physics::cd10_limiter(div_v, R, shear2);
#pragma once

#include "physics/math.hpp"
#include "physics/periodic.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <span>

namespace physics {

// R_a = (1/rho_a) sum_b sign(div v_b) m_b W_ab(h_a), self term included.
template <int Dim, class K>
double cd10_sign_ratio(std::size_t i, std::span<const std::uint32_t> nbr,
                       const std::array<const double*, Dim>& x, const double* h, const double* m,
                       double rho_i, const double* div_v, const PeriodicWrap<Dim>& wrap) {
    const double hi = h[i], hinv = 1.0 / hi;
    const double rmax2 = K::radius * K::radius * hi * hi;
    auto sign = [](double s) { return s > 0 ? 1.0 : s < 0 ? -1.0 : 0.0; };
    // A masked vector loop: pairs outside h_i's support add an exact zero.
    double sum = 0;
    const std::uint32_t* nb = nbr.data();
    const std::size_t nn = nbr.size();
#pragma omp simd reduction(+ : sum)
    for (std::size_t k = 0; k < nn; ++k) {
        const std::uint32_t j = nb[k];
        double r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            const double dx = wrap.apply(x[d][i] - x[d][j], d);
            r2 += dx * dx;
        }
        const double w = K::template shape<Dim>(std::sqrt(r2) * hinv);
        sum += r2 < rmax2 ? sign(div_v[j]) * m[j] * w : 0.0;
    }
    const double s = sign(div_v[i]) * m[i] * K::template shape<Dim>(0.0) + sum;
    return s * K::template norm<Dim>() * ipow<Dim>(hinv) / rho_i;
}

} // namespace physics
