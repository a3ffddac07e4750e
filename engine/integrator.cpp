#include "engine/integrator.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace engine {

template <int Dim>
Integrator<Dim>::Integrator(const std::vector<physics::Effect<Dim>>& effects) {
    for (const auto& e : effects) {
        evolved_.insert(evolved_.end(), e.evolved.begin(), e.evolved.end());
        keep_.insert(keep_.end(), e.keep.begin(), e.keep.end());
    }
    for (std::size_t k = 0; k < evolved_.size(); ++k)
        if (evolved_[k].half == Field::velocity_half) velocity_ = static_cast<int>(k);
}

template <int Dim>
void Integrator<Dim>::start(Particles<Dim>& p) const {
    for (const auto& y : evolved_)
        for (int c = 0; c < p.components(y.value); ++c) {
            const double* v = p.col(y.value, c);
            std::copy(v, v + p.size(), p.col(y.half, c));
            std::copy(v, v + p.size(), p.col(y.pred, c));
        }
}

namespace {
// One global step dt: everyone opens with dt/2 and is predicted dt/2 further.
struct GlobalStep {
    double half, dt;
    const GlobalStep& at(std::size_t) const { return *this; }
    double drift() const { return dt; }
    static constexpr bool opens(std::size_t) { return true; }
    double kick(std::size_t) const { return half; }
    double predict(std::size_t) const { return half; }
};
// Individual steps, one block drifted from tick `from` (where it was left) to
// `next`: particle i opens where its step began at `from` (an opening kick
// waits until its block is next drifted: nothing changes its rates or values
// in between) and is predicted from its half-step time, mid-step, to `next`.
struct OwnSteps {
    const double *begin, *ticks;
    double from, next, delta;
    double drift() const { return (next - from) * delta; }
    bool opens(std::size_t i) const { return begin[i] == from; }
    double kick(std::size_t i) const { return 0.5 * ticks[i] * delta; }
    double predict(std::size_t i) const { return (next - begin[i] - 0.5 * ticks[i]) * delta; }
};
struct LazySteps {
    const double *begin, *ticks, *from;
    double next, delta;
    OwnSteps at(std::size_t b) const { return {begin, ticks, from[b], next, delta}; }
};
} // namespace

template <int Dim>
NonFinite Integrator<Dim>::open_and_drift(Particles<Dim>& p, const Box<Dim>& box, double dt,
                                          std::size_t blocks, std::size_t block_size) const {
    return sweep(
        p, box, GlobalStep{0.5 * dt, dt}, blocks, [](std::size_t k) { return k; }, block_size);
}

template <int Dim>
NonFinite Integrator<Dim>::open_and_drift(Particles<Dim>& p, const Box<Dim>& box, double next,
                                          double delta, std::span<const std::uint32_t> blocks,
                                          std::span<const double> from,
                                          std::size_t block_size) const {
    const LazySteps s{p.col(Field::step_begin), p.col(Field::step_ticks), from.data(), next, delta};
    return sweep(
        p, box, s, blocks.size(), [&](std::size_t k) { return blocks[k]; }, block_size);
}

template <int Dim>
double Integrator<Dim>::drift_speed(const Particles<Dim>& p, std::size_t b, std::size_t block_size,
                                    double from, double delta) const {
    if (velocity_ < 0) return 0;
    const physics::Evolved* it = &evolved_[static_cast<std::size_t>(velocity_)];
    const double* begin = p.col(Field::step_begin);
    const double* ticks = p.col(Field::step_ticks);
    const std::size_t i0 = b * block_size, i1 = std::min(p.size(), i0 + block_size);
    double v2max = 0;
    for (std::size_t i = i0; i < i1; ++i) {
        const bool opens = begin[i] == from;
        double v2 = 0;
        for (int d = 0; d < Dim; ++d) {
            const double v =
                opens ? p.col(it->value, d)[i] + 0.5 * ticks[i] * delta * p.col(it->rate, d)[i]
                      : p.col(it->half, d)[i];
            v2 += v * v;
        }
        v2max = std::max(v2max, v2);
    }
    // A hair wider: the opening kick rounds, and this is a bound.
    return std::sqrt(v2max) * (1.0 + 1e-12);
}

// Opening kick, prediction, drift and the start-of-step copies, per block.
// Every update y + c dy is one explicit fused multiply-add: the compiler may
// contract a * b + c differently in each schedule's loop, and the global and
// individual schemes must give the same bits with one level.
template <int Dim>
template <class Schedules, class BlockOf>
NonFinite Integrator<Dim>::sweep(Particles<Dim>& p, const Box<Dim>& box, const Schedules& steps,
                                 std::size_t count, const BlockOf& block_of,
                                 std::size_t block_size) const {
    const FieldSet written = drift_writes();
    std::vector<NonFinite> bad(count);
    tbb::parallel_for(std::size_t(0), count, [&](std::size_t slot) {
        const std::size_t b = block_of(slot);
        const auto s = steps.at(b);
        const double dt = s.drift();
        const std::size_t i0 = b * block_size, i1 = std::min(p.size(), i0 + block_size);
        for (const auto& y : evolved_)
            for (int c = 0; c < p.components(y.value); ++c) {
                const double* y0 = p.col(y.value, c);
                const double* dy = p.col(y.rate, c);
                double* yh = p.col(y.half, c);
                double* yp = p.col(y.pred, c);
                for (std::size_t i = i0; i < i1; ++i) {
                    if (s.opens(i)) yh[i] = std::fma(s.kick(i), dy[i], y0[i]);
                    yp[i] = std::fma(s.predict(i), dy[i], yh[i]);
                }
            }
        for (int d = 0; d < Dim; ++d) {
            double* x = p.col(Field::position, d);
            const double* vh = p.col(Field::velocity_half, d);
            const double L = box.length(d);
            for (std::size_t i = i0; i < i1; ++i) {
                double xn = std::fma(dt, vh[i], x[i]);
                if (box.periodic[d]) {
                    if (xn >= box.hi[d])
                        xn -= L;
                    else if (xn < box.lo[d])
                        xn += L;
                    // lo - 1e-17 + L rounds to hi: the box is [lo, hi).
                    if (xn >= box.hi[d]) xn = box.lo[d];
                }
                x[i] = xn;
            }
        }
        for (const auto& k : keep_)
            for (int c = 0; c < p.components(k.from); ++c) {
                const double* from = p.col(k.from, c);
                double* to = p.col(k.to, c);
                for (std::size_t i = i0; i < i1; ++i)
                    if (s.opens(i)) to[i] = from[i];
            }
        // Checked while the block is still in cache: positions and predictions
        // (a non-finite half step or rate makes the prediction non-finite too).
        bool finite = true;
        auto scan = [&](Field f) {
            for (int c = 0; c < p.components(f); ++c) {
                const double* y = p.col(f, c);
                bool ok = true;
#pragma omp simd reduction(&& : ok)
                for (std::size_t i = i0; i < i1; ++i)
                    ok = ok && std::isfinite(y[i]);
                finite = finite && ok;
            }
        };
        scan(Field::position);
        for (const auto& y : evolved_)
            scan(y.pred);
        if (!finite) {
            std::vector<std::uint32_t> range(i1 - i0);
            for (std::size_t i = i0; i < i1; ++i)
                range[i - i0] = static_cast<std::uint32_t>(i);
            bad[slot] = first_non_finite(p, written, range);
        }
    });
    for (const NonFinite& f : bad)
        if (f.found()) return f;
    return {};
}

template <int Dim>
void Integrator<Dim>::shorten(Particles<Dim>& p, std::span<const std::uint32_t> index,
                              std::span<const double> old_ticks, double delta) const {
    const double* ticks = p.col(Field::step_ticks);
    for (const auto& y : evolved_)
        for (int c = 0; c < p.components(y.value); ++c) {
            double* yh = p.col(y.half, c);
            const double* dy = p.col(y.rate, c);
            for (std::size_t k = 0; k < index.size(); ++k) {
                const std::uint32_t i = index[k];
                yh[i] -= 0.5 * (old_ticks[k] - ticks[i]) * delta * dy[i];
            }
        }
}

template <int Dim>
void Integrator<Dim>::close(Particles<Dim>& p, double dt, std::span<const std::uint32_t> active,
                            std::span<const double> step) const {
    // Reads the start-of-step half-step values, so a repeated step gives the same result.
    const double half = 0.5 * dt;
    for (const auto& y : evolved_)
        for (int c = 0; c < p.components(y.value); ++c) {
            double* out = p.col(y.value, c);
            const double* yh = p.col(y.half, c);
            const double* dy = p.col(y.rate, c);
            if (step.empty())
                for (const std::uint32_t i : active)
                    out[i] = std::fma(half, dy[i], yh[i]);
            else
                for (const std::uint32_t i : active)
                    out[i] = std::fma(0.5 * step[i], dy[i], yh[i]);
        }
}

template <int Dim>
physics::Access Integrator<Dim>::closing_access() const {
    physics::Access a;
    for (const auto& y : evolved_) {
        a.own |= FieldSet{y.half, y.rate};
        a.writes.set(y.value);
    }
    return a;
}

template <int Dim>
FieldSet Integrator<Dim>::drift_writes() const {
    FieldSet w{Field::position};
    for (const auto& y : evolved_)
        w |= FieldSet{y.half, y.pred};
    for (const auto& k : keep_)
        w.set(k.to);
    return w;
}

template class Integrator<1>;
template class Integrator<2>;
template class Integrator<3>;

} // namespace engine
