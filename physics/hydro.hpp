// Hydrodynamic derivatives in gather form: velocity gradients, and the
// momentum and energy equations with artificial viscosity and conductivity
// (Monaghan 1997 signal-velocity form; Price 2008 conductivity). docs/design.md
// section 4. Each function computes particle i's outputs from its neighbour
// list and read-only fields; it knows nothing about threads or blocks.
//
//   physics::HydroInputs<3> in{...};
//   auto out = physics::hydro_force<3, physics::CubicSpline, true, true>(i, nbr, nn, in);
#pragma once

#include "physics/math.hpp"
#include "physics/periodic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace physics {

// How the resistive signal speed is formed.
enum class ResistiveSignal {
    cross_velocity, // |v_ab x rhat| (Phantom)
    fast_speed      // mean fast speed + |v_ab . rhat| (ndspmhd)
};

// Magnetic inputs, present only in MHD scenes. B always has three components.
struct MhdInputs {
    const double* B[3] = {};
    const double* psi_ch = nullptr;       // psi / c_h (zeros when cleaning is off)
    const double* alpha_B = nullptr;      // resistivity parameter per particle
    const double* signal_speed = nullptr; // sqrt(c_s^2 + B^2/rho)
    double clean_factor = 1.0;            // c_h = f sqrt(c_s^2 + v_A^2)
    ResistiveSignal signal = ResistiveSignal::cross_velocity;
};

template <int Dim>
struct HydroInputs {
    const double* x[Dim];
    const double* v[3] = {}; // predicted velocities at the force time (3 in MHD)
    const double* m;
    const double* h;
    const double* rho;
    const double* omega;
    const double* inv_h;          // 1 / h
    const double* inv_omega_rho2; // 1 / (Omega rho^2)
    const double* P;
    const double* cs;
    const double* u = nullptr;       // adiabatic runs only
    const double* alpha;             // viscosity parameter per particle
    const double* alpha_u = nullptr; // conductivity parameter, if conduction is on
    double beta = 2.0;
    PeriodicWrap<Dim> wrap;
    const MhdInputs* mhd = nullptr;
};

// Minimum-image x_i - x_j into dx; returns |dx|^2.
template <int Dim>
double separation(const HydroInputs<Dim>& in, std::size_t i, std::size_t j, double (&dx)[Dim]) {
    double r2 = 0;
    for (int d = 0; d < Dim; ++d) {
        dx[d] = in.wrap.apply(in.x[d][i] - in.x[d][j], d);
        r2 += dx[d] * dx[d];
    }
    return r2;
}

template <int Dim>
struct VelocityGradient {
    double div_v = 0;
    double curl_v[3] = {0, 0, 0}; // z only in 2D
};

// div v_a = -1/(Omega_a rho_a) sum_b m_b v_ab . grad_a W_ab(h_a)
// curl v_a = 1/(Omega_a rho_a) sum_b m_b v_ab x grad_a W_ab(h_a)
template <int Dim, class K>
VelocityGradient<Dim> velocity_gradient(std::size_t i, const std::uint32_t* nbr, std::size_t nn,
                                        const HydroInputs<Dim>& in) {
    const double hi = in.h[i], hinv = 1.0 / hi;
    const double fnorm = K::template norm<Dim>() * ipow<Dim + 1>(hinv);
    const double rmax2 = K::radius * K::radius * hi * hi;
    double div = 0, cx = 0, cy = 0, cz = 0;
#pragma omp simd reduction(+ : div, cx, cy, cz)
    for (std::size_t k = 0; k < nn; ++k) {
        const std::uint32_t j = nbr[k];
        double dx[Dim], dv[Dim], r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            dx[d] = in.wrap.apply(in.x[d][i] - in.x[d][j], d);
            dv[d] = in.v[d][i] - in.v[d][j];
            r2 += dx[d] * dx[d];
        }
        const double r = std::sqrt(r2);
        const double f = r2 < rmax2 && r > 0
                             ? in.m[j] * fnorm * K::template dshape<Dim>(r * hinv) / r
                             : 0.0; // m_b F_ab / r: grad W = dx * F / r
        double vdotr = 0;
        for (int d = 0; d < Dim; ++d)
            vdotr += dv[d] * dx[d];
        div += f * vdotr;
        if constexpr (Dim == 2) cz += f * (dv[0] * dx[1] - dv[1] * dx[0]);
        if constexpr (Dim == 3) {
            cx += f * (dv[1] * dx[2] - dv[2] * dx[1]);
            cy += f * (dv[2] * dx[0] - dv[0] * dx[2]);
            cz += f * (dv[0] * dx[1] - dv[1] * dx[0]);
        }
    }
    const double s = 1.0 / (in.omega[i] * in.rho[i]);
    VelocityGradient<Dim> g;
    g.div_v = -s * div;
    g.curl_v[0] = s * cx;
    g.curl_v[1] = s * cy;
    g.curl_v[2] = s * cz;
    return g;
}

// Which pair terms the shared force walk evaluates, set by the scene's effects.
struct ForceWalkOptions {
    bool energy = false;     // du/dt (adiabatic equation of state)
    bool conduction = false; // artificial conductivity (needs energy)
    bool mhd = false;        // Maxwell stress, induction, resistivity
    bool cleaning = false;   // psi terms of divergence cleaning (needs mhd)
    double beta = 2.0;       // quadratic viscosity term
    double clean_factor = 1.0;
    ResistiveSignal signal = ResistiveSignal::cross_velocity;
};

template <int Dim>
struct HydroForce {
    double a[3] = {0, 0, 0}; // Dim components in hydro, 3 in MHD
    double dudt = 0;
    double vsig_max = 0;            // for the Courant condition
    double dBrho_dt[3] = {0, 0, 0}; // d(B/rho)/dt, MHD only
    // By-products of the same walk, for own-particle terms:
    double div_v = 0; // -1/(Omega_a rho_a) sum_b m_b v_ab . grad_a W_ab(h_a)
    double div_B = 0; // difference form, -1/(Omega_a rho_a) sum_b m_b B_ab . grad_a W_ab(h_a)
    double div_B_sym =
        0; // rho_a sum_b m_b [B_a F_a/(Omega_a rho_a^2) + B_b F_b/(Omega_b rho_b^2)].rhat
};

// Momentum and energy equations, each side with its own h, Omega (docs/design.md
// section 4; Price 2012, JCP 231, 759):
//   dv_a/dt = -sum_b m_b [P*_a/(Omega_a rho_a^2) F_a + P*_b/(Omega_b rho_b^2) F_b] rhat
//             + sum_b m_b [B_a (B_a.rhat) F_a/(Omega_a rho_a^2) + B_b (B_b.rhat) F_b/(Omega_b
//             rho_b^2)]
//             + viscosity                         (P* = P + B^2/2 in MHD)
//   du_a/dt =  P_a/(Omega_a rho_a^2) sum_b m_b v_ab.rhat F_a + viscous, conductive, resistive
//   heating d(B/rho)_a/dt = -1/(Omega_a rho_a^2) sum_b m_b v_ab (B_a.rhat) F_a
//             + resistivity - sum_b m_b [psi_a F_a/(Omega_a rho_a^2) + psi_b F_b/(Omega_b rho_b^2)]
//             rhat
// Viscosity (approaching pairs): q_a = -1/2 rho_a v_sig,a v_ab.rhat with
// v_sig,a = alpha_a v_w,a - beta v_ab.rhat, v_w = sqrt(c_s^2 + v_A^2).
// Conductivity on all pairs with v_sig^u = sqrt(|P_a - P_b| / rho_bar) (Price 2008).
// Resistivity on all pairs: d(B/rho)_a/dt += C (B_a - B_b), du_a/dt -= C |B_a - B_b|^2 / 2 with
// C = 1/2 alpha_B,ab v_sig^B m_b [F_a/(Omega_a rho_a^2) + F_b/(Omega_b rho_b^2)].
// The walk also sums div v and both forms of div B (by-products for the
// own-particle terms: the Borve tensile correction, the cleaning equation).
// Cleaning: the psi terms are evaluated only when Cleaning is set; the
// cleaning wave's timestep limit is the cleaning effect's own.
template <int Dim, class K, bool Adiabatic, bool Conduction, bool Mhd = false, bool Cleaning = Mhd>
HydroForce<Dim> hydro_force(std::size_t i, const std::uint32_t* nbr, std::size_t nn,
                            const HydroInputs<Dim>& in) {
    constexpr int VDim = Mhd ? 3 : Dim; // velocity components
    // The per-particle factors (1/h, 1/(Omega rho^2), the fast speed) come
    // precomputed: a division or square root per pair costs more than a load.
    const double hainv = in.inv_h[i];
    const double fnorm_a = K::template norm<Dim>() * ipow<Dim + 1>(hainv);
    const double rho_a = in.rho[i], omega_a = in.omega[i], orho2_a = in.inv_omega_rho2[i];
    const double Pa_term = in.P[i] * orho2_a;
    const double ca = in.cs[i], alpha_a = in.alpha[i];
    const double beta = in.beta;
    const double rsupport = K::radius;
    // Magnetic state of particle a (zeros in hydro).
    double Ba[3] = {0, 0, 0}, B2a = 0, psi_a = 0, alphaB_a = 0, clean_f = 0;
    const MhdInputs* mhd = in.mhd;
    bool cross_signal = true;
    if constexpr (Mhd) {
        for (int c = 0; c < 3; ++c)
            Ba[c] = mhd->B[c][i], B2a += Ba[c] * Ba[c];
        clean_f = mhd->clean_factor;
        alphaB_a = mhd->alpha_B[i];
        cross_signal = mhd->signal == ResistiveSignal::cross_velocity;
    }
    const double vwa = Mhd ? mhd->signal_speed[i] : ca;
    if constexpr (Cleaning) psi_a = clean_f * vwa * mhd->psi_ch[i];
    const double Pstar_a = in.P[i] + 0.5 * B2a;

    // Every column the loop reads, in a local pointer: loads through `in`
    // inside the loop keep GCC from vectorising it.
    const double* const x0 = in.x[0];
    const double* const x1 = Dim > 1 ? in.x[1] : in.x[0];
    const double* const x2 = Dim > 2 ? in.x[2] : in.x[0];
    const double* const v0 = in.v[0];
    const double* const v1 = VDim > 1 ? in.v[1] : in.v[0];
    const double* const v2 = VDim > 2 ? in.v[2] : in.v[0];
    const double *const m = in.m, *const rho = in.rho, *const omega = in.omega;
    const double *const inv_h = in.inv_h, *const orho2 = in.inv_omega_rho2;
    const double *const P = in.P, *const cs = in.cs, *const alpha = in.alpha;
    const double *const u = in.u, *const alpha_u = in.alpha_u;
    const double *const B0 = Mhd ? mhd->B[0] : nullptr, *const B1 = Mhd ? mhd->B[1] : nullptr,
                        *const B2 = Mhd ? mhd->B[2] : nullptr;
    const double *const vw = Mhd ? mhd->signal_speed : nullptr,
                        *const alpha_B = Mhd ? mhd->alpha_B : nullptr,
                        *const psi_ch = Cleaning ? mhd->psi_ch : nullptr;
    const PeriodicWrap<Dim> wrap = in.wrap;
    const double xa0 = x0[i], xa1 = x1[i], xa2 = x2[i];
    const double va0 = v0[i], va1 = v1[i], va2 = v2[i];
    const double Pa = in.P[i], ua = Conduction ? u[i] : 0.0,
                 alpha_ua = Conduction ? alpha_u[i] : 0.0;

    double ax = 0, ay = 0, az = 0, du_p = 0, du_visc = 0, du_cond = 0, du_res = 0, vsig = vwa;
    double db0 = 0, db1 = 0, db2 = 0, dr0 = 0, dr1 = 0, dr2 = 0, divb = 0, divb_sym = 0;
#pragma omp simd reduction(+ : ax, ay, az, du_p, du_visc, du_cond, du_res, db0, db1, db2, dr0, dr1, \
                               dr2, divb, divb_sym) reduction(max : vsig)
    for (std::size_t k = 0; k < nn; ++k) {
        const std::uint32_t j = nbr[k];
        const double dx0 = wrap.apply(xa0 - x0[j], 0);
        const double dx1 = Dim > 1 ? wrap.apply(xa1 - x1[j], Dim > 1 ? 1 : 0) : 0.0;
        const double dx2 = Dim > 2 ? wrap.apply(xa2 - x2[j], Dim > 2 ? 2 : 0) : 0.0;
        const double r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2;
        const double dv0 = va0 - v0[j];
        const double dv1 = VDim > 1 ? va1 - v1[j] : 0.0;
        const double dv2 = VDim > 2 ? va2 - v2[j] : 0.0;
        const double r = std::sqrt(r2);
        const double rinv = r > 0 ? 1.0 / r : 0.0;
        const double hbinv = inv_h[j];
        const double qa = r * hainv, qb = r * hbinv;
        const bool in_a = qa < rsupport, in_b = qb < rsupport;
        const double Fa = in_a ? fnorm_a * K::template dshape<Dim>(qa) : 0.0;
        const double Fb =
            in_b ? K::template norm<Dim>() * ipow<Dim + 1>(hbinv) * K::template dshape<Dim>(qb)
                 : 0.0;
        const double mb = (in_a || in_b) && r > 0 ? m[j] : 0.0;
        const double rho_b = rho[j];
        const double Fa_o = Fa * orho2_a;
        const double Fb_o = Fb * orho2[j];
        const double vdotr = (dv0 * dx0 + dv1 * dx1 + dv2 * dx2) * rinv;
        const double cb = cs[j];
        const double Pb = P[j];

        double Bb0 = 0, Bb1 = 0, Bb2 = 0;
        if constexpr (Mhd) Bb0 = B0[j], Bb1 = B1[j], Bb2 = B2[j];
        const double B2b = Bb0 * Bb0 + Bb1 * Bb1 + Bb2 * Bb2;
        const double vwb = Mhd ? vw[j] : cb;

        // Isotropic pressure (gas + magnetic).
        double fr = -mb * (Pstar_a * Fa_o + (Pb + 0.5 * B2b) * Fb_o);
        du_p += mb * vdotr * Fa;

        // Viscosity, approaching pairs only.
        const double approaching = vdotr < 0 ? 1.0 : 0.0;
        const double vsig_a = alpha_a * vwa - beta * vdotr;
        const double vsig_b = alpha[j] * vwb - beta * vdotr;
        const double qvisc_a = -0.5 * rho_a * vsig_a * vdotr * approaching;
        const double qvisc_b = -0.5 * rho_b * vsig_b * vdotr * approaching;
        fr -= mb * (qvisc_a * Fa_o + qvisc_b * Fb_o);
        du_visc += mb * qvisc_a * Fa_o * vdotr;

        if constexpr (Conduction) {
            const double rho_bar = 0.5 * (rho_a + rho_b);
            const double vsig_u = std::sqrt(std::fabs(Pa - Pb) / rho_bar);
            const double alpha_ub = 0.5 * (alpha_ua + alpha_u[j]);
            const double Fbar = 0.5 * (Fa / omega_a + Fb / omega[j]);
            du_cond += mb * alpha_ub * vsig_u * (ua - u[j]) * Fbar / rho_bar;
        }

        if constexpr (Mhd) {
            const double Ba_r = (Ba[0] * dx0 + Ba[1] * dx1 + Ba[2] * dx2) * rinv;
            const double Bb_r = (Bb0 * dx0 + Bb1 * dx1 + Bb2 * dx2) * rinv;
            // Anisotropic Maxwell stress.
            const double sa = mb * Ba_r * Fa_o, sb = mb * Bb_r * Fb_o;
            ax += sa * Ba[0] + sb * Bb0; // all three components, in any dimension
            ay += sa * Ba[1] + sb * Bb1;
            az += sa * Ba[2] + sb * Bb2;
            divb_sym += sa + sb;
            divb += mb * (Ba_r - Bb_r) * Fa;
            // Induction: -1/(Omega_a rho_a^2) m_b v_ab (B_a.rhat) F_a (normalised below).
            const double ind = mb * Ba_r * Fa;
            db0 += ind * dv0;
            db1 += ind * dv1;
            db2 += ind * dv2;
            if constexpr (Cleaning) {
                // psi = c_h (psi/c_h); gradient conjugate to the difference div B.
                const double psi_b = clean_f * vwb * psi_ch[j];
                const double gpsi = -mb * (psi_a * Fa_o + psi_b * Fb_o) * rinv;
                dr0 += gpsi * dx0;
                dr1 += gpsi * dx1;
                dr2 += gpsi * dx2;
            }
            // Resistivity on all pairs.
            double vsigB;
            if (cross_signal) {
                const double cx = dv1 * dx2 - dv2 * dx1;
                const double cy = dv2 * dx0 - dv0 * dx2;
                const double cz = dv0 * dx1 - dv1 * dx0;
                vsigB = std::sqrt(cx * cx + cy * cy + cz * cz) * rinv;
            } else {
                vsigB = 0.5 * (vwa + vwb) + std::fabs(vdotr);
            }
            const double C = 0.25 * (alphaB_a + alpha_B[j]) * vsigB * mb * (Fa_o + Fb_o);
            const double e0 = Ba[0] - Bb0, e1 = Ba[1] - Bb1, e2 = Ba[2] - Bb2;
            dr0 += C * e0;
            dr1 += C * e1;
            dr2 += C * e2;
            du_res -= 0.5 * C * (e0 * e0 + e1 * e1 + e2 * e2);
        }

        const double frr = fr * rinv;
        ax += frr * dx0;
        if constexpr (Dim > 1) ay += frr * dx1;
        if constexpr (Dim > 2) az += frr * dx2;
        // Ternaries, not std::fmax: GCC does not vectorise fmax here.
        const double vsig_pair =
            mb > 0 ? (vwa > vwb ? vwa : vwb) + beta * (vdotr < 0 ? -vdotr : 0.0) : 0.0;
        vsig = vsig_pair > vsig ? vsig_pair : vsig;
    }
    HydroForce<Dim> out;
    out.a[0] = ax;
    out.a[1] = ay;
    out.a[2] = az;
    if constexpr (Adiabatic) out.dudt = Pa_term * du_p + du_visc + du_cond + du_res;
    out.div_v = -du_p / (omega_a * rho_a);
    if constexpr (Mhd) {
        const double s = -orho2_a;
        out.dBrho_dt[0] = s * db0 + dr0;
        out.dBrho_dt[1] = s * db1 + dr1;
        out.dBrho_dt[2] = s * db2 + dr2;
        out.div_B = -divb / (omega_a * rho_a);
        out.div_B_sym = rho_a * divb_sym;
    }
    out.vsig_max = vsig;
    return out;
}

} // namespace physics
