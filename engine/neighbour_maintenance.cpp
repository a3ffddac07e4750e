#include "engine/neighbour_maintenance.hpp"

#include "engine/morton.hpp"

#include "physics/keep_where.hpp"
#include "physics/periodic.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace engine {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Into `order`, with `key` as scratch (both kept by the caller between sorts).
template <int Dim>
void morton_order(const Particles<Dim>& p, const Box<Dim>& box, std::vector<std::uint64_t>& key,
                  std::vector<std::uint32_t>& order) {
    const std::size_t n = p.size();
    std::array<const double*, Dim> pos;
    for (int d = 0; d < Dim; ++d)
        pos[d] = p.col(Field::position, d);
    morton_keys<Dim>(box, pos, n, key);
    order.resize(n);
    std::iota(order.begin(), order.end(), 0u);
    const auto& ids = p.ids();
    // A total order (ties by id), so the parallel sort's result is unique.
    tbb::parallel_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return key[a] != key[b] ? key[a] < key[b] : ids[a] < ids[b];
    });
}

} // namespace

template <int Dim>
NeighbourMaintenance<Dim>::NeighbourMaintenance(Box<Dim> box, double kernel_radius, double skin,
                                                std::size_t block_size)
    : box_(box), kernel_radius_(kernel_radius), skin_(skin), block_size_(block_size), search_(box) {
}

template <int Dim>
void NeighbourMaintenance<Dim>::rebuild(Particles<Dim>& p) {
    const std::size_t n = p.size();
    auto t0 = std::chrono::steady_clock::now();
    morton_order(p, box_, sort_key_, sort_order_);
    const auto& order = sort_order_;
    profile_.sort = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    p.permute(order);
    search_radius_.resize(n);
    const double* h = p.col(Field::smoothing_length);
    // A periodic box must be longer than twice every search radius: in a
    // small box the skin shrinks to fit (the kernel support itself must fit,
    // or the search refuses the box).
    double fit = std::numeric_limits<double>::infinity();
    for (int d = 0; d < Dim; ++d)
        if (box_.periodic[d]) fit = std::min(fit, 0.5 * box_.length(d) * (1.0 - 1e-9));
    for (std::size_t i = 0; i < n; ++i) {
        const double support = kernel_radius_ * h[i];
        search_radius_[i] = std::max(support, std::min(support * (1.0 + skin_), fit));
    }
    for (int d = 0; d < Dim; ++d) {
        const double* x = p.col(Field::position, d);
        x_build_[d].assign(x, x + n);
    }
    profile_.permute = seconds_since(t0);
    build_lists(n);
}

template <int Dim>
void NeighbourMaintenance<Dim>::restore(const Particles<Dim>& p,
                                        const std::array<std::vector<double>, Dim>& x_build,
                                        std::vector<double> search_radius) {
    const std::size_t n = p.size();
    for (int d = 0; d < Dim; ++d)
        if (x_build[d].size() != n)
            throw std::invalid_argument("neighbour reference positions hold " +
                                        std::to_string(x_build[d].size()) + " values for " +
                                        std::to_string(n) + " particles");
    if (search_radius.size() != n)
        throw std::invalid_argument("neighbour search radii hold " +
                                    std::to_string(search_radius.size()) + " values for " +
                                    std::to_string(n) + " particles");
    x_build_ = x_build;
    search_radius_ = std::move(search_radius);
    profile_ = {};
    build_lists(n);
}

template <int Dim>
void NeighbourMaintenance<Dim>::build_lists(std::size_t n) {
    std::array<const double*, Dim> x;
    for (int d = 0; d < Dim; ++d)
        x[d] = x_build_[d].data();
    auto t0 = std::chrono::steady_clock::now();
    search_.build(x, search_radius_.data(), n, lists_, &profile_.search_phases);
    profile_.search = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    // Filled by compact() in each step before any walk reads it (the graph
    // orders every later stage after it); empty until then, not a copy.
    resize_for_overwrite(interaction_index_, lists_.index.size());
    interaction_count_.assign(n, 0);

    // Halo of each block: the blocks holding its particles' neighbours.
    const std::size_t nb = block_count(n);
    halos_.resize(nb); // each cleared below: their storage is kept
    tbb::parallel_for(std::size_t(0), nb, [&](std::size_t b) {
        thread_local std::vector<std::uint8_t> mark;
        thread_local std::vector<std::uint32_t> block;
        mark.assign(nb, 0);
        mark[b] = 1;
        // The block's lists are one run of the index: each entry's block by
        // a multiplication (a division per entry cost more than the rest),
        // corrected where rounding crossed a multiple of the block size.
        const std::uint64_t size = block_size_;
        const double per_block = 1.0 / static_cast<double>(size);
        const std::uint32_t* index = lists_.index.data();
        const std::uint64_t end = lists_.offset[std::min(n, (b + 1) * block_size_)];
        constexpr std::uint64_t kChunk = 512;
        block.resize(kChunk);
        for (std::uint64_t k0 = lists_.offset[b * block_size_]; k0 < end; k0 += kChunk) {
            const std::size_t m = static_cast<std::size_t>(std::min(kChunk, end - k0));
            const std::uint32_t* j = index + k0;
            std::uint32_t* c = block.data();
#pragma omp simd
            for (std::size_t k = 0; k < m; ++k) {
                auto q = static_cast<std::uint64_t>(static_cast<double>(j[k]) * per_block);
                q -= static_cast<std::uint64_t>(q * size > j[k]);
                q += static_cast<std::uint64_t>((q + 1) * size <= j[k]);
                c[k] = static_cast<std::uint32_t>(q);
            }
            for (std::size_t k = 0; k < m; ++k)
                mark[c[k]] = 1;
        }
        halos_[b].clear();
        for (std::size_t c = 0; c < nb; ++c)
            if (mark[c]) halos_[b].push_back(static_cast<std::uint32_t>(c));
    });
    profile_.halos = seconds_since(t0);
    dmax_ = 0;
    stale_.assign(nb, 1); // the next check sees every block afresh
    block_drift2_.assign(nb, 0);
    block_need_.assign(nb, 0);
}

template <int Dim>
void NeighbourMaintenance<Dim>::compact(std::size_t first, std::size_t last,
                                        const std::array<const double*, Dim>& x, const double* h,
                                        const physics::PeriodicWrap<Dim>& wrap) {
    // 1e-10 relative in r^2: far above round-off, far below any kernel's tail.
    const double widen = 1.0 + 1e-10;
    const double R2 = kernel_radius_ * kernel_radius_ * widen;
    // Two passes per particle: the distance test over the candidates (gathers,
    // vectorised), then the compaction of the flagged (physics::keep_where).
    thread_local std::vector<std::uint32_t> inside, kept_scratch;
    const std::array<const double*, Dim> xs = x;
    for (std::size_t i = first; i < last; ++i) {
        const std::uint32_t* cand = lists_.index.data() + lists_.offset[i];
        const std::size_t nc = lists_.count(i);
        if (inside.size() < nc) inside.resize(nc);
        std::uint32_t* flag = inside.data();
        const double hi = h[i];
        double xi[Dim];
        for (int d = 0; d < Dim; ++d)
            xi[d] = xs[d][i];
#pragma omp simd
        for (std::size_t k = 0; k < nc; ++k) {
            const std::uint32_t j = cand[k];
            double r2 = 0;
            for (int d = 0; d < Dim; ++d) {
                const double dx = wrap.apply(xi[d] - xs[d][j], d);
                r2 += dx * dx;
            }
            const double hj = h[j];
            const double hmax = hi > hj ? hi : hj;
            flag[k] = r2 < R2 * hmax * hmax ? 1u : 0u;
        }
        // keep_where may write kKeepSlack entries past the row: into the
        // later rows of this range, rewritten after it; near the range's end
        // (another thread's rows) through a scratch row instead.
        std::uint32_t* row = interaction_index_.data() + lists_.offset[i];
        std::size_t kept;
        if (lists_.offset[i] + nc + physics::kKeepSlack <= lists_.offset[last]) {
            kept = physics::keep_where(flag, nc, cand, row);
        } else {
            if (kept_scratch.size() < nc + physics::kKeepSlack)
                kept_scratch.resize(nc + physics::kKeepSlack);
            kept = physics::keep_where(flag, nc, cand, kept_scratch.data());
            std::copy_n(kept_scratch.data(), kept, row);
        }
        interaction_count_[i] = static_cast<std::uint32_t>(kept);
    }
}

template <int Dim>
void NeighbourMaintenance<Dim>::compact(std::span<const std::uint32_t> particles,
                                        const std::array<const double*, Dim>& x, const double* h,
                                        const physics::PeriodicWrap<Dim>& wrap) {
    // Each run of consecutive particles at once: compact() writes its slack
    // only into rows it rewrites, so the rows between runs stay as they were.
    for (std::size_t k = 0; k < particles.size();) {
        std::size_t end = k + 1;
        while (end < particles.size() && particles[end] == particles[end - 1] + 1)
            ++end;
        compact(particles[k], particles[end - 1] + 1, x, h, wrap);
        k = end;
    }
}

template <int Dim>
void NeighbourMaintenance<Dim>::compact_all(const Particles<Dim>& p) {
    std::array<const double*, Dim> x;
    for (int d = 0; d < Dim; ++d)
        x[d] = p.col(Field::position, d);
    const physics::PeriodicWrap<Dim> wrap(box_.periods());
    const std::size_t n = p.size();
    tbb::parallel_for(std::size_t(0), block_count(n), [&](std::size_t b) {
        compact(b * block_size_, std::min(n, (b + 1) * block_size_), x,
                p.col(Field::smoothing_length), wrap);
    });
}

template <int Dim>
void NeighbourMaintenance<Dim>::touch(std::span<const std::uint32_t> blocks) {
    for (const std::uint32_t b : blocks)
        stale_[b] = 1;
}

template <int Dim>
bool NeighbourMaintenance<Dim>::valid(const Particles<Dim>& p, std::span<const double> lag) {
    if (!built()) return false;
    const std::size_t n = p.size();
    const std::size_t nb = block_count(n);
    if (!lag.empty() && lag.size() != nb)
        throw std::logic_error("neighbour check: " + std::to_string(lag.size()) + " lags for " +
                               std::to_string(nb) + " blocks");
    const physics::PeriodicWrap<Dim> wrap(box_.periods());
    const auto x = p.columns(Field::position);
    const double* h = p.col(Field::smoothing_length);
    // Per block: the largest squared drift since the build and the largest
    // R h (with room for h to grow by a few per cent during this step's
    // density solve) beyond the search radius; only where x or h changed.
    tbb::parallel_for(std::size_t(0), nb, [&](std::size_t b) {
        if (!stale_[b]) return;
        const std::size_t i1 = std::min(n, (b + 1) * block_size_);
        double d2 = 0, need = -std::numeric_limits<double>::infinity();
        for (std::size_t i = b * block_size_; i < i1; ++i) {
            double s = 0;
            for (int d = 0; d < Dim; ++d) {
                const double dx = wrap.apply(x[d][i] - x_build_[d][i], d);
                s += dx * dx;
            }
            d2 = std::max(d2, s);
            need = std::max(need, kernel_radius_ * h[i] * 1.03 - search_radius_[i]);
        }
        block_drift2_[b] = d2;
        block_need_[b] = need;
        stale_[b] = 0;
    });
    // Each block's drift bound: what its positions show, plus how far its
    // particles may have gone since they were written.
    dmax_ = 0;
    for (std::size_t b = 0; b < nb; ++b)
        dmax_ = std::max(dmax_, std::sqrt(block_drift2_[b]) + (lag.empty() ? 0.0 : lag[b]));
    for (std::size_t b = 0; b < nb; ++b)
        if (block_need_[b] + 2.0 * dmax_ > 0) return false;
    return true;
}

template class NeighbourMaintenance<1>;
template class NeighbourMaintenance<2>;
template class NeighbourMaintenance<3>;

} // namespace engine
