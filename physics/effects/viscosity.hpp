// Artificial viscosity and its switches as an effect: the pair terms are in
// the shared force walk (physics/hydro.hpp); each switch adds only the
// gradient terms and the switch-stage update it needs, so constant alpha runs
// no gradient and no switch stage at all.
#pragma once

#include "physics/effect.hpp"
#include "physics/gradients.hpp"
#include "physics/hydro.hpp"
#include "physics/kernels.hpp"
#include "physics/switch_gradients.hpp"
#include "physics/switches.hpp"

#include <string>
#include <type_traits>
#include <variant>

namespace physics {

struct ViscosityConst {
    double alpha = 1.0;
};
struct ViscosityMM97 { // Morris & Monaghan 1997, evolved
    SwitchLimits limits{0.1, 1.0, 0.1};
};
struct ViscosityCD10 { // Cullen & Dehnen 2010, from d(div v)/dt
    SwitchLimits limits{0.0, 1.0, 0.1};
};
struct ViscosityGradient { // the seed's -h div v / v_sig
    SwitchLimits limits{0.0, 1.0, 0.1};
};
using ViscositySwitch =
    std::variant<ViscosityConst, ViscosityMM97, ViscosityCD10, ViscosityGradient>;

inline std::string switch_name(const ViscositySwitch& s) {
    static const char* names[] = {"const", "mm97", "cd10", "tp"};
    return names[s.index()];
}

// The switches' v_sig: c_s, or in MHD the fast speed sqrt(c_s^2 + B^2/rho)
// that ideal MHD sets at the density stage (Field::signal_speed).
struct SwitchSignal {
    bool mhd = false;
    Field field() const { return mhd ? Field::signal_speed : Field::sound_speed; }
    Access access() const { return {{field()}, {}, {}}; }
    auto bind(const FieldView& v) const {
        const double* vw = v.own(field());
        return [=](std::size_t i) { return vw[i]; };
    }
};

namespace detail {
// div v in the gradient walk (mm97 and the gradient form).
template <int Dim>
GradientTerm<Dim> div_v_term() {
    using F = Field;
    return {{{F::velocity_pred, F::density, F::omega}, {F::velocity_pred, F::mass}, {F::div_v}},
            [](const FieldView& v) {
                const auto vel = v.halo3(F::velocity_pred);
                const double* m = v.halo(F::mass);
                const double* rho = v.own(F::density);
                const double* omega = v.own(F::omega);
                double* divv = v.write(F::div_v);
                return [=](const KernelPairs<Dim>& p) {
                    divv[p.i] = velocity_divergence(p, vel, m, rho[p.i], omega[p.i]);
                };
            }};
}

// Cullen & Dehnen's corrected gradients of v and of the last acceleration.
template <int Dim>
GradientTerm<Dim> cd10_gradient_term() {
    using F = Field;
    return {{{F::velocity_pred, F::acceleration_old},
             {F::velocity_pred, F::acceleration_old, F::mass},
             {F::div_v_corrected, F::ddivv_dt, F::shear2}},
            [](const FieldView& v) {
                const auto vel = v.halo3(F::velocity_pred);
                const auto acc = v.halo3(F::acceleration_old);
                const double* m = v.halo(F::mass);
                double* divc = v.write(F::div_v_corrected);
                double* ddivv = v.write(F::ddivv_dt);
                double* shear2 = v.write(F::shear2);
                return [=](const KernelPairs<Dim>& p) {
                    const auto g = corrected_velocity_gradients(p, vel, acc, m);
                    divc[p.i] = g.div_v;
                    ddivv[p.i] = g.ddivv_dt;
                    shear2[p.i] = g.shear2;
                };
            }};
}

template <int Dim, class K>
BlockBody<Dim> cd10_update(SwitchLimits lim, SwitchSignal signal) {
    using F = Field;
    return [=](const BlockContext<Dim>& ctx, const FieldView& v) {
        std::array<const double*, Dim> x;
        for (int d = 0; d < Dim; ++d)
            x[d] = v.halo(F::position, d);
        const double* m = v.halo(F::mass);
        const double* divc = v.halo(F::div_v_corrected);
        const double* h = v.own(F::smoothing_length);
        const double* rho = v.own(F::density);
        const double* ddivv = v.own(F::ddivv_dt);
        const double* shear2 = v.own(F::shear2);
        const double* aold = v.own(F::alpha_visc_old);
        double* alpha = v.write(F::alpha_visc);
        const auto vsig = signal.bind(v);
        for (const std::uint32_t i : ctx.active) {
            const double R =
                cd10_sign_ratio<Dim, K>(i, ctx.neighbours(i), x, h, m, rho[i], divc, ctx.wrap);
            const double xi = cd10_limiter(divc[i], R, shear2[i]);
            // CD10's h, in alpha_loc and in the decay time alike, is the kernel's support radius.
            const double H = K::radius * h[i];
            const double loc = cd10_alpha_loc(H, ddivv[i], xi, vsig(i), lim.alpha_max);
            alpha[i] = cd10_alpha(aold[i], ctx.dt_of(i), H, loc, vsig(i), lim);
        }
    };
}
} // namespace detail

// The viscosity effect for one switch. beta: the quadratic term of the force walk.
template <int Dim>
Effect<Dim> viscosity(const ViscositySwitch& sw, const AnyKernel& kernel, double beta, bool mhd) {
    using F = Field;
    Effect<Dim> e;
    e.name = "viscosity (" + switch_name(sw) + ")";
    e.owns = {F::alpha_visc};
    e.pair_terms.push_back(
        declare_pair_term("artificial viscosity", ArtificialViscosity{beta, mhd}));
    const SwitchSignal signal{mhd};
    std::visit(
        [&](const auto& s) {
            using S = std::decay_t<decltype(s)>;
            if constexpr (std::is_same_v<S, ViscosityConst>) {
                e.initial_values = {{F::alpha_visc, s.alpha}};
                return;
            } else {
                // Evolved switches start switched off and keep a start-of-step copy.
                const SwitchLimits lim = s.limits;
                e.owns |= FieldSet{F::alpha_visc_old};
                e.initial_values = {{F::alpha_visc, lim.alpha_min},
                                    {F::alpha_visc_old, lim.alpha_min}};
                e.keep = {{F::alpha_visc, F::alpha_visc_old}};
                Access update = signal.access();
                update.own |= FieldSet{F::alpha_visc_old, F::smoothing_length};
                update.writes = {F::alpha_visc};
                if constexpr (std::is_same_v<S, ViscosityCD10>) {
                    e.owns |=
                        FieldSet{F::acceleration_old, F::div_v_corrected, F::ddivv_dt, F::shear2};
                    e.keep.push_back({F::acceleration, F::acceleration_old});
                    e.gradient_terms.push_back(detail::cd10_gradient_term<Dim>());
                    update.own |= FieldSet{F::density, F::div_v_corrected, F::ddivv_dt, F::shear2};
                    update.halo = {F::position, F::mass, F::div_v_corrected};
                    std::visit(
                        [&](auto k) {
                            e.hooks.push_back({Stage::switches, update,
                                               detail::cd10_update<Dim, decltype(k)>(lim, signal)});
                        },
                        kernel);
                } else {
                    e.owns |= FieldSet{F::div_v};
                    e.gradient_terms.push_back(detail::div_v_term<Dim>());
                    update.own |= FieldSet{F::div_v};
                    constexpr bool mm97 = std::is_same_v<S, ViscosityMM97>;
                    e.hooks.push_back(
                        {Stage::switches, update,
                         [lim, signal](const BlockContext<Dim>& ctx, const FieldView& v) {
                             const double* h = v.own(F::smoothing_length);
                             const double* divv = v.own(F::div_v);
                             const double* aold = v.own(F::alpha_visc_old);
                             double* alpha = v.write(F::alpha_visc);
                             const auto vsig = signal.bind(v);
                             for (const std::uint32_t i : ctx.active)
                                 alpha[i] = mm97 ? mm97_alpha(aold[i], ctx.dt_of(i), h[i], divv[i],
                                                              vsig(i), lim)
                                                 : gradient_alpha(aold[i], ctx.dt_of(i), h[i],
                                                                  divv[i], vsig(i), lim);
                         }});
                }
            }
        },
        sw);
    add_mean_and_max(e.diagnostics, "alpha", F::alpha_visc);
    e.outputs = {{"ViscosityParameters", F::alpha_visc, physics::dimensions::none,
                  "Artificial viscosity parameters alpha of the particles"}};
    e.scheme = {{"Viscosity switch", switch_name(sw)}};
    return e;
}

} // namespace physics
