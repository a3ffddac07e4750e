// Density and smoothing length by Newton-Raphson on
// f(h) = m (hfact/h)^d - rho_sum(h), with a bisection fallback, and the grad-h
// term Omega = 1 - (dh/drho) sum_b m_b dW_ab/dh (docs/design.md section 4).
//
//   auto r = physics::solve_density<3, physics::CubicSpline>(
//       i, neighbours, n_neigh, in, h_guess, params, r2_scratch);
#pragma once

#include "physics/periodic.hpp"

#include <cmath>
#include <cstdint>

namespace physics {

template <int Dim>
struct DensityInputs {
    const double* x[Dim];
    const double* m;
    PeriodicWrap<Dim> wrap;
};

struct DensityParams {
    double hfact = 1.2;
    double tolerance = 1e-4; // relative change in h
    int max_newton = 30;
    double h_max = 0; // largest h the cached neighbour list supports
};

struct DensityResult {
    double h = 0, rho = 0, omega = 1;
    int evaluations = 0;
    bool converged = false;
    bool bisected = false;  // Newton-Raphson failed and the bisection fallback ran
    bool h_limited = false; // the solution wanted h > h_max: the list must grow
};

namespace detail {
template <int Dim>
double pow_dim(double x) {
    double r = x;
    for (int d = 1; d < Dim; ++d)
        r *= x;
    return r;
}
} // namespace detail

// Squared separations of i to its neighbours, computed once per solve.
template <int Dim>
void neighbour_r2(std::size_t i, const std::uint32_t* nbr, std::size_t nn,
                  const DensityInputs<Dim>& in, double* r2) {
#pragma omp simd
    for (std::size_t k = 0; k < nn; ++k) {
        const std::uint32_t j = nbr[k];
        double s = 0;
        for (int d = 0; d < Dim; ++d) {
            const double dx = in.wrap.apply(in.x[d][i] - in.x[d][j], d);
            s += dx * dx;
        }
        r2[k] = s;
    }
}

// rho_sum(h) and d rho_sum / dh, self term included.
template <int Dim, class K>
void density_sum(double h, double m_self, const std::uint32_t* nbr, std::size_t nn,
                 const double* mass, const double* r2, double& rho, double& drho_dh) {
    const double hinv = 1.0 / h;
    const double norm = K::template norm<Dim>() * detail::pow_dim<Dim>(hinv);
    const double rmax2 = K::radius * K::radius * h * h;
    double s = 0, ds = 0;
#pragma omp simd reduction(+ : s, ds)
    for (std::size_t k = 0; k < nn; ++k) {
        const double mj = r2[k] < rmax2 ? mass[nbr[k]] : 0.0;
        const double q = std::sqrt(r2[k]) * hinv;
        const double w = K::template shape<Dim>(q);
        const double dw = K::template dshape<Dim>(q);
        s += mj * w;
        ds += mj * (Dim * w + q * dw);
    }
    const double w0 = K::template shape<Dim>(0.0);
    rho = norm * (s + m_self * w0);
    drho_dh = -norm * hinv * (ds + m_self * Dim * w0);
}

template <int Dim, class K>
DensityResult solve_density(std::size_t i, const std::uint32_t* nbr, std::size_t nn,
                            const DensityInputs<Dim>& in, double h_guess, const DensityParams& p,
                            double* r2) {
    neighbour_r2<Dim>(i, nbr, nn, in, r2);
    const double m = in.m[i];
    const double mh = m * detail::pow_dim<Dim>(p.hfact);
    auto f_of = [&](double h, double& rho, double& drho) {
        density_sum<Dim, K>(h, m, nbr, nn, in.m, r2, rho, drho);
        return mh / detail::pow_dim<Dim>(h) - rho;
    };

    DensityResult res;
    double h = std::fmin(h_guess, p.h_max);
    double rho = 0, drho = 0;
    // Newton-Raphson, each step clamped to +-20 %.
    for (int it = 0; it < p.max_newton; ++it) {
        const double f = f_of(h, rho, drho);
        ++res.evaluations;
        const double fprime = -Dim * mh / detail::pow_dim<Dim>(h) / h - drho;
        // f' >= 0: rho falls faster than m (hfact/h)^d as h grows (a particle at
        // the edge of a dense clump, its kernel reaching into the void). Newton
        // then points the wrong way, and stepping up blindly walks h to the
        // list's limit every time; the bisection brackets the root instead.
        if (!(fprime < 0)) break;
        double h_new = h - f / fprime;
        h_new = std::fmin(std::fmax(h_new, 0.8 * h), 1.2 * h);
        if (std::fabs(h_new - h) < p.tolerance * h) {
            res.converged = true;
            break;
        }
        if (h_new > p.h_max) {
            if (h >= p.h_max) { // wants more than the list holds
                res.h_limited = true;
                break;
            }
            h_new = p.h_max;
        }
        h = h_new;
    }
    if (!res.converged && !res.h_limited) {
        // Bisection on a bracket [lo, hi] with f(lo) > 0 > f(hi). As h -> 0
        // only the self term is left, f -> m (hfact^d - W(0) h^d) / h^d > 0,
        // so the lower end is found within 60 halvings unless the inputs are
        // broken (NaN): then the solve fails and the caller stops the run,
        // naming the particle.
        res.bisected = true;
        double lo = h, hi = h;
        for (int halvings = 0; !(f_of(lo, rho, drho) >= 0); ++halvings, lo *= 0.5) {
            ++res.evaluations;
            if (halvings == 60) {
                res.h = h;
                return res; // converged = false
            }
        }
        while (f_of(hi, rho, drho) > 0 && hi < p.h_max)
            hi = std::fmin(hi * 1.5, p.h_max), ++res.evaluations;
        const double f_hi = f_of(hi, rho, drho);
        if (f_hi > 0) res.h_limited = true;
        if (!(f_hi > 0) && !(f_hi <= 0)) { // NaN: no bracket to bisect
            res.h = h;
            return res;
        }
        while (!res.h_limited && hi - lo > p.tolerance * lo) {
            const double mid = 0.5 * (lo + hi);
            (f_of(mid, rho, drho) > 0 ? lo : hi) = mid;
            ++res.evaluations;
        }
        h = 0.5 * (lo + hi);
        f_of(h, rho, drho);
        res.converged = !res.h_limited;
    }
    res.rho = rho;
    // Omega = 1 - (dh/drho) drho_sum/dh with dh/drho = -h/(d rho).
    res.omega = 1.0 + h / (Dim * rho) * drho;
    // Reset h from rho so that rho(h) and rho_sum agree exactly.
    res.h = p.hfact * std::pow(m / rho, 1.0 / Dim);
    // An h the list cannot hold is returned 20 % above the list's limit, so
    // that the rebuild before the rerun searches further even with no skin
    // (the search radius is R h (1 + skin)); the rerun then solves afresh.
    if (res.h_limited) res.h = 1.2 * p.h_max;
    return res;
}

} // namespace physics
