// Reference neighbour searches for tests and benchmarks: nanoflann's KD-tree
// with periodic images (the engine's first search) and an O(n^2) scan, both
// with the semantics of engine::NeighbourSearch (b is a's neighbour if either
// search sphere holds the other), so its lists can be checked against them.
#include "support/reference_neighbours.hpp"
#include "engine/timers.hpp"

#include <nanoflann.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace testing_support {
namespace {

using engine::NeighbourLists;
using engine::resize_for_overwrite;

template <int Dim>
struct SoaCloud {
    std::array<const double*, Dim> x;
    std::size_t n;
    std::size_t kdtree_get_point_count() const { return n; }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return x[d][i]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const {
        return false;
    }
};

template <int Dim>
using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, SoaCloud<Dim>>,
                                        SoaCloud<Dim>, Dim, std::uint32_t>;

} // namespace

namespace {

// Merges the directed lists (b within r_s,a of a) with their transpose so that
// every list holds b if either particle's sphere contains the other.
engine::NeighbourLists symmetrise(std::vector<std::vector<std::uint32_t>>& directed) {
    const std::size_t n = directed.size();
    std::vector<std::uint64_t> tcount(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
        for (auto j : directed[i])
            ++tcount[j + 1];
    for (std::size_t i = 0; i < n; ++i)
        tcount[i + 1] += tcount[i];
    std::vector<std::uint32_t> transpose(tcount[n]);
    {
        std::vector<std::uint64_t> fill(tcount.begin(), tcount.end() - 1);
        for (std::size_t i = 0; i < n; ++i) // i ascending: each transposed list is sorted
            for (auto j : directed[i])
                transpose[fill[j]++] = static_cast<std::uint32_t>(i);
    }
    // Union of each sorted directed list with its sorted transposed list,
    // counted first and then written straight into the CSR arrays.
    auto transposed = [&](std::size_t i) {
        return std::pair{transpose.begin() + static_cast<long>(tcount[i]),
                         transpose.begin() + static_cast<long>(tcount[i + 1])};
    };
    NeighbourLists lists;
    lists.offset.assign(n + 1, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            auto& own = directed[i];
            std::sort(own.begin(), own.end());
            const auto [t0, t1] = transposed(i);
            std::size_t count = 0;
            auto a0 = own.begin();
            auto b0 = t0;
            while (a0 != own.end() && b0 != t1) {
                if (*a0 < *b0)
                    ++a0;
                else if (*b0 < *a0)
                    ++b0;
                else
                    ++a0, ++b0;
                ++count;
            }
            count += static_cast<std::size_t>(own.end() - a0) + static_cast<std::size_t>(t1 - b0);
            lists.offset[i + 1] = count;
        }
    });
    for (std::size_t i = 0; i < n; ++i)
        lists.offset[i + 1] += lists.offset[i];
    resize_for_overwrite(lists.index, lists.offset[n]);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const auto [t0, t1] = transposed(i);
            std::set_union(directed[i].begin(), directed[i].end(), t0, t1,
                           lists.index.begin() + static_cast<long>(lists.offset[i]));
        }
    });
    return lists;
}

// Every periodic image shift of a query point whose sphere crosses the box.
template <int Dim, class Fn>
void for_each_image(const engine::Box<Dim>& box, const double* p, double r, Fn&& fn) {
    std::array<double, Dim> shift{};
    auto recurse = [&](auto&& self, int d) -> void {
        if (d == Dim) {
            fn(shift);
            return;
        }
        shift[d] = 0;
        self(self, d + 1);
        if (!box.periodic[d]) return;
        const double L = box.length(d);
        if (p[d] - box.lo[d] < r) {
            shift[d] = L;
            self(self, d + 1);
        }
        if (box.hi[d] - p[d] < r) {
            shift[d] = -L;
            self(self, d + 1);
        }
        shift[d] = 0;
    };
    recurse(recurse, 0);
}

} // namespace

template <int Dim>
engine::NeighbourLists
kdtree_neighbours(const engine::Box<Dim>& box, const std::array<const double*, Dim>& x,
                  const double* radius, std::size_t n, engine::SearchProfile* profile) {
    engine::Lap lap;
    engine::SearchProfile times;
    engine::check_box(box, radius, n);
    SoaCloud<Dim> cloud{x, n};
    Tree<Dim> tree(Dim, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();
    times.tree = lap();
    std::vector<std::vector<std::uint32_t>> directed(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& range) {
        std::vector<std::pair<std::uint32_t, double>> matches;
        const nanoflann::SearchParams params(32, 0.0f, false);
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            double p[Dim];
            for (int d = 0; d < Dim; ++d)
                p[d] = x[d][i];
            auto& out = directed[i];
            for_each_image<Dim>(box, p, radius[i], [&](const std::array<double, Dim>& s) {
                double q[Dim];
                for (int d = 0; d < Dim; ++d)
                    q[d] = p[d] + s[d];
                matches.clear();
                tree.radiusSearch(q, radius[i] * radius[i], matches, params);
                for (const auto& mt : matches)
                    if (mt.first != i) out.push_back(mt.first);
            });
        }
    });
    times.query = lap();
    engine::NeighbourLists lists = symmetrise(directed);
    times.merge = lap();
    if (profile) *profile = times;
    return lists;
}

template <int Dim>
engine::NeighbourLists brute_force_neighbours(const engine::Box<Dim>& box,
                                              const std::array<const double*, Dim>& x,
                                              const double* radius, std::size_t n) {
    engine::check_box(box, radius, n);
    std::vector<std::vector<std::uint32_t>> lists(n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
            if (i == j) continue;
            double r2 = 0;
            for (int d = 0; d < Dim; ++d) {
                double dx = x[d][i] - x[d][j];
                if (box.periodic[d]) dx -= box.length(d) * std::round(dx / box.length(d));
                r2 += dx * dx;
            }
            const double r = std::max(radius[i], radius[j]);
            if (r2 < r * r) lists[i].push_back(static_cast<std::uint32_t>(j));
        }
    engine::NeighbourLists out;
    out.offset.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        out.offset[i + 1] = out.offset[i] + lists[i].size();
        out.index.insert(out.index.end(), lists[i].begin(), lists[i].end());
    }
    return out;
}

template engine::NeighbourLists kdtree_neighbours<1>(const engine::Box<1>&,
                                                     const std::array<const double*, 1>&,
                                                     const double*, std::size_t,
                                                     engine::SearchProfile*);
template engine::NeighbourLists kdtree_neighbours<2>(const engine::Box<2>&,
                                                     const std::array<const double*, 2>&,
                                                     const double*, std::size_t,
                                                     engine::SearchProfile*);
template engine::NeighbourLists kdtree_neighbours<3>(const engine::Box<3>&,
                                                     const std::array<const double*, 3>&,
                                                     const double*, std::size_t,
                                                     engine::SearchProfile*);
template engine::NeighbourLists brute_force_neighbours<1>(const engine::Box<1>&,
                                                          const std::array<const double*, 1>&,
                                                          const double*, std::size_t);
template engine::NeighbourLists brute_force_neighbours<2>(const engine::Box<2>&,
                                                          const std::array<const double*, 2>&,
                                                          const double*, std::size_t);
template engine::NeighbourLists brute_force_neighbours<3>(const engine::Box<3>&,
                                                          const std::array<const double*, 3>&,
                                                          const double*, std::size_t);

} // namespace testing_support
