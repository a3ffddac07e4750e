// Magnetic field gradients and the per-particle MHD helpers (docs/design.md section 4,
// code units with magnetic pressure B^2/2, v_A^2 = B^2/rho).
//
//   // the gradient walk (physics/effects/mhd.hpp) sums dB^i/dx^j per particle:
//   auto g = physics::magnetic_gradient_tensor<2>(pairs, B, m, rho[i], omega[i]);
//   double a = physics::tp13_alpha_b(h, grad_b_norm, b_norm, alpha_min, alpha_max);
//   // grad_b_norm: g's Frobenius norm; b_norm: |B_i|
//
// magnetic_gradient (below) is the same sum over a raw neighbour list, kept as
// the tests' reference for it.
#pragma once

#include "physics/hydro.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace physics {

// The gradient of B in the difference form (Tricco & Price 2013):
//   dB^i/dx^j = -1/(Omega_a rho_a) sum_b m_b (B_a - B_b)^i d_j W_ab(h_a),
// its trace (the difference div B used by cleaning), its curl, and the
// symmetric div B used by the Borve et al. tensile correction:
//   div B_sym = rho_a sum_b m_b [B_a/(Omega_a rho_a^2) . grad W(h_a) + B_b/(Omega_b rho_b^2) . grad
//   W(h_b)].
struct MagneticGradient {
    double grad[3][3] = {}; // grad[i][j] = dB^i/dx^j (j < Dim)
    double div_diff = 0, div_sym = 0;
    double curl[3] = {};
    double frobenius() const {
        double s = 0;
        for (const auto& row : grad)
            for (double g : row)
                s += g * g;
        return std::sqrt(s);
    }
};

template <int Dim, class K>
MagneticGradient magnetic_gradient(std::size_t i, const std::uint32_t* nbr, std::size_t nn,
                                   const HydroInputs<Dim>& in) {
    const MhdInputs& mhd = *in.mhd;
    const double ha = in.h[i], hainv = 1.0 / ha;
    const double fnorm_a = K::template norm<Dim>() * ipow<Dim + 1>(hainv);
    const double rho_a = in.rho[i], omega_a = in.omega[i];
    const double Ba[3] = {mhd.B[0][i], mhd.B[1][i], mhd.B[2][i]};
    const double rsupport = K::radius;
    double g00 = 0, g01 = 0, g02 = 0, g10 = 0, g11 = 0, g12 = 0, g20 = 0, g21 = 0, g22 = 0;
    double sym_a = 0, sym_b = 0;
#pragma omp simd reduction(+ : g00, g01, g02, g10, g11, g12, g20, g21, g22, sym_a, sym_b)
    for (std::size_t k = 0; k < nn; ++k) {
        const std::uint32_t j = nbr[k];
        double dx[3] = {0, 0, 0}, r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            dx[d] = in.wrap.apply(in.x[d][i] - in.x[d][j], d);
            r2 += dx[d] * dx[d];
        }
        const double r = std::sqrt(r2);
        const double rinv = r > 0 ? 1.0 / r : 0.0;
        const double hbinv = 1.0 / in.h[j];
        const double qa = r * hainv, qb = r * hbinv;
        const double mb = in.m[j];
        // m_b F_a / r, so that m_b grad_a W_ab(h_a) = fa * dx.
        const double fa = qa < rsupport ? mb * fnorm_a * K::template dshape<Dim>(qa) * rinv : 0.0;
        const double fb = qb < rsupport ? mb * K::template norm<Dim>() * ipow<Dim + 1>(hbinv) *
                                              K::template dshape<Dim>(qb) * rinv
                                        : 0.0;
        const double dB0 = Ba[0] - mhd.B[0][j], dB1 = Ba[1] - mhd.B[1][j],
                     dB2 = Ba[2] - mhd.B[2][j];
        g00 += fa * dB0 * dx[0];
        g10 += fa * dB1 * dx[0];
        g20 += fa * dB2 * dx[0];
        g01 += fa * dB0 * dx[1];
        g11 += fa * dB1 * dx[1];
        g21 += fa * dB2 * dx[1];
        g02 += fa * dB0 * dx[2];
        g12 += fa * dB1 * dx[2];
        g22 += fa * dB2 * dx[2];
        const double Bb_dx = mhd.B[0][j] * dx[0] + mhd.B[1][j] * dx[1] + mhd.B[2][j] * dx[2];
        const double Ba_dx = Ba[0] * dx[0] + Ba[1] * dx[1] + Ba[2] * dx[2];
        sym_a += fa * Ba_dx;
        sym_b += fb * Bb_dx / (in.omega[j] * in.rho[j] * in.rho[j]);
    }
    const double s = -1.0 / (omega_a * rho_a);
    MagneticGradient g;
    const double raw[3][3] = {{g00, g01, g02}, {g10, g11, g12}, {g20, g21, g22}};
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < Dim; ++b)
            g.grad[a][b] = s * raw[a][b];
    g.div_diff = g.grad[0][0] + g.grad[1][1] + g.grad[2][2];
    g.curl[0] = g.grad[2][1] - g.grad[1][2];
    g.curl[1] = g.grad[0][2] - g.grad[2][0];
    g.curl[2] = g.grad[1][0] - g.grad[0][1];
    g.div_sym = rho_a * (sym_a / (omega_a * rho_a * rho_a) + sym_b);
    return g;
}

// What the cleaning subcycles read: the step's final state, with B = rho (B/rho)
// and the pseudo-time scalar psi of the subcycles.
template <int Dim>
struct SubcycleInputs {
    std::array<const double*, Dim> x{};
    const double *m = nullptr, *h = nullptr, *rho = nullptr, *omega = nullptr;
    const double *inv_h = nullptr, *inv_omega_rho2 = nullptr; // the density solve's
    std::array<const double*, 3> B_over_rho{};
    const double* psi = nullptr;
    PeriodicWrap<Dim> wrap;
};

// The difference div B of the force walk, -1/(Omega_a rho_a) sum_b m_b (B_a - B_b) . grad_a
// W_ab(h_a), from B/rho.
template <int Dim, class K>
double difference_div_b(std::size_t i, const std::uint32_t* nbr, std::size_t nn,
                        const SubcycleInputs<Dim>& in) {
    const double hainv = 1.0 / in.h[i];
    const double fnorm_a = K::template norm<Dim>() * ipow<Dim + 1>(hainv);
    const double rho_a = in.rho[i];
    const double Ba0 = rho_a * in.B_over_rho[0][i], Ba1 = rho_a * in.B_over_rho[1][i],
                 Ba2 = rho_a * in.B_over_rho[2][i];
    // The B/rho columns in local pointers: loaded through `in` inside the
    // loop, they keep GCC from vectorising it.
    const double *const b0 = in.B_over_rho[0], *const b1 = in.B_over_rho[1],
                        *const b2 = in.B_over_rho[2], *const m = in.m, *const rho = in.rho;
    double sum = 0;
#pragma omp simd reduction(+ : sum)
    for (std::size_t k = 0; k < nn; ++k) {
        const std::uint32_t j = nbr[k];
        double dx[3] = {0, 0, 0}, r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            dx[d] = in.wrap.apply(in.x[d][i] - in.x[d][j], d);
            r2 += dx[d] * dx[d];
        }
        const double r = std::sqrt(r2);
        const double rinv = r > 0 ? 1.0 / r : 0.0;
        const double qa = r * hainv;
        const double fa =
            qa < K::radius ? m[j] * fnorm_a * K::template dshape<Dim>(qa) * rinv : 0.0;
        const double rho_b = rho[j];
        const double dB0 = Ba0 - rho_b * b0[j];
        const double dB1 = Ba1 - rho_b * b1[j];
        const double dB2 = Ba2 - rho_b * b2[j];
        sum += fa * (dB0 * dx[0] + dB1 * dx[1] + dB2 * dx[2]);
    }
    return -sum / (in.omega[i] * rho_a);
}

// -(1/rho) grad psi in the form conjugate to the difference div B (the cleaning
// term of the force walk): -sum_b m_b [psi_a F_a/(Omega_a rho_a^2) + psi_b F_b/(Omega_b rho_b^2)]
// rhat, so that sum_a m_a [B_a . this_a + psi_a (-div B_a)/rho_a] = 0 pair by pair.
template <int Dim, class K>
std::array<double, 3> psi_gradient_over_rho(std::size_t i, const std::uint32_t* nbr, std::size_t nn,
                                            const SubcycleInputs<Dim>& in) {
    const double* const inv_h = in.inv_h;
    const double* const orho2 = in.inv_omega_rho2;
    const double *const m = in.m, *const psi = in.psi;
    const double hainv = inv_h[i];
    const double fnorm_a = K::template norm<Dim>() * ipow<Dim + 1>(hainv);
    const double psi_a_o = psi[i] * orho2[i];
    double g0 = 0, g1 = 0, g2 = 0;
#pragma omp simd reduction(+ : g0, g1, g2)
    for (std::size_t k = 0; k < nn; ++k) {
        const std::uint32_t j = nbr[k];
        double dx[3] = {0, 0, 0}, r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            dx[d] = in.wrap.apply(in.x[d][i] - in.x[d][j], d);
            r2 += dx[d] * dx[d];
        }
        const double r = std::sqrt(r2);
        const double rinv = r > 0 ? 1.0 / r : 0.0;
        const double hbinv = inv_h[j];
        const double qa = r * hainv, qb = r * hbinv;
        const double Fa = qa < K::radius ? fnorm_a * K::template dshape<Dim>(qa) : 0.0;
        const double Fb = qb < K::radius ? K::template norm<Dim>() * ipow<Dim + 1>(hbinv) *
                                               K::template dshape<Dim>(qb)
                                         : 0.0;
        const double psi_b_o = psi[j] * orho2[j];
        const double g = -m[j] * (psi_a_o * Fa + psi_b_o * Fb) * rinv;
        g0 += g * dx[0];
        g1 += g * dx[1];
        g2 += g * dx[2];
    }
    return {g0, g1, g2};
}

// Tricco & Price (2013): alpha_B = h |grad B| / |B|, clipped to [min, max].
// Scale free: no threshold on |B|; only |B| = 0 exactly falls back to min.
inline double tp13_alpha_b(double h, double grad_b_norm, double b_norm, double alpha_min,
                           double alpha_max) {
    if (!(b_norm > 0)) return alpha_min;
    return std::fmin(std::fmax(h * grad_b_norm / b_norm, alpha_min), alpha_max);
}

// The source of the Price & Monaghan (2005) switch: max(|div B|, |curl B|).
inline double pm05_source(double div_b, double curl_b_norm) {
    return std::fmax(std::fabs(div_b), curl_b_norm);
}

// Price & Monaghan (2005): d alpha_B/dt = S/sqrt(rho) - alpha_B/tau with
// S = pm05_source(div B, |curl B|), tau = h/(0.1 v_sig), integrated
// implicitly in the decay term over dt.
inline double pm05_alpha_b(double alpha_old, double dt, double h, double rho, double source_b,
                           double v_sig, double alpha_min, double alpha_max) {
    const double source = source_b / std::sqrt(rho);
    const double inv_tau = 0.1 * v_sig / h;
    const double a = (alpha_old + dt * source) / (1.0 + dt * inv_tau);
    return std::fmin(std::fmax(a, alpha_min), alpha_max);
}

// Borve et al. (2001) tensile correction weight: 1 for beta < 2, (10-beta)/8 up to 10, 0 above.
inline double borve_weight(double P, double B2) {
    if (!(B2 > 0)) return 0.0;
    const double beta = 2.0 * P / B2;
    return beta < 2.0 ? 1.0 : beta < 10.0 ? (10.0 - beta) / 8.0 : 0.0;
}

} // namespace physics
