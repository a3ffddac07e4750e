// Explicit physical dissipation as effects: shear and bulk viscosity with
// constant kinematic nu and zeta, and Ohmic resistivity with constant eta
// (the pair terms are in physics/physical_dissipation.hpp). Each brings its
// pair term and the diffusion timestep limit dt < C h^2 / D; the heating is
// part of the pair term and is kept wherever the scene evolves u.
//
//   scene.physical_viscosity = physics::ExplicitViscosity{1e-3, 0.0};
//   scene.ohmic_resistivity = physics::ExplicitResistivity{1e-3};
#pragma once

#include "physics/effect.hpp"
#include "physics/physical_dissipation.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

namespace physics {

struct ExplicitViscosity {
    double nu = 0, zeta = 0; // kinematic shear and bulk viscosity
};
struct ExplicitResistivity {
    double eta = 0; // magnetic diffusivity
};

namespace detail {
// dt < factor h^2 / D for each active particle.
template <int Dim>
TimestepLimit<Dim> diffusion_limit(std::string name, double diffusivity, double factor) {
    return {std::move(name),
            {{Field::smoothing_length}, {}, {}},
            [diffusivity, factor](const BlockContext<Dim>& ctx, const FieldView& v, double* dt) {
                if (!(diffusivity > 0)) return;
                const double* h = v.own(Field::smoothing_length);
                for (const std::uint32_t i : ctx.active)
                    dt[i] = std::fmin(dt[i], factor * h[i] * h[i] / diffusivity);
            }};
}

inline std::string number(double x) {
    char s[32];
    std::snprintf(s, sizeof s, "%.6g", x);
    return s;
}
} // namespace detail

// diffusion_factor: C of dt < C h^2 / D, D the fastest mode's diffusivity.
template <int Dim>
Effect<Dim> physical_viscosity(ExplicitViscosity visc, double diffusion_factor) {
    Effect<Dim> e;
    e.name = "physical viscosity";
    const auto term = PhysicalViscosity::of_dimension(visc.nu, visc.zeta, Dim);
    e.pair_terms.push_back(declare_pair_term("physical viscosity", term));
    e.timestep_limits.push_back(
        detail::diffusion_limit<Dim>("viscous diffusion", term.diffusivity(Dim), diffusion_factor));
    e.scheme = {{"Physical viscosity nu", detail::number(visc.nu)},
                {"Physical viscosity zeta", detail::number(visc.zeta)}};
    return e;
}

namespace detail {
// dt < factor / lambda_a, lambda_a the Ohmic relaxation rate the force walk
// leaves (physics/physical_dissipation.hpp): the bound that h^2 / eta stands
// for, measured on the particle's own neighbours.
template <int Dim>
TimestepLimit<Dim> relaxation_limit(double factor) {
    return {"Ohmic relaxation",
            {{Field::ohmic_rate}, {}, {}},
            [factor](const BlockContext<Dim>& ctx, const FieldView& v, double* dt) {
                const double* rate = v.own(Field::ohmic_rate);
                for (const std::uint32_t i : ctx.active)
                    if (rate[i] > 0) dt[i] = std::fmin(dt[i], factor / rate[i]);
            }};
}
} // namespace detail

// relaxation_factor: C of dt < C / lambda_a (lambda_a: see OhmicResistivity), 0.6
// by default: with the default diffusion_factor 0.1 it binds only where the
// neighbours make the operator stiffer than a lattice's (lambda h^2 / eta
// about 5.2 there), and keeps the margin below the maximum-principle bound 1
// that the h^2 rule has on a lattice.
template <int Dim>
Effect<Dim> ohmic_resistivity(ExplicitResistivity res, double diffusion_factor,
                              double relaxation_factor = 0.6) {
    Effect<Dim> e;
    e.name = "Ohmic resistivity";
    e.pair_terms.push_back(declare_pair_term("Ohmic resistivity", OhmicResistivity{res.eta}));
    e.timestep_limits.push_back(
        detail::diffusion_limit<Dim>("Ohmic diffusion", res.eta, diffusion_factor));
    e.owns = {Field::ohmic_rate};
    e.timestep_limits.push_back(detail::relaxation_limit<Dim>(relaxation_factor));
    e.scheme = {{"Ohmic resistivity eta", detail::number(res.eta)}};
    return e;
}

} // namespace physics
