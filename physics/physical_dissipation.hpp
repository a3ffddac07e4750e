// Explicit physical dissipation as pair terms of the shared force walk
// (physics/pair_term.hpp): shear and bulk viscosity with constant kinematic
// coefficients nu and zeta, and Ohmic resistivity with constant eta. Both use
// the SPH second-derivative form (Brookshaw 1985; Espanol & Revenga 2003),
// which needs one walk and no stored first derivatives; the form with two
// first derivatives would need a gradient walk and a field per derivative,
// and its stencil of twice the width lets a grid-scale zigzag go undamped.
// docs/design.md section 4.
//
// The second-derivative sums behind both, for a smooth field A (F = dW/dr):
//   S1 = sum_b (m_b/rho_b) A_ab F_ab / r_ab                 ~ lap A / 2
//   S2 = sum_b (m_b/rho_b) (A_ab.rhat) rhat F_ab / r_ab     ~ [lap A + 2 grad div A] / (2 (d+2))
// Navier-Stokes with constant nu, zeta in d dimensions,
//   dv/dt = nu lap v + [nu (1 - 2/d) + zeta] grad div v,
// is then (2 nu - beta_d) S1 + (d+2) beta_d S2, beta_d = nu (1 - 2/d) + zeta.
#pragma once

#include "physics/pair_term.hpp"

#include <algorithm>

namespace physics {

// Shear (nu) and bulk (zeta) viscosity, kinematic and constant:
//   dv_a/dt = sum_b m_b K_ab [c_v v_ab + c_r (v_ab.rhat) rhat] F_bar / r,
//   du_a/dt = -1/2 sum_b m_b K_ab [c_v |v_ab|^2 + c_r (v_ab.rhat)^2] F_bar / r,
// K_ab = (1/rho_a + 1/rho_b)/2 and F_bar = (F_a/Omega_a + F_b/Omega_b)/2, both
// symmetric in a and b, so that momentum is conserved pair by pair and the
// kinetic energy lost is the heat gained.
struct PhysicalViscosity {
    double nu = 0, zeta = 0;
    double c_v = 0, c_r = 0; // from nu, zeta and the dimension (of_dimension)
    static PhysicalViscosity of_dimension(double nu, double zeta, int dim) {
        const double beta = nu * (1.0 - 2.0 / dim) + zeta;
        return {nu, zeta, 2.0 * nu - beta, (dim + 2.0) * beta};
    }
    // The fastest-decaying mode's diffusivity: nu for transverse waves (d > 1),
    // (2 - 2/d) nu + zeta for longitudinal ones.
    double diffusivity(int dim) const {
        const double longitudinal = (2.0 - 2.0 / dim) * nu + zeta;
        return dim > 1 ? std::max(nu, longitudinal) : longitudinal;
    }
    static constexpr PairOutputs outputs{.radial = true, .accel = true, .dudt = true};
    Access access() const {
        const FieldSet reads{Field::density};
        return {reads, reads, {Field::acceleration}};
    }
    struct Bound {
        double c_v, c_r;
        struct A {
            double inv_rho, rho2;
        };
        A own(const PairOrigin& a) const { return {1.0 / a.rho, a.rho * a.rho}; }
        [[gnu::always_inline]] PairSum<0> pair(const A& a, const Pair& p) const {
            const double K = 0.5 * (a.inv_rho + 1.0 / p.rho_b);
            // F/Omega from the pair's F/(Omega rho^2): no Omega_b gather, no division.
            const double F_bar = 0.5 * (a.rho2 * p.Fa_o + p.rho_b * p.rho_b * p.Fb_o);
            const double w = p.mb * K * F_bar * p.rinv;
            PairSum<0> s;
            for (int c = 0; c < 3; ++c)
                s.accel[c] = w * c_v * p.dv[c];
            s.radial = w * c_r * p.vdotr;
            const double v2 = p.dv[0] * p.dv[0] + p.dv[1] * p.dv[1] + p.dv[2] * p.dv[2];
            s.dudt = -0.5 * w * (c_v * v2 + c_r * p.vdotr * p.vdotr);
            return s;
        }
        template <int Dim>
        void finish(const A&, const PairOrigin&, const double*, HydroForce<Dim>&) const {}
    };
    Bound bind(const FieldView&) const { return {c_v, c_r}; }
};

// Ohmic resistivity, constant eta: d(B/rho)/dt = (eta/rho) lap B in the form
// of the artificial resistivity with eta for alpha_B v_sig |r_ab| / 2:
//   d(B/rho)_a/dt += eta sum_b m_b [F_a/(Omega_a rho_a^2) + F_b/(Omega_b rho_b^2)] B_ab / r,
//   du_a/dt       -= eta/2 sum_b m_b [F_a/(Omega_a rho_a^2) + F_b/(Omega_b rho_b^2)] |B_ab|^2 / r.
// By-product: the rate at which the term pulls B_a towards its neighbours'
// fields, the operator's diagonal with rho frozen,
//   lambda_a = eta rho_a sum_b m_b |F_a/(Omega_a rho_a^2) + F_b/(Omega_b rho_b^2)| / r,
// for the timestep limit (physics/effects/physical_dissipation.hpp): a forward
// step with dt lambda_a <= 1 leaves B_a a weighted mean of the old fields (a
// maximum principle), so no mode grows. On a lattice lambda h^2 / eta is about
// 5.2; a neighbour of lower density adds its share scaled by rho_a / rho_b,
// which h^2 / eta does not see.
struct OhmicResistivity {
    double eta = 0;
    static constexpr PairOutputs outputs{.dudt = true, .induction = true, .magnetic = true};
    Access access() const { return {{Field::B}, {Field::B}, {Field::dBrho_dt, Field::ohmic_rate}}; }
    struct Bound {
        const double *B0, *B1, *B2;
        double* rate;
        double eta;
        struct A {
            double B[3];
        };
        A own(const PairOrigin& a) const {
            const std::size_t i = a.index;
            return {{B0[i], B1[i], B2[i]}};
        }
        [[gnu::always_inline]] PairSum<1> pair(const A& a, const Pair& p) const {
            const double C = eta * p.mb * (p.Fa_o + p.Fb_o) * p.rinv; // <= 0: F <= 0
            PairSum<1> s = field_diffusion<1>(C, a.B, p);
            s.own[0] = C;
            return s;
        }
        template <int Dim>
        void finish(const A&, const PairOrigin& a, const double* sums, HydroForce<Dim>&) const {
            rate[a.index] = -a.rho * sums[0];
        }
    };
    Bound bind(const FieldView& v) const {
        return {v.halo(Field::B, 0), v.halo(Field::B, 1), v.halo(Field::B, 2),
                v.write(Field::ohmic_rate), eta};
    }
};

} // namespace physics
