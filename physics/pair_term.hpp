// Pair terms: what an effect adds to the shared force walk for each pair of
// neighbours (docs/design.md section 6; docs/adding-an-effect.md walks through
// writing one). The walk computes one pair geometry per pair, the same for all
// terms, and folds the scene's terms over it at compile time.
//
// A pair term is a small type with
//   static constexpr PairOutputs outputs;      // which shared sums it adds to
//   Access access() const;                     // what it reads (own, halo), what it adds to
//   template <int Dim> struct Bound {          // its columns, bound once per block
//       struct A { ... };                      // particle a's values
//       A own(const PairOrigin& a) const;
//       PairSum<N> pair(const A&, const Pair&) const;   // one pair: pure, by value
//       void finish(const A&, const PairOrigin&, const double* sums, HydroForce<Dim>&) const;
//   };
//   template <int Dim> Bound<Dim> bind(const FieldView&) const;
// `pair` takes its inputs by const reference and returns its sums by value:
// a write through a pointer or reference to a per-pair local makes GCC keep
// that local in memory and stops the loop from vectorising.
//
//   effect.pair_terms.push_back(physics::declare_pair_term("ohmic resistivity",
//                                                          OhmicResistivity{eta}));
#pragma once

#include "physics/field_view.hpp"

#include <any>
#include <cstddef>
#include <cstdint>
#include <string>
#include <typeindex>
#include <utility>

namespace physics {

// Particle a of the walk: its position, velocity and the per-particle
// factors every pair term reuses.
struct PairOrigin {
    std::size_t index = 0;
    double x[3] = {0, 0, 0};
    double v[3] = {0, 0, 0};
    double inv_h = 0;          // 1 / h_a
    double rho = 0, omega = 0; // rho_a, Omega_a
    double inv_omega_rho2 = 0; // 1 / (Omega_a rho_a^2)
};

// One pair (a, b), computed once by the walk and read by every term. A term
// reads the neighbour values below from here, not from its own column: the
// compiler cannot tell two terms' pointers to one column apart, and would
// gather the same value twice.
struct Pair {          // no default initialisers: the geometry sets every member, one by one
    std::size_t b;     // a full word: padding in a per-pair value stops the loop vectorising
    double dx[3];      // x_a - x_b, minimum image (zero past the dimension)
    double dv[3];      // v_a - v_b at the force time (zero past the velocity components)
    double r, rinv;    // |dx| and 1/|dx| (0 for r = 0)
    double Fa, Fb;     // dW/dr at h_a and at h_b (<= 0, zero outside each support)
    double mb;         // m_b; zero where neither support reaches b, so the pair adds nothing
    double Fa_o, Fb_o; // Fa / (Omega_a rho_a^2), Fb / (Omega_b rho_b^2)
    double vdotr;      // v_ab . rhat
    // Neighbour values several terms read, gathered once: rho_b, P_b, the
    // signal speed v_w,b (the fast speed in MHD walks, c_s otherwise) and,
    // in MHD walks, B_b (zero otherwise).
    double rho_b, P_b, vw_b;
    double B_b[3];
};

// What one pair adds to particle a. The shared sums are reduced by the walk
// and stored in the shared derivatives; `own` holds the term's private sums,
// handed back to its finish.
template <int Own = 0>
struct PairSum {
    static constexpr int own_count = Own;
    // An isotropic pressure-like stress at a and at b (gas and magnetic pressure, the
    // viscous q): the walk adds -m_b (X_a Fa_o + X_b Fb_o) rhat once for all such terms.
    double stress_a = 0, stress_b = 0;
    double radial = 0;           // acceleration along rhat (the walk projects once for all terms)
    double accel[3] = {0, 0, 0}; // acceleration along other directions
    double dudt = 0;             // du/dt (kept only when the scene evolves u)
    double dBrho_dt[3] = {0, 0, 0}; // d(B/rho)/dt
    double vsig = 0;                // a signal speed, reduced by maximum
    double own[Own > 0 ? Own : 1] = {};
};

// A diffusion of B between a and b with coefficient C (artificial and Ohmic
// resistivity): d(B/rho)_a/dt += C (B_a - B_b), du_a/dt -= C |B_a - B_b|^2 / 2.
// Own sums, if any, are left for the caller.
template <int Own = 0>
[[gnu::always_inline]] inline PairSum<Own> field_diffusion(double C, const double (&Ba)[3],
                                                           const Pair& p) {
    const double e0 = Ba[0] - p.B_b[0], e1 = Ba[1] - p.B_b[1], e2 = Ba[2] - p.B_b[2];
    PairSum<Own> s;
    s.dBrho_dt[0] = C * e0;
    s.dBrho_dt[1] = C * e1;
    s.dBrho_dt[2] = C * e2;
    s.dudt = -0.5 * C * (e0 * e0 + e1 * e1 + e2 * e2);
    return s;
}

// Which shared sums a term's PairSum fills (the others are not read).
struct PairOutputs {
    bool stress = false, radial = false, accel = false, dudt = false, induction = false,
         signal = false;
    bool magnetic = false; // an MHD term: three velocity components in any dimension, B gathered
    bool evolves_energy = false; // the energy equation's own term: the walk stores du/dt
};

// The shared derivatives of particle a after its walk, which finishes may
// adjust, and the by-products that own-particle terms read.
template <int Dim>
struct HydroForce {
    double a[3] = {0, 0, 0}; // Dim components in hydro, 3 in MHD
    double dudt = 0;
    double vsig_max = 0;            // for the Courant condition
    double dBrho_dt[3] = {0, 0, 0}; // d(B/rho)/dt, MHD only
    double div_v = 0;               // -1/(Omega_a rho_a) sum_b m_b v_ab . grad_a W_ab(h_a)
    double div_B = 0; // difference form, -1/(Omega_a rho_a) sum_b m_b B_ab . grad_a W_ab(h_a)
    double div_B_sym =
        0; // rho_a sum_b m_b [B_a F_a/(Omega_a rho_a^2) + B_b F_b/(Omega_b rho_b^2)].rhat
};

// A pair term as an effect declares it: the configured term, type-erased
// until the engine matches the scene's terms to a built walk.
struct PairTermDeclaration {
    std::string name;
    std::type_index type;
    Access access;
    std::any term;
};

template <class Term>
PairTermDeclaration declare_pair_term(std::string name, Term term) {
    const Access access = term.access();
    return {std::move(name), std::type_index(typeid(Term)), access, std::any(std::move(term))};
}

} // namespace physics
