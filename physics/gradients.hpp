// Gradient estimates over one particle's kernel pairs (physics/effect.hpp's
// KernelPairs): the shared gradient walk computes the pairs once per particle
// and every term the scene asks for sums over them. Pure functions: no
// threads, no blocks.
//
//   physics::KernelPairs<3> pairs;
//   physics::gather_kernel_pairs<3, physics::CubicSpline>(i, nbr, x, h, wrap, pairs);
//   double div_v = physics::velocity_divergence(pairs, v, m, rho[i], omega[i]);
#pragma once

#include "physics/effect.hpp"
#include "physics/math.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <span>

namespace physics {

// Neighbours of i inside R h_i, in list order, with dx = x_i - x_j and
// dw = F(r, h_i) / r.
template <int Dim, class K>
void gather_kernel_pairs(std::size_t i, std::span<const std::uint32_t> nbr,
                         const std::array<const double*, Dim>& x, const double* h,
                         const PeriodicWrap<Dim>& wrap, KernelPairs<Dim>& out) {
    const double hi = h[i], hinv = 1.0 / hi;
    const double fnorm = K::template norm<Dim>() * ipow<Dim + 1>(hinv);
    const double rmax2 = K::radius * K::radius * hi * hi;
    const std::size_t nn = nbr.size();
    if (out.j.size() < nn) out.resize(nn);
    out.i = i;
    // Separations of every listed neighbour (vectorised), then the ones inside
    // R h_i in list order, then their kernel gradients (vectorised).
    for (int d = 0; d < Dim; ++d) {
        double* dx = out.dx[d].data();
        const double* xd = x[d];
        const double xi = xd[i];
#pragma omp simd
        for (std::size_t k = 0; k < nn; ++k)
            dx[k] = wrap.apply(xi - xd[nbr[k]], d);
    }
    double* r2 = out.dw.data();
#pragma omp simd
    for (std::size_t k = 0; k < nn; ++k) {
        double s = 0;
        for (int d = 0; d < Dim; ++d)
            s += out.dx[d][k] * out.dx[d][k];
        r2[k] = s;
    }
    std::size_t n = 0;
    for (std::size_t k = 0; k < nn; ++k)
        if (r2[k] < rmax2 && r2[k] > 0) {
            out.j[n] = nbr[k];
            for (int d = 0; d < Dim; ++d)
                out.dx[d][n] = out.dx[d][k];
            r2[n] = r2[k];
            ++n;
        }
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
        const double r = std::sqrt(r2[k]);
        r2[k] = fnorm * K::template dshape<Dim>(r * hinv) / r;
    }
    out.count = n;
}

// div v_a = -1/(Omega_a rho_a) sum_b m_b v_ab . grad_a W_ab(h_a).
template <int Dim>
double velocity_divergence(const KernelPairs<Dim>& p, const std::array<const double*, 3>& v,
                           const double* m, double rho_i, double omega_i) {
    const std::size_t i = p.i;
    double s = 0;
#pragma omp simd reduction(+ : s)
    for (std::size_t k = 0; k < p.count; ++k) {
        const std::uint32_t j = p.j[k];
        double vdotr = 0;
        for (int d = 0; d < Dim; ++d)
            vdotr += (v[d][i] - v[d][j]) * p.dx[d][k];
        s += m[j] * p.dw[k] * vdotr;
    }
    return -s / (omega_i * rho_i);
}

struct CorrectedVelocityGradients {
    double div_v = 0;    // tr(grad v)
    double ddivv_dt = 0; // d(div v)/dt = tr(grad a) - tr(grad v grad v)
    double shear2 = 0;   // S:S, S the trace-free symmetric part of grad v
};

// Cullen & Dehnen (2010): grad v = D T^{-1} with D_ij = sum_b m_b (v_b - v_a)_i d_j W_ab(h_a)
// and T_ij = sum_b m_b (x_b - x_a)_i d_j W_ab(h_a): exact for linear fields on any
// particle arrangement. accel: the last force evaluation's acceleration.
template <int Dim>
CorrectedVelocityGradients
corrected_velocity_gradients(const KernelPairs<Dim>& p, const std::array<const double*, 3>& v,
                             const std::array<const double*, 3>& accel, const double* m) {
    using Mat = Eigen::Matrix<double, Dim, Dim>;
    const std::size_t i = p.i;
    Mat T = Mat::Zero(), Dv = Mat::Zero(), Da = Mat::Zero();
    for (std::size_t k = 0; k < p.count; ++k) {
        const std::uint32_t j = p.j[k];
        // (x_b - x_a)_i d_j W = -dx_i dx_j F / r.
        const double f = -m[j] * p.dw[k];
        for (int a = 0; a < Dim; ++a) {
            const double dv = v[a][i] - v[a][j];
            const double da = accel[a][i] - accel[a][j];
            for (int b = 0; b < Dim; ++b) {
                const double fx = f * p.dx[b][k];
                T(a, b) += fx * p.dx[a][k];
                Dv(a, b) += fx * dv;
                Da(a, b) += fx * da;
            }
        }
    }
    Mat Tinv = Mat::Zero();
    bool invertible = false;
    double det = 0;
    T.computeInverseAndDetWithCheck(Tinv, det, invertible);
    CorrectedVelocityGradients g;
    if (!invertible || !std::isfinite(det)) return g; // too few neighbours: no signal
    const Mat gv = Dv * Tinv, ga = Da * Tinv;
    g.div_v = gv.trace();
    g.ddivv_dt = ga.trace() - (gv * gv).trace();
    const Mat S = 0.5 * (gv + gv.transpose()) - (g.div_v / Dim) * Mat::Identity();
    g.shear2 = S.squaredNorm();
    return g;
}

struct EnergyGradient {
    double grad_u_norm = 0;
    double laplacian_u = 0;
};

// grad u_a = -1/(Omega_a rho_a) sum_b m_b (u_a - u_b) grad_a W_ab(h_a);
// lap u_a = 2 sum_b (m_b/rho_b) (u_a - u_b) F_ab / r_ab (Brookshaw 1985).
template <int Dim>
EnergyGradient energy_gradient(const KernelPairs<Dim>& p, const double* u, const double* m,
                               const double* rho, double omega_i) {
    const std::size_t i = p.i;
    double g[Dim] = {}, lap = 0;
    for (std::size_t k = 0; k < p.count; ++k) {
        const std::uint32_t j = p.j[k];
        const double du = u[i] - u[j];
        for (int d = 0; d < Dim; ++d)
            g[d] += m[j] * du * p.dw[k] * p.dx[d][k];
        lap += 2.0 * m[j] / rho[j] * du * p.dw[k];
    }
    const double s = 1.0 / (omega_i * rho[i]);
    EnergyGradient e;
    double g2 = 0;
    for (double c : g)
        g2 += c * s * c * s;
    e.grad_u_norm = std::sqrt(g2);
    e.laplacian_u = lap;
    return e;
}

// dB^a/dx^b = -1/(Omega_i rho_i) sum_j m_j (B_i - B_j)^a d_b W_ij(h_i) (Tricco & Price 2013).
template <int Dim>
std::array<std::array<double, 3>, 3>
magnetic_gradient_tensor(const KernelPairs<Dim>& p, const std::array<const double*, 3>& B,
                         const double* m, double rho_i, double omega_i) {
    const std::size_t i = p.i;
    const double Bi0 = B[0][i], Bi1 = B[1][i], Bi2 = B[2][i];
    double g00 = 0, g01 = 0, g02 = 0, g10 = 0, g11 = 0, g12 = 0, g20 = 0, g21 = 0, g22 = 0;
#pragma omp simd reduction(+ : g00, g01, g02, g10, g11, g12, g20, g21, g22)
    for (std::size_t k = 0; k < p.count; ++k) {
        const std::uint32_t j = p.j[k];
        const double f = m[j] * p.dw[k];
        const double d0 = f * (Bi0 - B[0][j]), d1 = f * (Bi1 - B[1][j]), d2 = f * (Bi2 - B[2][j]);
        const double x0 = p.dx[0][k];
        g00 += d0 * x0, g10 += d1 * x0, g20 += d2 * x0;
        if constexpr (Dim > 1) {
            const double x1 = p.dx[1][k];
            g01 += d0 * x1, g11 += d1 * x1, g21 += d2 * x1;
        }
        if constexpr (Dim > 2) {
            const double x2 = p.dx[2][k];
            g02 += d0 * x2, g12 += d1 * x2, g22 += d2 * x2;
        }
    }
    const double s = -1.0 / (omega_i * rho_i);
    return {
        {{s * g00, s * g01, s * g02}, {s * g10, s * g11, s * g12}, {s * g20, s * g21, s * g22}}};
}

} // namespace physics
