// The hydrodynamic pair terms of the shared force walk (physics/pair_term.hpp):
// the pressure force, the PdV work, artificial viscosity (Monaghan 1997
// signal-velocity form) and artificial conductivity (Price 2008). docs/design.md
// section 4. Each side of a pair uses its own h and Omega (Price 2012, JCP 231, 759):
//   dv_a/dt = -sum_b m_b [P_a F_a/(Omega_a rho_a^2) + P_b F_b/(Omega_b rho_b^2)] rhat + viscosity
//   du_a/dt =  P_a/(Omega_a rho_a^2) sum_b m_b v_ab.rhat F_a + viscous and conductive heating
// Viscosity (approaching pairs): q_a = -1/2 rho_a v_sig,a v_ab.rhat with
// v_sig,a = alpha_a v_w,a - beta v_ab.rhat, v_w = c_s (sqrt(c_s^2 + v_A^2) in MHD).
// Conductivity on all pairs with v_sig^u = sqrt(|P_a - P_b| / rho_bar).
#pragma once

#include "physics/pair_term.hpp"

#include <cmath>

namespace physics {

// -sum_b m_b [P_a F_a/(Omega_a rho_a^2) + P_b F_b/(Omega_b rho_b^2)] rhat, and
// div v as a by-product: -1/(Omega_a rho_a) sum_b m_b v_ab.rhat F_a.
struct PressureForce {
    static constexpr PairOutputs outputs{.stress = true};
    Access access() const { return {{Field::pressure}, {Field::pressure}, {Field::acceleration}}; }
    struct Bound {
        const double* P;
        struct A {
            double P;
        };
        A own(const PairOrigin& a) const { return {P[a.index]}; }
        [[gnu::always_inline]] PairSum<1> pair(const A& a, const Pair& p) const {
            PairSum<1> s;
            s.stress_a = a.P;
            s.stress_b = p.P_b;
            s.own[0] = p.mb * p.vdotr * p.Fa;
            return s;
        }
        template <int Dim>
        void finish(const A&, const PairOrigin& a, const double* sums, HydroForce<Dim>& f) const {
            f.div_v = -sums[0] / (a.omega * a.rho);
        }
    };
    Bound bind(const FieldView& v) const { return {v.halo(Field::pressure)}; }
};

// The energy equation's pressure work, P_a/(Omega_a rho_a^2) sum_b m_b v_ab.rhat F_a
// = -(P_a/rho_a) div v_a, from the div v the pressure force sums (first in
// every walk, so finished before this); its presence makes the walk store du/dt.
struct PdVWork {
    static constexpr PairOutputs outputs{.evolves_energy = true};
    Access access() const { return {{Field::pressure, Field::density}, {}, {Field::dudt}}; }
    struct Bound {
        const double* P;
        struct A {};
        A own(const PairOrigin&) const { return {}; }
        [[gnu::always_inline]] PairSum<0> pair(const A&, const Pair&) const { return {}; }
        template <int Dim>
        void finish(const A&, const PairOrigin& a, const double*, HydroForce<Dim>& f) const {
            f.dudt -= P[a.index] / a.rho * f.div_v;
        }
    };
    Bound bind(const FieldView& v) const { return {v.own(Field::pressure)}; }
};

// Artificial viscosity on approaching pairs, its heating, and the pair's
// signal speed for the Courant condition: max(v_w,a, v_w,b) + beta max(-v_ab.rhat, 0).
struct ArtificialViscosity {
    double beta = 2.0;
    bool mhd = false; // v_w is the fast speed, not c_s
    static constexpr PairOutputs outputs{.stress = true, .dudt = true, .signal = true};
    Field signal_field() const { return mhd ? Field::signal_speed : Field::sound_speed; }
    Access access() const {
        const FieldSet reads{Field::alpha_visc, Field::density, signal_field()};
        return {reads, reads, {Field::acceleration, Field::vsig_max}};
    }
    struct Bound {
        const double *alpha, *rho, *vw;
        double beta;
        struct A {
            double alpha_vw, rho, vw;
        };
        A own(const PairOrigin& a) const {
            const std::size_t i = a.index;
            return {alpha[i] * vw[i], rho[i], vw[i]};
        }
        [[gnu::always_inline]] PairSum<0> pair(const A& a, const Pair& p) const {
            const double vwb = p.vw_b;
            const double approaching = p.vdotr < 0 ? 1.0 : 0.0;
            const double vsig_a = a.alpha_vw - beta * p.vdotr;
            const double vsig_b = alpha[p.b] * vwb - beta * p.vdotr;
            const double q_a = -0.5 * a.rho * vsig_a * p.vdotr * approaching;
            const double q_b = -0.5 * p.rho_b * vsig_b * p.vdotr * approaching;
            PairSum<0> s;
            s.stress_a = q_a;
            s.stress_b = q_b;
            s.dudt = p.mb * q_a * p.Fa_o * p.vdotr;
            // Ternaries, not std::fmax: GCC does not vectorise fmax here.
            s.vsig =
                p.mb > 0 ? (a.vw > vwb ? a.vw : vwb) + beta * (p.vdotr < 0 ? -p.vdotr : 0.0) : 0.0;
            return s;
        }
        template <int Dim>
        void finish(const A& a, const PairOrigin&, const double*, HydroForce<Dim>& f) const {
            f.vsig_max = a.vw > f.vsig_max ? a.vw : f.vsig_max; // a particle alone still has c_s
        }
    };
    Bound bind(const FieldView& v) const {
        return {v.halo(Field::alpha_visc), v.halo(Field::density), v.halo(signal_field()), beta};
    }
};

// Artificial conductivity (Price 2008) on all pairs:
// du_a/dt += sum_b m_b alpha_u,ab v_sig^u (u_a - u_b) F_bar / rho_bar,
// F_bar = (F_a/Omega_a + F_b/Omega_b)/2, formed as (rho_a^2 Fa_o + rho_b^2 Fb_o)/2 from
// the pair's F/(Omega rho^2): no division and no Omega_b gather per pair.
struct ArtificialConductivity {
    static constexpr PairOutputs outputs{.dudt = true};
    Access access() const {
        const FieldSet reads{Field::alpha_cond, Field::internal_energy_pred, Field::pressure,
                             Field::density};
        return {reads, reads, {Field::dudt}};
    }
    struct Bound {
        const double *alpha_u, *u, *P;
        struct A {
            double alpha_u, u, P, rho, rho2;
        };
        A own(const PairOrigin& a) const {
            const std::size_t i = a.index;
            return {alpha_u[i], u[i], P[i], a.rho, a.rho * a.rho};
        }
        [[gnu::always_inline]] PairSum<0> pair(const A& a, const Pair& p) const {
            const std::size_t b = p.b;
            const double inv_rho_bar = 2.0 / (a.rho + p.rho_b);
            const double vsig_u = std::sqrt(std::fabs(a.P - p.P_b) * inv_rho_bar);
            const double alpha_ub = 0.5 * (a.alpha_u + alpha_u[b]);
            const double F_bar = 0.5 * (a.rho2 * p.Fa_o + p.rho_b * p.rho_b * p.Fb_o);
            PairSum<0> s;
            s.dudt = p.mb * alpha_ub * vsig_u * (a.u - u[b]) * F_bar * inv_rho_bar;
            return s;
        }
        template <int Dim>
        void finish(const A&, const PairOrigin&, const double*, HydroForce<Dim>&) const {}
    };
    Bound bind(const FieldView& v) const {
        using F = Field;
        return {v.halo(F::alpha_cond), v.halo(F::internal_energy_pred), v.halo(F::pressure)};
    }
};

} // namespace physics
