// Artificial conductivity (Price 2008) and its switches as an effect: pair
// terms in the shared force walk, the energy gradient in the gradient walk
// only for the switches that read it.
#pragma once

#include "physics/effect.hpp"
#include "physics/gradients.hpp"
#include "physics/hydro.hpp"
#include "physics/switches.hpp"

#include <string>
#include <type_traits>
#include <variant>

namespace physics {

struct ConductivityConst {
    double alpha_u = 1.0;
};
struct ConductivityPrice08 { // Price 2008, Laplacian-of-u source, evolved
    SwitchLimits limits{0.0, 1.0, 0.1};
};
struct ConductivityGradient { // the seed's h |grad u| / |u|
    SwitchLimits limits{0.0, 1.0, 0.1};
};
using ConductivitySwitch =
    std::variant<ConductivityConst, ConductivityPrice08, ConductivityGradient>;

inline std::string switch_name(const ConductivitySwitch& s) {
    static const char* names[] = {"const", "price08", "tp"};
    return names[s.index()];
}

template <int Dim>
Effect<Dim> conduction(const ConductivitySwitch& sw) {
    using F = Field;
    Effect<Dim> e;
    e.name = "conduction (" + switch_name(sw) + ")";
    e.owns = {F::alpha_cond};
    e.pair_terms.push_back(declare_pair_term("artificial conductivity", ArtificialConductivity{}));
    std::visit(
        [&](const auto& s) {
            using S = std::decay_t<decltype(s)>;
            if constexpr (std::is_same_v<S, ConductivityConst>) {
                e.initial_values = {{F::alpha_cond, s.alpha_u}};
            } else {
                constexpr bool price08 = std::is_same_v<S, ConductivityPrice08>;
                const SwitchLimits lim = s.limits;
                const Field input = price08 ? F::laplacian_u : F::grad_u_norm;
                e.owns |= FieldSet{input};
                e.initial_values = {{F::alpha_cond, lim.alpha_min}};
                e.gradient_terms.push_back({{{F::internal_energy_pred, F::density, F::omega},
                                             {F::internal_energy_pred, F::mass, F::density},
                                             {input}},
                                            [input](const FieldView& v) {
                                                const double* u = v.halo(F::internal_energy_pred);
                                                const double* m = v.halo(F::mass);
                                                const double* rho = v.halo(F::density);
                                                const double* omega = v.own(F::omega);
                                                double* out = v.write(input);
                                                return [=](const KernelPairs<Dim>& p) {
                                                    const auto g =
                                                        energy_gradient(p, u, m, rho, omega[p.i]);
                                                    out[p.i] =
                                                        price08 ? g.laplacian_u : g.grad_u_norm;
                                                };
                                            }});
                Access update{
                    {F::smoothing_length, F::internal_energy_pred, input}, {}, {F::alpha_cond}};
                if constexpr (price08) {
                    e.owns |= FieldSet{F::alpha_cond_old};
                    e.initial_values.push_back({F::alpha_cond_old, lim.alpha_min});
                    e.keep = {{F::alpha_cond, F::alpha_cond_old}};
                    update.own |= FieldSet{F::alpha_cond_old, F::sound_speed};
                }
                e.hooks.push_back({Stage::switches, update,
                                   [lim, input](const BlockContext<Dim>& ctx, const FieldView& v) {
                                       const double* h = v.own(F::smoothing_length);
                                       const double* u = v.own(F::internal_energy_pred);
                                       const double* in = v.own(input);
                                       double* au = v.write(F::alpha_cond);
                                       if constexpr (price08) {
                                           const double* aold = v.own(F::alpha_cond_old);
                                           const double* cs = v.own(F::sound_speed);
                                           for (const std::uint32_t i : ctx.active)
                                               au[i] = price08_alpha_u(aold[i], ctx.dt_of(i), h[i],
                                                                       in[i], u[i], cs[i], lim);
                                       } else {
                                           for (const std::uint32_t i : ctx.active)
                                               au[i] = gradient_alpha_u(h[i], in[i], u[i], lim);
                                       }
                                   }});
            }
        },
        sw);
    add_mean_and_max(e.diagnostics, "alpha_u", F::alpha_cond);
    e.outputs = {{"ConductivityParameters", F::alpha_cond, physics::dimensions::none,
                  "Artificial conductivity parameters alpha_u of the particles"}};
    e.scheme = {{"Conductivity switch", switch_name(sw)}};
    return e;
}

} // namespace physics
