// Turbulence driving as an effect (docs/design.md section 4): the stochastic force
// field of physics/turbulence_forcing.hpp, evaluated at every particle's
// predicted position beside the density solve, its impulse-weighted mean
// removed in one global node (so the total momentum stays zero to round-off
// with global steps), and
// added to the acceleration after the force walk. The pattern (OU values,
// generator) is checkpointed through Effect::state.
//
//   scene.driving = physics::ForcingConfig{.correlation_time = 0.05, .rms_acceleration = 200};
#pragma once

#include "physics/effect.hpp"
#include "physics/turbulence_forcing.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <stdexcept>
#include <string>

namespace physics {

// Subtracts from a_i (the particles of ctx.active) the mean
// sum w_i a_i / sum w_i with w_i = m_i dt_i / max dt (m_i before the first
// step, where dt = 0).
template <int Dim>
void remove_mean_impulse(const BlockContext<Dim>& ctx, const double* m,
                         const std::array<double*, 3>& a) {
    double dt_max = 0;
    for (const std::uint32_t i : ctx.active)
        dt_max = std::max(dt_max, ctx.dt_of(i));
    double weight = 0;
    std::array<double, 3> impulse{0, 0, 0};
    for (const std::uint32_t i : ctx.active) {
        const double w = dt_max > 0 ? m[i] * (ctx.dt_of(i) / dt_max) : m[i];
        weight += w;
        for (int d = 0; d < 3; ++d)
            impulse[d] += w * a[d][i];
    }
    for (int d = 0; d < 3; ++d) {
        const double mean = impulse[d] / weight;
        for (const std::uint32_t i : ctx.active)
            a[d][i] -= mean;
    }
}

template <int Dim>
Effect<Dim> turbulence_driving(const ForcingConfig& cfg, const std::array<double, Dim>& box_lower) {
    if constexpr (Dim != 3)
        throw std::invalid_argument("turbulence driving needs a 3D box (this scene is " +
                                    std::to_string(Dim) + "D)");
    using F = Field;
    auto pattern = std::make_shared<ForcingPattern>(cfg);
    Effect<Dim> e;
    e.name = "turbulence driving";
    e.owns = {F::drive_acceleration};
    // Once per step: the pattern in use at the end of the step.
    e.hooks.push_back(
        {Stage::prepare, {}, [pattern](const BlockContext<Dim>& ctx, const FieldView&) {
             pattern->advance_to(ctx.time);
         }});
    e.hooks.push_back({Stage::external,
                       {{F::position}, {}, {F::drive_acceleration}},
                       [pattern, box_lower](const BlockContext<Dim>& ctx, const FieldView& v) {
                           const auto x = v.own3(F::position);
                           std::array<double*, 3> a{};
                           for (int d = 0; d < 3; ++d)
                               a[d] = v.write(F::drive_acceleration, d);
                           for (const std::uint32_t i : ctx.active) {
                               std::array<double, 3> r{};
                               for (int d = 0; d < Dim; ++d)
                                   r[d] = x[d][i] - box_lower[d];
                               const auto f = pattern->acceleration(r);
                               for (int d = 0; d < 3; ++d)
                                   a[d][i] = f[d];
                           }
                       }});
    // A global node, in particle order: the same bits for any thread count.
    // The mean is weighted by each particle's impulse m_i dt_i, so the kicks
    // this force gives add no net momentum. With individual timesteps the node
    // sees the particles whose step ends now; their steps are powers of two
    // times one another, so dt_i / dt_max is exact and one level gives the
    // global scheme's bits (weights m_i).
    e.hooks.push_back({Stage::external_reduce,
                       {{F::mass, F::drive_acceleration}, {}, {F::drive_acceleration}},
                       [](const BlockContext<Dim>& ctx, const FieldView& v) {
                           remove_mean_impulse(ctx, v.own(F::mass),
                                               {v.write(F::drive_acceleration, 0),
                                                v.write(F::drive_acceleration, 1),
                                                v.write(F::drive_acceleration, 2)});
                       }});
    e.force_terms.push_back(
        {{{F::drive_acceleration}, {}, {F::acceleration}}, [](const FieldView& v) {
             std::array<const double*, 3> drive{};
             std::array<double*, 3> acc{};
             for (int d = 0; d < 3; ++d) {
                 drive[d] = v.own(F::drive_acceleration, d);
                 acc[d] = v.write(F::acceleration, d);
             }
             return [=](std::size_t i, const HydroForce<Dim>&) {
                 for (int d = 0; d < 3; ++d)
                     acc[d][i] += drive[d][i];
             };
         }});
    // The power the driving puts in: sum of m v . F (with F at the step's end).
    e.diagnostics.push_back({"driving_power",
                             Reduce::sum,
                             false,
                             {{F::mass, F::velocity, F::drive_acceleration}, {}, {}},
                             [](const BlockContext<Dim>& ctx, const FieldView& v) {
                                 const double* m = v.own(F::mass);
                                 const auto vel = v.own3(F::velocity);
                                 const auto a = v.own3(F::drive_acceleration);
                                 return block_sum(ctx, [&](std::size_t i) {
                                     double p = 0;
                                     for (int d = 0; d < 3; ++d)
                                         p += vel[d][i] * a[d][i];
                                     return m[i] * p;
                                 });
                             }});
    e.state.push_back({"pattern", [pattern] { return pattern->save(); },
                       [pattern](const std::vector<double>& s) { pattern->restore(s); }});
    e.scheme = {
        {"Driving", "Ornstein-Uhlenbeck, Federrath et al. 2010"},
        {"Driving correlation time", std::to_string(cfg.correlation_time)},
        {"Driving rms acceleration", std::to_string(cfg.rms_acceleration)},
        {"Driving solenoidal weight", std::to_string(cfg.solenoidal_weight)},
        {"Driving wave numbers", std::to_string(cfg.k_min) + " " + std::to_string(cfg.k_max)},
        {"Driving update interval", std::to_string(cfg.update_interval)},
        {"Driving modes", std::to_string(pattern->modes().size())},
        {"Driving seed", std::to_string(cfg.seed)}};
    return e;
}

} // namespace physics
