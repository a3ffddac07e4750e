// The hydrodynamic core (density and grad-h, pressure force, kinematics,
// Courant and force timesteps) and the equations of state, as effects
// (physics/effect.hpp). The density solve and the pair terms of the force walk
// are the engine's shared passes; these declarations say which fields they
// own, read and write, what is evolved, logged and written to snapshots.
#pragma once

#include "physics/effect.hpp"
#include "physics/eos.hpp"
#include "physics/hydro.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace physics {

struct Adiabatic {
    double gamma = 5.0 / 3.0;
};
struct Isothermal {
    double sound_speed = 1.0;
};

struct TimestepFactors {
    double courant = 0.3;       // C_cour h / v_sig
    double force_factor = 0.25; // C_force sqrt(h / |a|)
};

template <int Dim>
Effect<Dim> hydro_core(TimestepFactors factors) {
    using F = Field;
    Effect<Dim> e;
    e.name = "hydrodynamics";
    e.requires_input = {F::position, F::velocity, F::mass, F::smoothing_length};
    e.owns = {F::velocity_half, F::velocity_pred, F::acceleration, F::density,
              F::omega,         F::vsig_max,      F::inv_h,        F::inv_omega_rho2};
    e.pair_terms.push_back(declare_pair_term("pressure force", PressureForce{}));
    e.evolved = {{F::velocity, F::velocity_half, F::velocity_pred, F::acceleration}};

    const Access momentum{{F::velocity, F::mass}, {}, {}};
    e.diagnostics.push_back({"kinetic", Reduce::sum, true, momentum,
                             [](const BlockContext<Dim>& ctx, const FieldView& v) {
                                 const double* m = v.own(F::mass);
                                 const auto vel = v.own3(F::velocity);
                                 return block_sum(ctx, [&](std::size_t i) {
                                     double v2 = 0;
                                     for (const double* c : vel)
                                         if (c) v2 += c[i] * c[i];
                                     return 0.5 * m[i] * v2;
                                 });
                             }});
    const char* axes[] = {"momentum_x", "momentum_y", "momentum_z"};
    for (int d = 0; d < 3; ++d)
        e.diagnostics.push_back({axes[d], Reduce::sum, false, momentum,
                                 [d](const BlockContext<Dim>& ctx, const FieldView& v) {
                                     const double* m = v.own(F::mass);
                                     const double* vd = v.own3(F::velocity)[d];
                                     if (!vd) return 0.0;
                                     return block_sum(ctx,
                                                      [&](std::size_t i) { return m[i] * vd[i]; });
                                 }});
    namespace dim = physics::dimensions;
    e.outputs = {{"Velocities", F::velocity, dim::velocity, "Velocities of the particles"},
                 {"Masses", F::mass, dim::mass, "Masses of the particles"},
                 {"SmoothingLengths", F::smoothing_length, dim::length,
                  "Smoothing lengths h = H / Kernel gamma (SWIFT's convention; H the kernel's "
                  "support radius)"},
                 {"Densities", F::density, dim::density, "SPH densities of the particles"},
                 {"Pressures", F::pressure, dim::pressure, "Pressures of the particles"}};
    // Courant and force conditions in one sweep (docs/design.md section 4).
    e.timestep_limits.push_back(
        {"courant and force",
         {{F::smoothing_length, F::vsig_max, F::acceleration}, {}, {}},
         [factors](const BlockContext<Dim>& ctx, const FieldView& v, double* dt) {
             const double* h = v.own(F::smoothing_length);
             const double* vsig = v.own(F::vsig_max);
             const auto acc = v.own3(F::acceleration);
             for (const std::uint32_t i : ctx.active) {
                 double a2 = 0;
                 for (const double* a : acc)
                     if (a) a2 += a[i] * a[i];
                 if (vsig[i] > 0) dt[i] = std::fmin(dt[i], factors.courant * h[i] / vsig[i]);
                 if (a2 > 0)
                     dt[i] =
                         std::fmin(dt[i], factors.force_factor * std::sqrt(h[i] / std::sqrt(a2)));
             }
         }});
    return e;
}

namespace detail {
// P and c_s from rho and, where `u` is a field (not Field::count), u.
template <int Dim, class Gas>
Hook<Dim> eos_hook(Gas gas, Field u) {
    using F = Field;
    FieldSet own{F::density};
    if (u != F::count) own.set(u);
    return {Stage::density,
            {own, {}, {F::pressure, F::sound_speed}},
            [gas, u](const BlockContext<Dim>& ctx, const FieldView& v) {
                const double* rho = v.own(F::density);
                const double* ue = u != F::count ? v.own(u) : nullptr;
                double* P = v.write(F::pressure);
                double* cs = v.write(F::sound_speed);
                for (const std::uint32_t i : ctx.active) {
                    const double ui = ue ? ue[i] : 0.0;
                    P[i] = gas.pressure(rho[i], ui);
                    cs[i] = gas.sound_speed(rho[i], ui);
                }
            }};
}
} // namespace detail

// P and c_s from rho (and u) at the end of the density stage; the adiabatic
// gas also evolves u with the force walk's du/dt.
template <int Dim>
Effect<Dim> adiabatic_gas(Adiabatic eos) {
    using F = Field;
    Effect<Dim> e;
    e.name = "adiabatic gas";
    e.requires_input = {F::internal_energy};
    e.owns = {F::internal_energy_half, F::internal_energy_pred, F::dudt, F::pressure,
              F::sound_speed};
    e.hooks.push_back(detail::eos_hook<Dim>(AdiabaticEos{eos.gamma}, F::internal_energy_pred));
    e.pair_terms.push_back(declare_pair_term("PdV work", PdVWork{}));
    e.evolved = {{F::internal_energy, F::internal_energy_half, F::internal_energy_pred, F::dudt}};
    e.diagnostics.push_back({"thermal",
                             Reduce::sum,
                             true,
                             {{F::internal_energy, F::mass}, {}, {}},
                             [](const BlockContext<Dim>& ctx, const FieldView& v) {
                                 const double* m = v.own(F::mass);
                                 const double* u = v.own(F::internal_energy);
                                 return block_sum(ctx, [&](std::size_t i) { return m[i] * u[i]; });
                             }});
    e.outputs = {{"InternalEnergies", F::internal_energy, physics::dimensions::specific_energy,
                  "Specific internal energies of the particles"}};
    e.scheme = {{"Equation of state", "adiabatic"}, {"Adiabatic index", std::to_string(eos.gamma)}};
    return e;
}

template <int Dim>
Effect<Dim> isothermal_gas(Isothermal eos) {
    using F = Field;
    Effect<Dim> e;
    e.name = "isothermal gas";
    e.owns = {F::pressure, F::sound_speed};
    e.hooks.push_back(detail::eos_hook<Dim>(IsothermalEos{eos.sound_speed}, Field::count));
    e.scheme = {{"Equation of state", "isothermal"},
                {"Isothermal sound speed", std::to_string(eos.sound_speed)}};
    return e;
}

} // namespace physics
