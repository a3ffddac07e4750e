// Hydrodynamic derivatives in gather form: velocity gradients, and the
// momentum and energy equations with artificial viscosity and conductivity
// (Monaghan 1997 signal-velocity form; Price 2008 conductivity). DESIGN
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

template <int Dim>
struct HydroInputs {
    const double* x[Dim];
    const double* v[Dim]; // predicted velocities at the force time
    const double* m;
    const double* h;
    const double* rho;
    const double* omega;
    const double* P;
    const double* cs;
    const double* u = nullptr;       // adiabatic runs only
    const double* alpha;             // viscosity parameter per particle
    const double* alpha_u = nullptr; // conductivity parameter, if conduction is on
    double beta = 2.0;
    PeriodicWrap<Dim> wrap;
};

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

template <int Dim>
struct HydroForce {
    double a[Dim] = {};
    double dudt = 0;
    double vsig_max = 0; // for the Courant condition
};

// Momentum and energy equations, each side with its own h, Omega:
//   dv_a/dt = -sum_b m_b [P_a/(Omega_a rho_a^2) F_a + P_b/(Omega_b rho_b^2) F_b] rhat + visc
//   du_a/dt =  P_a/(Omega_a rho_a^2) sum_b m_b v_ab.rhat F_a + visc + cond
// Viscosity (approaching pairs): q_a = -1/2 rho_a v_sig,a v_ab.rhat with
// v_sig,a = alpha_a c_a - beta v_ab.rhat; conductivity on all pairs with
// v_sig^u = sqrt(|P_a - P_b| / rho_bar) (Price 2008) and alpha_u averaged.
template <int Dim, class K, bool Adiabatic, bool Conduction>
HydroForce<Dim> hydro_force(std::size_t i, const std::uint32_t* nbr, std::size_t nn,
                            const HydroInputs<Dim>& in) {
    const double ha = in.h[i], hainv = 1.0 / ha;
    const double fnorm_a = K::template norm<Dim>() * ipow<Dim + 1>(hainv);
    const double rho_a = in.rho[i], omega_a = in.omega[i];
    const double Pa_term = in.P[i] / (omega_a * rho_a * rho_a);
    const double ca = in.cs[i], alpha_a = in.alpha[i];
    const double beta = in.beta;
    const double rsupport = K::radius;
    double ax = 0, ay = 0, az = 0, du_p = 0, du_visc = 0, du_cond = 0, vsig = ca;
#pragma omp simd reduction(+ : ax, ay, az, du_p, du_visc, du_cond) reduction(max : vsig)
    for (std::size_t k = 0; k < nn; ++k) {
        const std::uint32_t j = nbr[k];
        double dx[Dim], dv[Dim], r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            dx[d] = in.wrap.apply(in.x[d][i] - in.x[d][j], d);
            dv[d] = in.v[d][i] - in.v[d][j];
            r2 += dx[d] * dx[d];
        }
        const double r = std::sqrt(r2);
        const double rinv = r > 0 ? 1.0 / r : 0.0;
        const double hb = in.h[j], hbinv = 1.0 / hb;
        const double qa = r * hainv, qb = r * hbinv;
        const bool in_a = qa < rsupport, in_b = qb < rsupport;
        const double Fa = in_a ? fnorm_a * K::template dshape<Dim>(qa) : 0.0;
        const double Fb =
            in_b ? K::template norm<Dim>() * ipow<Dim + 1>(hbinv) * K::template dshape<Dim>(qb)
                 : 0.0;
        const double mb = (in_a || in_b) && r > 0 ? in.m[j] : 0.0;
        const double rho_b = in.rho[j], omega_b = in.omega[j];
        const double Fa_o = Fa / (omega_a * rho_a * rho_a);
        const double Fb_o = Fb / (omega_b * rho_b * rho_b);
        double vdotr = 0;
        for (int d = 0; d < Dim; ++d)
            vdotr += dv[d] * dx[d];
        vdotr *= rinv;

        // Pressure.
        double fr = -mb * (in.P[i] * Fa_o + in.P[j] * Fb_o);
        du_p += mb * vdotr * Fa;

        // Viscosity, approaching pairs only.
        const double approaching = vdotr < 0 ? 1.0 : 0.0;
        const double cb = in.cs[j];
        const double vsig_a = alpha_a * ca - beta * vdotr;
        const double vsig_b = in.alpha[j] * cb - beta * vdotr;
        const double qvisc_a = -0.5 * rho_a * vsig_a * vdotr * approaching;
        const double qvisc_b = -0.5 * rho_b * vsig_b * vdotr * approaching;
        fr -= mb * (qvisc_a * Fa_o + qvisc_b * Fb_o);
        du_visc += mb * qvisc_a * Fa_o * vdotr;

        if constexpr (Conduction) {
            const double rho_bar = 0.5 * (rho_a + rho_b);
            const double vsig_u = std::sqrt(std::fabs(in.P[i] - in.P[j]) / rho_bar);
            const double alpha_u = 0.5 * (in.alpha_u[i] + in.alpha_u[j]);
            const double Fbar = 0.5 * (Fa / omega_a + Fb / omega_b);
            du_cond += mb * alpha_u * vsig_u * (in.u[i] - in.u[j]) * Fbar / rho_bar;
        }

        const double frr = fr * rinv;
        ax += frr * dx[0];
        if constexpr (Dim > 1) ay += frr * dx[1];
        if constexpr (Dim > 2) az += frr * dx[2];
        const double vsig_pair = mb > 0 ? std::fmax(ca, cb) + beta * std::fmax(-vdotr, 0.0) : 0.0;
        vsig = std::fmax(vsig, vsig_pair);
    }
    HydroForce<Dim> out;
    out.a[0] = ax;
    if constexpr (Dim > 1) out.a[1] = ay;
    if constexpr (Dim > 2) out.a[2] = az;
    if constexpr (Adiabatic) out.dudt = Pa_term * du_p + du_visc + du_cond;
    out.vsig_max = vsig;
    return out;
}

} // namespace physics
