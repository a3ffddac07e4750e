// The shared neighbour passes that every effect feeds (docs/design.md section 6):
// the density and grad-h solve and the gradient walk (the force walk is
// engine/force_walk.hpp). Each is a plain loop over a block's active particles
// calling per-particle physics; effects add their terms through the
// declarations of physics/effect.hpp.
#pragma once

#include "physics/density.hpp"
#include "physics/effect.hpp"
#include "physics/gradients.hpp"

#include <functional>
#include <vector>

namespace engine::passes {

using physics::Access;
using physics::BlockContext;
using physics::Field;
using physics::FieldSet;
using physics::FieldView;

// What the density solve reads and writes.
inline Access density_access() {
    return {{Field::position, Field::mass, Field::smoothing_length},
            {Field::position, Field::mass},
            {Field::smoothing_length, Field::density, Field::omega, Field::inv_h,
             Field::inv_omega_rho2}};
}

struct DensityTally {
    std::size_t evaluations = 0;
    std::size_t bisections = 0; // solves where Newton-Raphson gave way to bisection
    long unconverged = -1;      // the first particle whose solve failed, or -1
    long first_limited = -1;    // the first particle whose h wanted more than its list holds
    bool h_limited = false;     // some h wanted more than the lists hold: rebuild and rerun
};

// rho, Omega and h by Newton-Raphson; h_max keeps each solve inside its list
// (the list holds every b within R h_a as long as R h_a + 2 dmax <= r_s).
template <int Dim, class K>
DensityTally density_block(const BlockContext<Dim>& ctx, const FieldView& v,
                           const double* search_radius, double dmax, double hfact,
                           double tolerance) {
    physics::DensityInputs<Dim> in;
    for (int d = 0; d < Dim; ++d)
        in.x[d] = v.halo(Field::position, d);
    in.m = v.halo(Field::mass);
    in.wrap = ctx.wrap;
    physics::DensityParams prm;
    prm.hfact = hfact;
    prm.tolerance = tolerance;
    double* h = v.write(Field::smoothing_length);
    double* rho = v.write(Field::density);
    double* omega = v.write(Field::omega);
    double* inv_h = v.write(Field::inv_h);
    double* inv_omega_rho2 = v.write(Field::inv_omega_rho2);
    thread_local std::vector<double> r2;
    DensityTally tally;
    for (const std::uint32_t i : ctx.active) {
        const auto nb = ctx.candidates(i);
        r2.resize(nb.size());
        prm.h_max = (search_radius[i] - 2.0 * dmax) / K::radius;
        const auto res =
            physics::solve_density<Dim, K>(i, nb.data(), nb.size(), in, h[i], prm, r2.data());
        h[i] = res.h;
        rho[i] = res.rho;
        omega[i] = res.omega;
        inv_h[i] = 1.0 / res.h;
        inv_omega_rho2[i] = 1.0 / (res.omega * res.rho * res.rho);
        tally.evaluations += static_cast<std::size_t>(res.evaluations);
        tally.bisections += res.bisected ? 1 : 0;
        if (!res.converged && !res.h_limited && tally.unconverged < 0)
            tally.unconverged = static_cast<long>(i);
        if (res.h_limited && tally.first_limited < 0) tally.first_limited = static_cast<long>(i);
        tally.h_limited |= res.h_limited;
    }
    return tally;
}

// The kernel-pair geometry every gradient term shares.
inline Access gradient_geometry_access() {
    return {{Field::position, Field::smoothing_length}, {Field::position}, {}};
}

template <int Dim>
using BoundGradientTerm = std::function<void(const physics::KernelPairs<Dim>&)>;

// One walk: the pairs of particle i are gathered once, then every term sums over them.
template <int Dim, class K>
void gradient_block(const BlockContext<Dim>& ctx, const FieldView& geometry,
                    const std::vector<BoundGradientTerm<Dim>>& terms) {
    std::array<const double*, Dim> x;
    for (int d = 0; d < Dim; ++d)
        x[d] = geometry.halo(Field::position, d);
    const double* h = geometry.own(Field::smoothing_length);
    thread_local physics::KernelPairs<Dim> pairs;
    for (const std::uint32_t i : ctx.active) {
        physics::gather_kernel_pairs<Dim, K>(i, ctx.neighbours(i), x, h, ctx.wrap, pairs);
        for (const auto& term : terms)
            term(pairs);
    }
}

} // namespace engine::passes
