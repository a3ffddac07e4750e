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
#include <variant>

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
// dt < factor / lambda_a with lambda_a the Ohmic relaxation rate
// (physics/physical_dissipation.hpp): the bound that h^2 / eta stands for,
// measured on the particle's own neighbours.
template <int Dim, class K>
TimestepLimit<Dim> relaxation_limit(double eta, double factor) {
    using F = Field;
    return {"Ohmic relaxation",
            {{}, {F::position, F::mass, F::density, F::inv_h, F::inv_omega_rho2}, {}},
            [eta, factor](const BlockContext<Dim>& ctx, const FieldView& v, double* dt) {
                if (!(eta > 0)) return;
                RelaxationInputs<Dim> in;
                for (int d = 0; d < Dim; ++d)
                    in.x[d] = v.halo(F::position, d);
                in.m = v.halo(F::mass);
                in.rho = v.halo(F::density);
                in.inv_h = v.halo(F::inv_h);
                in.inv_omega_rho2 = v.halo(F::inv_omega_rho2);
                in.wrap = ctx.wrap;
                for (const std::uint32_t i : ctx.active) {
                    const auto nb = ctx.neighbours(i);
                    const double rate =
                        ohmic_relaxation_rate<Dim, K>(i, nb.data(), nb.size(), in, eta);
                    if (rate > 0) dt[i] = std::fmin(dt[i], factor / rate);
                }
            }};
}
} // namespace detail

// relaxation_factor: C of dt < C / lambda_a (see ohmic_relaxation_rate), 0.6
// by default: with the default diffusion_factor 0.1 it binds only where the
// neighbours make the operator stiffer than a lattice's (lambda h^2 / eta
// about 5.3 there), and keeps the margin below the maximum-principle bound 1
// that the h^2 rule has on a lattice.
template <int Dim>
Effect<Dim> ohmic_resistivity(ExplicitResistivity res, double diffusion_factor,
                              const AnyKernel& kernel, double relaxation_factor = 0.6) {
    Effect<Dim> e;
    e.name = "Ohmic resistivity";
    e.pair_terms.push_back(declare_pair_term("Ohmic resistivity", OhmicResistivity{res.eta}));
    e.timestep_limits.push_back(
        detail::diffusion_limit<Dim>("Ohmic diffusion", res.eta, diffusion_factor));
    std::visit(
        [&](auto k) {
            e.timestep_limits.push_back(
                detail::relaxation_limit<Dim, decltype(k)>(res.eta, relaxation_factor));
        },
        kernel);
    e.scheme = {{"Ohmic resistivity eta", detail::number(res.eta)}};
    return e;
}

} // namespace physics
