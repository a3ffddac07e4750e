// Ideal MHD (B/rho induction and Maxwell stress), artificial resistivity and
// its switches, the Borve tensile correction and divergence cleaning, each an
// effect of its own. Their pair terms are in the shared force walk; the
// difference and symmetric div B are that walk's by-products, so no effect
// walks the neighbours again for them.
#pragma once

#include "physics/effect.hpp"
#include "physics/effects/viscosity.hpp"
#include "physics/gradients.hpp"
#include "physics/mhd.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <variant>

namespace physics {

struct ResistivityConst {
    double alpha_B = 1.0;
};
struct ResistivityPM05 { // Price & Monaghan 2005, evolved
    double alpha_min = 0.0, alpha_max = 1.0;
};
struct ResistivityTP13 { // Tricco & Price 2013, alpha_B = h |grad B| / |B|
    double alpha_min = 0.0, alpha_max = 1.0;
};
using ResistivitySwitch = std::variant<ResistivityConst, ResistivityPM05, ResistivityTP13>;

inline std::string switch_name(const ResistivitySwitch& s) {
    static const char* names[] = {"const", "pm05", "tp13"};
    return names[s.index()];
}

struct MhdConfig {
    ResistivitySwitch resistivity = ResistivityTP13{};
    ResistiveSignal signal = ResistiveSignal::cross_velocity;
    bool cleaning = true; // constrained hyperbolic/parabolic cleaning (Tricco, Price & Bate 2016)
    double sigma = -1;    // cleaning damping; negative: by dimension (0.3 in 2D, 1 in 1D and 3D)
    double clean_factor = 1.0;      // c_h = f sqrt(c_s^2 + v_A^2)
    int clean_subcycles = 0;        // pseudo-time cleaning rounds after each step (0: none)
    bool tensile_correction = true; // Borve et al. 2001 with the beta ramp
};

// Tricco & Price (2012): sigma ~ 0.2-0.3 in 2D, 0.8-1.2 in 3D.
inline double default_cleaning_sigma(int dim) {
    return dim == 2 ? 0.3 : 1.0;
}

template <int Dim>
Effect<Dim> ideal_mhd() {
    using F = Field;
    Effect<Dim> e;
    e.name = "ideal MHD";
    e.requires_input = {F::B};
    e.owns = {F::B_over_rho, F::B_over_rho_half, F::B_over_rho_pred,
              F::dBrho_dt,   F::div_B,           F::signal_speed};
    // B from B/rho, and the fast speed the force walk reads at every neighbour.
    e.hooks.push_back(
        {Stage::density,
         {{F::density, F::B_over_rho_pred, F::sound_speed}, {}, {F::B, F::signal_speed}},
         [](const BlockContext<Dim>& ctx, const FieldView& v) {
             const double* rho = v.own(F::density);
             const auto brho = v.own3(F::B_over_rho_pred);
             const double* cs = v.own(F::sound_speed);
             std::array<double*, 3> B;
             for (int c = 0; c < 3; ++c)
                 B[c] = v.write(F::B, c);
             double* vw = v.write(F::signal_speed);
             for (const std::uint32_t i : ctx.active) {
                 double B2 = 0;
                 for (int c = 0; c < 3; ++c) {
                     B[c][i] = rho[i] * brho[c][i];
                     B2 += B[c][i] * B[c][i];
                 }
                 vw[i] = std::sqrt(cs[i] * cs[i] + B2 / rho[i]);
             }
         }});
    // The scene gives B; the engine evolves B/rho, set once rho is known.
    e.hooks.push_back({Stage::start,
                       {{F::B, F::density}, {}, {F::B_over_rho}},
                       [](const BlockContext<Dim>& ctx, const FieldView& v) {
                           const double* rho = v.own(F::density);
                           for (int c = 0; c < 3; ++c) {
                               const double* B = v.own(F::B, c);
                               double* brho = v.write(F::B_over_rho, c);
                               for (const std::uint32_t i : ctx.active)
                                   brho[i] = B[i] / rho[i];
                           }
                       }});
    e.pair_terms.push_back(declare_pair_term("Maxwell stress and induction", MagneticForce{}));
    e.force_terms.push_back({{{}, {}, {F::div_B}}, [](const FieldView& v) {
                                 double* divb = v.write(F::div_B);
                                 return [=](std::size_t i, const HydroForce<Dim>& f) {
                                     divb[i] = f.div_B;
                                 };
                             }});
    e.evolved = {{F::B_over_rho, F::B_over_rho_half, F::B_over_rho_pred, F::dBrho_dt}};

    const Access field_state{{F::B_over_rho, F::density, F::mass, F::velocity}, {}, {}};
    auto field_sum = [](auto per_particle) {
        return [per_particle](const BlockContext<Dim>& ctx, const FieldView& v) {
            const auto brho = v.own3(F::B_over_rho);
            const auto vel = v.own3(F::velocity);
            const double* rho = v.own(F::density);
            const double* m = v.own(F::mass);
            return block_sum(ctx, [&](std::size_t i) {
                double B2 = 0, vB = 0;
                for (int c = 0; c < 3; ++c) {
                    const double Bc = rho[i] * brho[c][i];
                    B2 += Bc * Bc;
                    vB += Bc * vel[c][i];
                }
                return per_particle(m[i], rho[i], B2, vB);
            });
        };
    };
    e.diagnostics.push_back(
        {"magnetic", Reduce::sum, true, field_state,
         field_sum([](double m, double rho, double B2, double) { return 0.5 * m * B2 / rho; })});
    e.diagnostics.push_back(
        {"cross_helicity", Reduce::sum, false, field_state,
         field_sum([](double m, double rho, double, double vB) { return m * vB / rho; })});
    const Access divb_state{{F::B_over_rho, F::density, F::smoothing_length, F::div_B}, {}, {}};
    auto divb_error = [](const FieldView& v) {
        const auto brho = v.own3(F::B_over_rho);
        const double* rho = v.own(F::density);
        const double* h = v.own(F::smoothing_length);
        const double* divb = v.own(F::div_B);
        return [=](std::size_t i) {
            double B2 = 0;
            for (int c = 0; c < 3; ++c)
                B2 += rho[i] * brho[c][i] * rho[i] * brho[c][i];
            return B2 > 0 ? h[i] * std::fabs(divb[i]) / std::sqrt(B2) : 0.0;
        };
    };
    e.diagnostics.push_back({"divb_error_mean", Reduce::mean, false, divb_state,
                             [divb_error](const BlockContext<Dim>& ctx, const FieldView& v) {
                                 return block_sum(ctx, divb_error(v));
                             }});
    e.diagnostics.push_back({"divb_error_max", Reduce::max, false, divb_state,
                             [divb_error](const BlockContext<Dim>& ctx, const FieldView& v) {
                                 return block_max(ctx, divb_error(v));
                             }});
    namespace dim = physics::dimensions;
    e.outputs = {{"MagneticFluxDensities", F::B_over_rho, dim::magnetic_field,
                  "Magnetic fields B of the particles, in units where the magnetic pressure is "
                  "B^2 / 2 (Gaussian B / sqrt(4 pi))",
                  F::density},
                 {"MagneticDivergences", F::div_B, dim::magnetic_divergence,
                  "SPH estimates of div B of the particles"}};
    return e;
}

namespace detail {
// The B gradient tensor in the gradient walk, reduced to what the switch reads.
template <int Dim, class Reduce>
GradientTerm<Dim> magnetic_gradient_term(Field out, Reduce reduce) {
    using F = Field;
    return {{{F::B, F::density, F::omega}, {F::B, F::mass}, {out}},
            [out, reduce](const FieldView& v) {
                const auto B = v.halo3(F::B);
                const double* m = v.halo(F::mass);
                const double* rho = v.own(F::density);
                const double* omega = v.own(F::omega);
                double* o = v.write(out);
                return [=](const KernelPairs<Dim>& p) {
                    o[p.i] = reduce(magnetic_gradient_tensor(p, B, m, rho[p.i], omega[p.i]));
                };
            }};
}
} // namespace detail

template <int Dim>
Effect<Dim> resistivity(const ResistivitySwitch& sw, ResistiveSignal signal) {
    using F = Field;
    Effect<Dim> e;
    e.name = "resistivity (" + switch_name(sw) + ")";
    e.owns = {F::alpha_B};
    e.pair_terms.push_back(
        declare_pair_term("artificial resistivity", ArtificialResistivity{signal}));
    using Tensor = std::array<std::array<double, 3>, 3>;
    if (const auto* c = std::get_if<ResistivityConst>(&sw)) {
        e.initial_values = {{F::alpha_B, c->alpha_B}};
    } else if (const auto* tp = std::get_if<ResistivityTP13>(&sw)) {
        const double lo = tp->alpha_min, hi = tp->alpha_max;
        e.owns |= FieldSet{F::grad_B_norm};
        e.initial_values = {{F::alpha_B, lo}};
        e.gradient_terms.push_back(
            detail::magnetic_gradient_term<Dim>(F::grad_B_norm, [](const Tensor& g) {
                double s = 0;
                for (const auto& row : g)
                    for (double x : row)
                        s += x * x;
                return std::sqrt(s); // Frobenius norm
            }));
        e.hooks.push_back({Stage::switches,
                           {{F::smoothing_length, F::grad_B_norm, F::B}, {}, {F::alpha_B}},
                           [lo, hi](const BlockContext<Dim>& ctx, const FieldView& v) {
                               const double* h = v.own(F::smoothing_length);
                               const double* gradb = v.own(F::grad_B_norm);
                               const auto B = v.own3(F::B);
                               double* aB = v.write(F::alpha_B);
                               for (const std::uint32_t i : ctx.active) {
                                   const double b = std::sqrt(
                                       B[0][i] * B[0][i] + B[1][i] * B[1][i] + B[2][i] * B[2][i]);
                                   aB[i] = tp13_alpha_b(h[i], gradb[i], b, lo, hi);
                               }
                           }});
    } else {
        const auto& pm = std::get<ResistivityPM05>(sw);
        const double lo = pm.alpha_min, hi = pm.alpha_max;
        e.owns |= FieldSet{F::alpha_B_old, F::pm05_source};
        e.initial_values = {{F::alpha_B, lo}, {F::alpha_B_old, lo}};
        e.keep = {{F::alpha_B, F::alpha_B_old}};
        e.gradient_terms.push_back(
            detail::magnetic_gradient_term<Dim>(F::pm05_source, [](const Tensor& g) {
                const double div = g[0][0] + g[1][1] + g[2][2];
                const double c0 = g[2][1] - g[1][2], c1 = g[0][2] - g[2][0], c2 = g[1][0] - g[0][1];
                return pm05_source(div, std::sqrt(c0 * c0 + c1 * c1 + c2 * c2));
            }));
        const SwitchSignal vsig_of{true};
        Access update = vsig_of.access();
        update.own |= FieldSet{F::alpha_B_old, F::smoothing_length, F::density, F::pm05_source};
        update.writes = {F::alpha_B};
        e.hooks.push_back({Stage::switches, update,
                           [lo, hi, vsig_of](const BlockContext<Dim>& ctx, const FieldView& v) {
                               const double* h = v.own(F::smoothing_length);
                               const double* rho = v.own(F::density);
                               const double* src = v.own(F::pm05_source);
                               const double* aold = v.own(F::alpha_B_old);
                               double* aB = v.write(F::alpha_B);
                               const auto vsig = vsig_of.bind(v);
                               for (const std::uint32_t i : ctx.active)
                                   aB[i] = pm05_alpha_b(aold[i], ctx.dt_of(i), h[i], rho[i], src[i],
                                                        vsig(i), lo, hi);
                           }});
    }
    add_mean_and_max(e.diagnostics, "alpha_b", F::alpha_B);
    e.outputs = {{"ResistivityParameters", F::alpha_B, physics::dimensions::none,
                  "Artificial resistivity parameters alpha_B of the particles"}};
    e.scheme = {{"Resistivity switch", switch_name(sw)}};
    return e;
}

// Borve et al. (2001): remove the force along B from the non-zero div B,
// -f(beta) B (div B)_sym / rho, with the beta ramp of borve_weight.
template <int Dim>
Effect<Dim> tensile_correction() {
    using F = Field;
    Effect<Dim> e;
    e.name = "Borve tensile correction";
    e.force_terms.push_back(
        {{{F::B, F::pressure, F::density}, {}, {F::acceleration}}, [](const FieldView& v) {
             const auto B = v.own3(F::B);
             const double* P = v.own(F::pressure);
             const double* rho = v.own(F::density);
             std::array<double*, 3> a;
             for (int d = 0; d < 3; ++d)
                 a[d] = v.write(F::acceleration, d);
             return [=](std::size_t i, const HydroForce<Dim>& f) {
                 const double B2 = B[0][i] * B[0][i] + B[1][i] * B[1][i] + B[2][i] * B[2][i];
                 const double fb = borve_weight(P[i], B2);
                 for (int d = 0; d < 3; ++d)
                     a[d][i] -= fb * B[d][i] * f.div_B_sym / rho[i];
             };
         }});
    e.scheme = {{"Tensile correction", "Borve et al. 2001"}};
    return e;
}

// Tricco, Price & Bate (2016): d(psi/c_h)/dt = -c_h div B - (psi/c_h)/tau - (psi/c_h) div v / 2,
// tau = h / (sigma c_h), c_h = f sqrt(c_s^2 + v_A^2); the cleaning wave limits the timestep.
template <int Dim>
Effect<Dim> divergence_cleaning(double sigma, double clean_factor, double courant) {
    using F = Field;
    Effect<Dim> e;
    e.name = "divergence cleaning";
    e.owns = {F::psi_ch, F::psi_ch_half, F::psi_ch_pred, F::dpsi_dt};
    e.pair_terms.push_back(declare_pair_term("cleaning force", CleaningForce{clean_factor}));
    // c_h = f v_fast, from the fast speed ideal MHD sets at the density stage.
    const Access speed{{F::smoothing_length, F::signal_speed}, {}, {}};
    auto cleaning_speed = [clean_factor](const FieldView& v) {
        const double* vw = v.own(F::signal_speed);
        return [=](std::size_t i) { return clean_factor * vw[i]; };
    };
    Access source = speed;
    source.own |= FieldSet{F::psi_ch_pred};
    source.writes = {F::dpsi_dt};
    e.force_terms.push_back({source, [sigma, cleaning_speed](const FieldView& v) {
                                 const double* h = v.own(F::smoothing_length);
                                 const double* psi = v.own(F::psi_ch_pred);
                                 double* dpsi = v.write(F::dpsi_dt);
                                 const auto ch_of = cleaning_speed(v);
                                 return [=](std::size_t i, const HydroForce<Dim>& f) {
                                     const double ch = ch_of(i);
                                     dpsi[i] = -ch * f.div_B - psi[i] * sigma * ch / h[i] -
                                               0.5 * psi[i] * f.div_v;
                                 };
                             }});
    e.evolved = {{F::psi_ch, F::psi_ch_half, F::psi_ch_pred, F::dpsi_dt}};
    e.timestep_limits.push_back(
        {"cleaning", speed,
         [courant, cleaning_speed](const BlockContext<Dim>& ctx, const FieldView& v, double* dt) {
             const double* h = v.own(F::smoothing_length);
             const auto ch = cleaning_speed(v);
             for (const std::uint32_t i : ctx.active)
                 if (ch(i) > 0) dt[i] = std::fmin(dt[i], courant * h[i] / ch(i));
         }});
    e.diagnostics.push_back({"psi_energy",
                             Reduce::sum,
                             false,
                             {{F::psi_ch, F::mass, F::density}, {}, {}},
                             [](const BlockContext<Dim>& ctx, const FieldView& v) {
                                 const double* psi = v.own(F::psi_ch);
                                 const double* m = v.own(F::mass);
                                 const double* rho = v.own(F::density);
                                 return block_sum(ctx, [&](std::size_t i) {
                                     return 0.5 * m[i] * psi[i] * psi[i] / rho[i];
                                 });
                             }});
    e.outputs = {{"DednerScalarsOverCleaningSpeeds", F::psi_ch, physics::dimensions::magnetic_field,
                  "Divergence-cleaning scalars psi / c_h of the particles (Tricco & Price 2012)"}};
    e.scheme = {{"Cleaning sigma", std::to_string(sigma)},
                {"Cleaning speed factor", std::to_string(clean_factor)}};
    return e;
}

// Cleaning subcycles (after Tricco, Price & Bate 2016, who iterate their
// cleaning with the fluid frozen to bring div B down to any level): after the
// closing kick, `rounds` pseudo-time steps of
//   d psi_a/ds = -dtau_a (div B_a + sigma psi_a / h_a),
//   d(B/rho)_a/ds = -dtau_a (grad psi)_a / rho_a,       dtau_a = courant h_a,
// at unit wave speed, in the conjugate pair of the force walk. Each particle
// takes its own Courant-limited step (local pseudo-time stepping: voids are
// cleaned as fast as shocks), and the weighted energy
// sum_a m_a (B_a^2 + psi_a^2) / (2 rho_a dtau_a) is still conserved pair by pair
// without damping, so the rounds are stable and only the divergent part of B
// loses energy. psi starts from zero at every step (it is not the evolved
// psi/c_h of the real-time cleaning). Each round is two walks: div B then psi
// (symplectic Euler), grad psi then B/rho. The last div B walk leaves its
// div B for the diagnostics.
namespace detail {
template <int Dim, class K>
Subcycles<Dim> cleaning_rounds(int rounds, double sigma, double courant) {
    using F = Field;
    auto dtau = std::make_shared<double>(0.0);
    Subcycles<Dim> sc;
    sc.name = "cleaning subcycles";
    sc.rounds = rounds;
    sc.setup = {"pseudo-time step",
                {{}, {}, {F::psi_subcycle}},
                [dtau, courant](const BlockContext<Dim>& ctx, const FieldView& v) {
                    double* psi = v.write(F::psi_subcycle);
                    for (const std::uint32_t i : ctx.active)
                        psi[i] = 0;
                    // The first graph run (dt = 0) only evaluates rates: leave B alone.
                    *dtau = ctx.dt > 0 ? courant : 0.0;
                }};
    // What each walk reads, as it declared it: the div B walk reads rho and
    // B/rho at its neighbours, the grad psi walk psi, 1/h and 1/(Omega rho^2).
    auto geometry = [](const FieldView& v, const BlockContext<Dim>& ctx) {
        SubcycleInputs<Dim> in;
        for (int d = 0; d < Dim; ++d)
            in.x[d] = v.halo(F::position, d);
        in.m = v.halo(F::mass);
        in.wrap = ctx.wrap;
        return in;
    };
    sc.walks.push_back({"div B",
                        {{F::smoothing_length, F::omega, F::psi_subcycle},
                         {F::position, F::mass, F::density, F::B_over_rho},
                         {F::psi_subcycle, F::div_B}},
                        [dtau, sigma, geometry](const BlockContext<Dim>& ctx, const FieldView& v) {
                            auto in = geometry(v, ctx);
                            in.h = v.own(F::smoothing_length);
                            in.omega = v.own(F::omega);
                            in.rho = v.halo(F::density);
                            in.B_over_rho = v.halo3(F::B_over_rho);
                            double* psi = v.write(F::psi_subcycle);
                            double* divb = v.write(F::div_B);
                            const double damping = std::exp(-sigma * *dtau);
                            for (const std::uint32_t i : ctx.active) {
                                const auto nb = ctx.neighbours(i);
                                divb[i] = difference_div_b<Dim, K>(i, nb.data(), nb.size(), in);
                                psi[i] = (psi[i] - *dtau * in.h[i] * divb[i]) * damping;
                            }
                        }});
    sc.walks.push_back({"grad psi",
                        {{F::B_over_rho, F::smoothing_length},
                         {F::position, F::mass, F::inv_h, F::inv_omega_rho2, F::psi_subcycle},
                         {F::B_over_rho}},
                        [dtau, geometry](const BlockContext<Dim>& ctx, const FieldView& v) {
                            auto in = geometry(v, ctx);
                            in.h = v.own(F::smoothing_length);
                            in.inv_h = v.halo(F::inv_h);
                            in.inv_omega_rho2 = v.halo(F::inv_omega_rho2);
                            in.psi = v.halo(F::psi_subcycle);
                            std::array<double*, 3> brho;
                            for (int c = 0; c < 3; ++c)
                                brho[c] = v.write(F::B_over_rho, c);
                            for (const std::uint32_t i : ctx.active) {
                                const auto nb = ctx.neighbours(i);
                                const auto g =
                                    psi_gradient_over_rho<Dim, K>(i, nb.data(), nb.size(), in);
                                for (int c = 0; c < 3; ++c)
                                    brho[c][i] += *dtau * in.h[i] * g[c];
                            }
                        }});
    return sc;
}
} // namespace detail

template <int Dim>
Effect<Dim> cleaning_subcycles(int rounds, double sigma, double courant, const AnyKernel& kernel) {
    Effect<Dim> e;
    e.name = "cleaning subcycles";
    e.owns = {Field::psi_subcycle};
    std::visit(
        [&](auto k) {
            e.subcycles.push_back(
                detail::cleaning_rounds<Dim, decltype(k)>(rounds, sigma, courant));
        },
        kernel);
    e.scheme = {{"Cleaning subcycles", std::to_string(rounds)}};
    return e;
}

} // namespace physics
