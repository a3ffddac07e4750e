// The shared force walk: one pair geometry per pair, and a compile-time fold
// of the scene's pair terms over it (physics/pair_term.hpp). Per particle, one
// gather-only loop over the interaction list sums every term; then each term
// finishes, the shared derivatives are stored, and the effects' own-particle
// terms run.
//
// The loop keeps GCC's vectoriser: every per-pair value is a local computed
// by value, the sums are named scalars in the simd reduction (a fixed file of
// them; those no term fills are dead and removed), and sums a term does not
// fill are -0.0, which x + (-0.0) = x folds away exactly.
#pragma once

#include "physics/effect.hpp"
#include "physics/math.hpp"
#include "physics/pair_term.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <tuple>
#include <utility>
#include <vector>

namespace engine::passes {

using physics::Field;
using physics::FieldView;

template <int Dim>
using BoundForceTerm = std::function<void(std::size_t, const physics::HydroForce<Dim>&)>;

// What the pair geometry reads, at the particle and at its neighbours.
inline physics::Access pair_geometry_access(bool mhd) {
    physics::FieldSet reads{Field::position, Field::velocity_pred, Field::mass,
                            Field::inv_h,    Field::density,       Field::omega,
                            Field::pressure, Field::inv_omega_rho2};
    reads |= mhd ? physics::FieldSet{Field::signal_speed, Field::B}
                 : physics::FieldSet{Field::sound_speed};
    return {reads, reads, {}};
}

// The columns of the shared pair geometry, bound once per block.
// Mhd: three velocity components in any dimension, the fast speed as the
// signal speed, and B gathered.
template <int Dim, bool Mhd>
struct PairGeometry {
    static constexpr int VDim = Mhd ? 3 : Dim;
    const double *x0, *x1, *x2, *v0, *v1, *v2;
    const double *m, *inv_h, *rho, *omega, *orho2, *P, *vw, *B0, *B1, *B2;
    physics::PeriodicWrap<Dim> wrap;

    static PairGeometry bind(const FieldView& v, const physics::PeriodicWrap<Dim>& wrap) {
        auto x = [&](int d) { return v.halo(Field::position, d < Dim ? d : 0); };
        auto vel = [&](int d) { return v.halo(Field::velocity_pred, d < VDim ? d : 0); };
        auto B = [&](int c) { return Mhd ? v.halo(Field::B, c) : nullptr; };
        return {x(0),
                x(1),
                x(2),
                vel(0),
                vel(1),
                vel(2),
                v.halo(Field::mass),
                v.halo(Field::inv_h),
                v.halo(Field::density),
                v.halo(Field::omega),
                v.halo(Field::inv_omega_rho2),
                v.halo(Field::pressure),
                v.halo(Mhd ? Field::signal_speed : Field::sound_speed),
                B(0),
                B(1),
                B(2),
                wrap};
    }

    physics::PairOrigin origin(std::size_t i) const {
        physics::PairOrigin a;
        a.index = i;
        a.x[0] = x0[i], a.x[1] = Dim > 1 ? x1[i] : 0.0, a.x[2] = Dim > 2 ? x2[i] : 0.0;
        a.v[0] = v0[i], a.v[1] = VDim > 1 ? v1[i] : 0.0, a.v[2] = VDim > 2 ? v2[i] : 0.0;
        a.inv_h = inv_h[i];
        a.rho = rho[i];
        a.omega = omega[i];
        a.inv_omega_rho2 = orho2[i];
        return a;
    }

    // fnorm_a: the kernel's normalisation over h_a^(Dim+1).
    template <class K>
    [[gnu::always_inline]] physics::Pair pair(const physics::PairOrigin& a, double fnorm_a,
                                              std::uint32_t j) const {
        physics::Pair p;
        p.b = j;
        // Every member assigned one by one: a block initialisation of the
        // unused ones would keep the pair in memory and stop the loop vectorising.
        p.dx[0] = wrap.apply(a.x[0] - x0[j], 0);
        p.dx[1] = Dim > 1 ? wrap.apply(a.x[1] - x1[j], Dim > 1 ? 1 : 0) : 0.0;
        p.dx[2] = Dim > 2 ? wrap.apply(a.x[2] - x2[j], Dim > 2 ? 2 : 0) : 0.0;
        p.dv[0] = a.v[0] - v0[j];
        p.dv[1] = VDim > 1 ? a.v[1] - v1[j] : 0.0;
        p.dv[2] = VDim > 2 ? a.v[2] - v2[j] : 0.0;
        const double r2 = p.dx[0] * p.dx[0] + p.dx[1] * p.dx[1] + p.dx[2] * p.dx[2];
        p.r = std::sqrt(r2);
        p.rinv = p.r > 0 ? 1.0 / p.r : 0.0;
        const double hbinv = inv_h[j];
        const double qa = p.r * a.inv_h, qb = p.r * hbinv;
        const bool in_a = qa < K::radius, in_b = qb < K::radius;
        p.Fa = in_a ? fnorm_a * K::template dshape<Dim>(qa) : 0.0;
        p.Fb = in_b ? K::template norm<Dim>() * physics::ipow<Dim + 1>(hbinv) *
                          K::template dshape<Dim>(qb)
                    : 0.0;
        p.mb = (in_a || in_b) && p.r > 0 ? m[j] : 0.0;
        p.Fa_o = p.Fa * a.inv_omega_rho2;
        p.Fb_o = p.Fb * orho2[j];
        p.vdotr = (p.dv[0] * p.dx[0] + p.dv[1] * p.dx[1] + p.dv[2] * p.dx[2]) * p.rinv;
        p.rho_b = rho[j];
        p.P_b = P[j];
        p.vw_b = vw[j];
        p.B_b[0] = Mhd ? B0[j] : 0.0;
        p.B_b[1] = Mhd ? B1[j] : 0.0;
        p.B_b[2] = Mhd ? B2[j] : 0.0;
        return p;
    }
};

// What a term's pair() returns.
template <class Term>
using PairSumOf = decltype(std::declval<const typename Term::Bound&>().pair(
    std::declval<const typename Term::Bound::A&>(), std::declval<const physics::Pair&>()));

// The fold over the terms Terms... for one kernel and dimension.
template <int Dim, class K, class... Terms>
struct ForceWalk {
    using Bound = std::tuple<typename Terms::Bound...>;
    using Own = std::tuple<typename Terms::Bound::A...>;
    static constexpr bool mhd = (Terms::outputs.magnetic || ...);
    static constexpr int velocity_components = mhd ? 3 : Dim;
    static constexpr bool energy = (Terms::outputs.evolves_energy || ...);
    static constexpr bool induction = (Terms::outputs.induction || ...);
    static constexpr bool signal = (Terms::outputs.signal || ...);
    static constexpr bool has_stress = (Terms::outputs.stress || ...);
    static constexpr int own_slots = 8; // the reduction file's private sums
    static constexpr std::array<int, sizeof...(Terms) + 1> own_offset = [] {
        constexpr int counts[] = {PairSumOf<Terms>::own_count...};
        std::array<int, sizeof...(Terms) + 1> o{};
        for (std::size_t t = 0; t < sizeof...(Terms); ++t)
            o[t + 1] = o[t] + counts[t];
        return o;
    }();
    static_assert(own_offset[sizeof...(Terms)] <= own_slots,
                  "the pair terms' private sums exceed the walk's reduction file: raise own_slots");
    using Geometry = PairGeometry<Dim, mhd>;

    // One pair's sums over every term, carried by value from term to term:
    // starting from -0.0, the sums no term fills fold away (x + -0.0 = x).
    struct Running {
        double stress_a = -0.0, stress_b = -0.0, radial = -0.0, accel[3] = {-0.0, -0.0, -0.0},
               dudt = -0.0;
        double dBrho_dt[3] = {-0.0, -0.0, -0.0}, vsig = 0;
        double own[own_slots] = {-0.0, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0};
    };
    template <std::size_t I>
    [[gnu::always_inline]] static Running add_terms(const Bound& b, const Own& own,
                                                    const physics::Pair& p, Running acc) {
        if constexpr (I == sizeof...(Terms)) {
            return acc;
        } else {
            using T = std::tuple_element_t<I, std::tuple<Terms...>>;
            constexpr physics::PairOutputs out = T::outputs;
            const auto s = std::get<I>(b).pair(std::get<I>(own), p);
            if constexpr (out.stress) acc.stress_a += s.stress_a, acc.stress_b += s.stress_b;
            if constexpr (out.radial) acc.radial += s.radial;
            if constexpr (out.accel)
                for (int c = 0; c < 3; ++c)
                    acc.accel[c] += s.accel[c];
            if constexpr (out.dudt && energy) acc.dudt += s.dudt; // heating only where u evolves
            if constexpr (out.induction)
                for (int c = 0; c < 3; ++c)
                    acc.dBrho_dt[c] += s.dBrho_dt[c];
            if constexpr (out.signal) acc.vsig = s.vsig > acc.vsig ? s.vsig : acc.vsig;
            for (int k = 0; k < s.own_count; ++k)
                acc.own[own_offset[I] + k] = s.own[k];
            return add_terms<I + 1>(b, own, p, acc);
        }
    }

    template <std::size_t... I>
    static Own own_of(const Bound& b, const physics::PairOrigin& a, std::index_sequence<I...>) {
        return {std::get<I>(b).own(a)...};
    }
    template <std::size_t... I>
    static void finish(const Bound& b, const Own& own, const physics::PairOrigin& a,
                       const double* sums, physics::HydroForce<Dim>& f, std::index_sequence<I...>) {
        (std::get<I>(b).finish(std::get<I>(own), a, sums + own_offset[I], f), ...);
    }

    // Particle i's shared derivatives and by-products from its interaction list.
    static physics::HydroForce<Dim> particle(std::size_t i, const std::uint32_t* nbr,
                                             std::size_t nn, const Geometry& geometry,
                                             const Bound& bound) {
        constexpr auto terms = std::index_sequence_for<Terms...>{};
        // Local copies, so that the loop reads every column pointer from a register.
        const Geometry g = geometry;
        const Bound b = bound;
        const physics::PairOrigin a = g.origin(i);
        const Own own = own_of(b, a, terms);
        const double fnorm_a = K::template norm<Dim>() * physics::ipow<Dim + 1>(a.inv_h);
        double a0 = 0, a1 = 0, a2 = 0, du = 0, dB0 = 0, dB1 = 0, dB2 = 0, vs = 0;
        double o0 = 0, o1 = 0, o2 = 0, o3 = 0, o4 = 0, o5 = 0, o6 = 0, o7 = 0;
#pragma omp simd reduction(+ : a0, a1, a2, du, dB0, dB1, dB2, o0, o1, o2, o3, o4, o5, o6, o7) \
    reduction(max : vs)
        for (std::size_t k = 0; k < nn; ++k) {
            const physics::Pair p = g.template pair<K>(a, fnorm_a, nbr[k]);
            const Running s = add_terms<0>(b, own, p, Running{});
            const double stress = -p.mb * (s.stress_a * p.Fa_o + s.stress_b * p.Fb_o);
            const double rr = (s.radial + (has_stress ? stress : -0.0)) * p.rinv;
            a0 += rr * p.dx[0] + s.accel[0];
            a1 += (Dim > 1 ? rr * p.dx[1] : -0.0) + s.accel[1];
            a2 += (Dim > 2 ? rr * p.dx[2] : -0.0) + s.accel[2];
            du += s.dudt;
            dB0 += s.dBrho_dt[0];
            dB1 += s.dBrho_dt[1];
            dB2 += s.dBrho_dt[2];
            vs = s.vsig > vs ? s.vsig : vs;
            o0 += s.own[0];
            o1 += s.own[1];
            o2 += s.own[2];
            o3 += s.own[3];
            o4 += s.own[4];
            o5 += s.own[5];
            o6 += s.own[6];
            o7 += s.own[7];
        }
        physics::HydroForce<Dim> f;
        f.a[0] = a0, f.a[1] = a1, f.a[2] = a2;
        // Only the sums the walk keeps: a sum set here but never stored would
        // still be computed, since the own-particle terms see the whole f.
        if constexpr (energy) f.dudt = du;
        if constexpr (induction) f.dBrho_dt[0] = dB0, f.dBrho_dt[1] = dB1, f.dBrho_dt[2] = dB2;
        if constexpr (signal) f.vsig_max = vs;
        const double sums[own_slots] = {o0, o1, o2, o3, o4, o5, o6, o7};
        finish(b, own, a, sums, f, terms);
        return f;
    }

    // What the walk itself stores, beside what its terms read.
    static physics::Access store_access() {
        physics::FieldSet writes{Field::acceleration};
        if (energy) writes.set(Field::dudt);
        if (induction) writes.set(Field::dBrho_dt);
        if (signal) writes.set(Field::vsig_max);
        return {{}, {}, writes};
    }

    // Every active particle of the block: the walk, its stores, then the own-particle terms.
    static void block(const physics::BlockContext<Dim>& ctx, const FieldView& geometry_view,
                      const FieldView& store_view, const Bound& bound,
                      const std::vector<BoundForceTerm<Dim>>& own_terms) {
        constexpr int nv = velocity_components;
        const Geometry geometry = Geometry::bind(geometry_view, ctx.wrap);
        std::array<double*, 3> acc{}, dB{};
        for (int d = 0; d < nv; ++d)
            acc[d] = store_view.write(Field::acceleration, d);
        if constexpr (induction)
            for (int c = 0; c < 3; ++c)
                dB[c] = store_view.write(Field::dBrho_dt, c);
        double* dudt_out = energy ? store_view.write(Field::dudt) : nullptr;
        double* vsig_out = signal ? store_view.write(Field::vsig_max) : nullptr;
        for (const std::uint32_t i : ctx.active) {
            const auto nb = ctx.neighbours(i);
            const auto f = particle(i, nb.data(), nb.size(), geometry, bound);
            for (int d = 0; d < nv; ++d)
                acc[d][i] = f.a[d];
            if constexpr (induction)
                for (int c = 0; c < 3; ++c)
                    dB[c][i] = f.dBrho_dt[c];
            if constexpr (energy) dudt_out[i] = f.dudt;
            if constexpr (signal) vsig_out[i] = f.vsig_max;
            for (const auto& term : own_terms)
                term(i, f);
        }
    }
};

} // namespace engine::passes
