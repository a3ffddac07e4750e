// Magnetic field gradients and the per-particle MHD helpers (docs/design.md section 4,
// code units with magnetic pressure B^2/2, v_A^2 = B^2/rho).
//
//   // the gradient walk (physics/effects/mhd.hpp) sums dB^i/dx^j per particle:
//   auto g = physics::magnetic_gradient_tensor<2>(pairs, B, m, rho[i], omega[i]);
//   double a = physics::tp13_alpha_b(h, grad_b_norm, b_norm, alpha_min, alpha_max);
//   // grad_b_norm: g's Frobenius norm; b_norm: |B_i|
//
// The MHD pair terms of the shared force walk (physics/pair_term.hpp) follow:
// the Maxwell stress and induction, artificial resistivity and the cleaning force.
#pragma once

#include "physics/math.hpp"
#include "physics/pair_term.hpp"
#include "physics/periodic.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace physics {

// How the resistive signal speed is formed.
enum class ResistiveSignal {
    cross_velocity, // |v_ab x rhat| (Phantom)
    fast_speed      // mean fast speed + |v_ab . rhat| (ndspmhd)
};

// The ideal-MHD pair terms: the Maxwell stress (isotropic magnetic pressure
// and the anisotropic tension), the induction equation
//   d(B/rho)_a/dt = -1/(Omega_a rho_a^2) sum_b m_b v_ab (B_a.rhat) F_a,
// and both forms of div B as by-products (the cleaning source, the Borve correction).
struct MagneticForce {
    static constexpr PairOutputs outputs{
        .stress = true, .accel = true, .induction = true, .magnetic = true};
    Access access() const {
        return {{Field::B}, {Field::B}, {Field::acceleration, Field::dBrho_dt}};
    }
    struct Bound {
        const double *B0, *B1, *B2;
        struct A {
            double B[3], pressure; // B_a and the magnetic pressure B_a^2/2
        };
        A own(const PairOrigin& a) const {
            const std::size_t i = a.index;
            const double b0 = B0[i], b1 = B1[i], b2 = B2[i];
            return {{b0, b1, b2}, 0.5 * (b0 * b0 + b1 * b1 + b2 * b2)};
        }
        // own: [0] symmetric div B sum, [1] difference div B sum, [2..4] induction.
        [[gnu::always_inline]] PairSum<5> pair(const A& a, const Pair& p) const {
            const double Bb0 = p.B_b[0], Bb1 = p.B_b[1], Bb2 = p.B_b[2];
            const double B2b = Bb0 * Bb0 + Bb1 * Bb1 + Bb2 * Bb2;
            const double Ba_r = (a.B[0] * p.dx[0] + a.B[1] * p.dx[1] + a.B[2] * p.dx[2]) * p.rinv;
            const double Bb_r = (Bb0 * p.dx[0] + Bb1 * p.dx[1] + Bb2 * p.dx[2]) * p.rinv;
            const double sa = p.mb * Ba_r * p.Fa_o, sb = p.mb * Bb_r * p.Fb_o;
            PairSum<5> s;
            s.stress_a = a.pressure;
            s.stress_b = 0.5 * B2b;
            s.accel[0] = sa * a.B[0] + sb * Bb0; // all three components, in any dimension
            s.accel[1] = sa * a.B[1] + sb * Bb1;
            s.accel[2] = sa * a.B[2] + sb * Bb2;
            s.own[0] = sa + sb;
            s.own[1] = p.mb * (Ba_r - Bb_r) * p.Fa;
            const double ind = p.mb * Ba_r * p.Fa;
            s.own[2] = ind * p.dv[0];
            s.own[3] = ind * p.dv[1];
            s.own[4] = ind * p.dv[2];
            return s;
        }
        template <int Dim>
        void finish(const A&, const PairOrigin& a, const double* sums, HydroForce<Dim>& f) const {
            f.div_B_sym = a.rho * sums[0];
            f.div_B = -sums[1] / (a.omega * a.rho);
            for (int c = 0; c < 3; ++c)
                f.dBrho_dt[c] -= a.inv_omega_rho2 * sums[2 + c];
        }
    };
    Bound bind(const FieldView& v) const {
        return {v.halo(Field::B, 0), v.halo(Field::B, 1), v.halo(Field::B, 2)};
    }
};

// Artificial resistivity on all pairs (Price & Monaghan 2005; Tricco & Price 2013):
// d(B/rho)_a/dt += C (B_a - B_b), du_a/dt -= C |B_a - B_b|^2 / 2, with
// C = 1/2 alpha_B,ab v_sig^B m_b [F_a/(Omega_a rho_a^2) + F_b/(Omega_b rho_b^2)].
struct ArtificialResistivity {
    ResistiveSignal signal = ResistiveSignal::cross_velocity;
    static constexpr PairOutputs outputs{.dudt = true, .induction = true, .magnetic = true};
    Access access() const {
        const FieldSet reads{Field::alpha_B, Field::B, Field::signal_speed};
        return {reads, reads, {Field::dBrho_dt}};
    }
    struct Bound {
        const double *alpha_B, *B0, *B1, *B2, *vw;
        double cross; // 1: |v_ab x rhat|, 0: the fast speed (a double: a bool read in the loop
                      // stops it vectorising)
        struct A {
            double alpha_B, B[3], vw;
        };
        A own(const PairOrigin& a) const {
            const std::size_t i = a.index;
            return {alpha_B[i], {B0[i], B1[i], B2[i]}, vw[i]};
        }
        [[gnu::always_inline]] PairSum<0> pair(const A& a, const Pair& p) const {
            const std::size_t b = p.b;
            // Both forms, then a select: a branch here would stop the loop vectorising.
            const double cx = p.dv[1] * p.dx[2] - p.dv[2] * p.dx[1];
            const double cy = p.dv[2] * p.dx[0] - p.dv[0] * p.dx[2];
            const double cz = p.dv[0] * p.dx[1] - p.dv[1] * p.dx[0];
            const double v_cross = std::sqrt(cx * cx + cy * cy + cz * cz) * p.rinv;
            const double v_fast = 0.5 * (a.vw + p.vw_b) + std::fabs(p.vdotr);
            const double vsig = cross > 0.5 ? v_cross : v_fast;
            const double C = 0.25 * (a.alpha_B + alpha_B[b]) * vsig * p.mb * (p.Fa_o + p.Fb_o);
            return field_diffusion(C, a.B, p);
        }
        template <int Dim>
        void finish(const A&, const PairOrigin&, const double*, HydroForce<Dim>&) const {}
    };
    Bound bind(const FieldView& v) const {
        return {v.halo(Field::alpha_B),      v.halo(Field::B, 0),
                v.halo(Field::B, 1),         v.halo(Field::B, 2),
                v.halo(Field::signal_speed), signal == ResistiveSignal::cross_velocity ? 1.0 : 0.0};
    }
};

// The cleaning field's force on B/rho, -(1/rho) grad psi in the form conjugate
// to the difference div B: -sum_b m_b [psi_a F_a/(Omega_a rho_a^2) + psi_b F_b/(Omega_b rho_b^2)]
// rhat, psi = c_h (psi/c_h), c_h = f v_fast.
struct CleaningForce {
    double clean_factor = 1.0;
    static constexpr PairOutputs outputs{.induction = true, .magnetic = true};
    Access access() const {
        const FieldSet reads{Field::psi_ch_pred, Field::signal_speed};
        return {reads, reads, {Field::dBrho_dt}};
    }
    struct Bound {
        const double *psi_ch, *vw;
        double f;
        struct A {
            double psi_o; // psi_a / (Omega_a rho_a^2)
        };
        A own(const PairOrigin& a) const {
            return {f * vw[a.index] * psi_ch[a.index] * a.inv_omega_rho2};
        }
        [[gnu::always_inline]] PairSum<0> pair(const A& a, const Pair& p) const {
            const double psi_b = f * p.vw_b * psi_ch[p.b];
            const double g = -p.mb * (a.psi_o * p.Fa + psi_b * p.Fb_o) * p.rinv;
            PairSum<0> s;
            s.dBrho_dt[0] = g * p.dx[0];
            s.dBrho_dt[1] = g * p.dx[1];
            s.dBrho_dt[2] = g * p.dx[2];
            return s;
        }
        template <int Dim>
        void finish(const A&, const PairOrigin&, const double*, HydroForce<Dim>&) const {}
    };
    Bound bind(const FieldView& v) const {
        return {v.halo(Field::psi_ch_pred), v.halo(Field::signal_speed), clean_factor};
    }
};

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
