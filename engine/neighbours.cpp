#include "engine/neighbours.hpp"

#include "engine/leaf_pairs.hpp"
#include "engine/morton.hpp"
#include "engine/timers.hpp"

#include "physics/keep_where.hpp"
#include "physics/periodic.hpp"

#include <tbb/parallel_for.h>

#if defined(__AVX512BW__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace engine {

SupportExceedsBox::SupportExceedsBox(int axis_, double length_, double radius_)
    : std::invalid_argument("periodic box length " + std::to_string(length_) + " along axis " +
                            std::to_string(axis_) +
                            " is not larger than twice the neighbour search radius " +
                            std::to_string(radius_) + ": use more particles"),
      axis(axis_), length(length_), radius(radius_) {}

template <int Dim>
void check_box(const Box<Dim>& box, const double* radius, std::size_t n) {
    const double rmax = n ? *std::max_element(radius, radius + n) : 0.0;
    for (int d = 0; d < Dim; ++d)
        if (box.periodic[d] && box.length(d) <= 2.0 * rmax)
            throw SupportExceedsBox(d, box.length(d), rmax);
}
template void check_box<1>(const Box<1>&, const double*, std::size_t);
template void check_box<2>(const Box<2>&, const double*, std::size_t);
template void check_box<3>(const Box<3>&, const double*, std::size_t);

// --- The chunk tree ---------------------------------------------------------
//
// The store is sorted along a space-filling curve, so consecutive particles
// are close in space. Leaves are runs of at most kLeaf consecutive particles
// (cells of the curve's tree, see leaf_ranges); each level above groups kFan
// consecutive nodes. A node keeps its bounding box and the largest search
// radius inside it, so one walk per group of leaves finds every leaf whose
// particles may be within max(r_a, r_b) of one of the group's. Each pair of
// leaves is then tested once, by the earlier leaf, whose bit masks the later
// leaf reads transposed: the lists come out symmetric and sorted.
namespace {

constexpr auto kLeaf = static_cast<std::uint32_t>(kLeafSize);
// 16, not 8: a group of 16 leaves walks the tree once for twice the leaves
// (clumpy 40^3 turbulence state, 1 thread: the query 8 % cheaper; 32 no better).
constexpr std::size_t kFan = 16;

template <int Dim>
struct ChunkNode {
    std::array<double, Dim> centre{}, half{};
    double rmax = 0;
    std::uint32_t first = 0, last = 0; // children (particles for a leaf)
};

template <int Dim>
using ChunkLevels = std::vector<std::vector<ChunkNode<Dim>>>; // [0]: leaves

template <int Dim>
ChunkNode<Dim> node_from_bounds(const std::array<double, Dim>& lo,
                                const std::array<double, Dim>& hi, double rmax, std::uint32_t first,
                                std::uint32_t last) {
    ChunkNode<Dim> node;
    for (int d = 0; d < Dim; ++d) {
        node.centre[d] = 0.5 * (lo[d] + hi[d]);
        node.half[d] = 0.5 * (hi[d] - lo[d]);
    }
    node.rmax = rmax;
    node.first = first;
    node.last = last;
    return node;
}

using LeafRange = std::pair<std::uint32_t, std::uint32_t>; // [first, last)

// Cuts [first, last), whose keys share every bit above `shift`, into leaves:
// the cells one level down, consecutive ones packed together while they fit
// in a leaf, the cells too large for one cut again.
template <int Dim>
void split_cell(const std::uint64_t* key, std::uint32_t first, std::uint32_t last, int shift,
                std::vector<LeafRange>& out) {
    constexpr std::uint32_t children = 1u << Dim;
    if (last - first <= kLeaf) {
        out.push_back({first, last});
        return;
    }
    if (shift == 0) { // coincident keys: plain runs
        for (std::uint32_t a = first; a < last; a += kLeaf)
            out.push_back({a, std::min<std::uint32_t>(last, a + kLeaf)});
        return;
    }
    const int below = shift - Dim;
    std::array<std::uint32_t, children + 1> cut;
    cut[0] = first;
    cut[children] = last;
    for (std::uint32_t c = 1; c < children; ++c)
        cut[c] = static_cast<std::uint32_t>(std::partition_point(key + cut[c - 1], key + last,
                                                                 [&](std::uint64_t k) {
                                                                     return ((k >> below) &
                                                                             (children - 1)) < c;
                                                                 }) -
                                            key);
    std::uint32_t c = 0;
    while (c < children) {
        if (cut[c + 1] - cut[c] > kLeaf) {
            split_cell<Dim>(key, cut[c], cut[c + 1], below, out);
            ++c;
            continue;
        }
        const std::uint32_t start = cut[c];
        while (c < children && cut[c + 1] - start <= kLeaf)
            ++c;
        if (cut[c] > start) out.push_back({start, cut[c]});
    }
}

// Leaves of at most kLeaf consecutive particles. On a store sorted along the
// Morton curve (as NeighbourMaintenance leaves it) they are cells of the tree
// the keys imply, small sibling cells packed together: a fixed run of 16 would
// straddle the curve's jumps, and where the density varies its box would be
// many times too large (on a 64^3 Mach 10 turbulence state, 1.8x the pairs to
// test). On any other order, fixed runs: still correct, only slower.
template <int Dim>
std::vector<LeafRange> leaf_ranges(const Box<Dim>& box, const std::array<const double*, Dim>& x,
                                   std::size_t n, std::vector<std::uint64_t>& key) {
    std::vector<LeafRange> leaves;
    leaves.reserve(n / 8 + 1);
    const auto count = static_cast<std::uint32_t>(n);
    // On a line the sorted store's runs are intervals already: no jumps to cut at.
    bool sorted = false;
    if constexpr (Dim > 1) {
        morton_keys<Dim>(box, x, n, key);
        sorted = std::is_sorted(key.begin(), key.end());
    }
    if (sorted)
        split_cell<Dim>(key.data(), 0, count, MortonGrid<Dim>::key_bits, leaves);
    else
        for (std::uint32_t a = 0; a < count; a += kLeaf)
            leaves.push_back({a, std::min<std::uint32_t>(count, a + kLeaf)});
    return leaves;
}

template <int Dim>
ChunkLevels<Dim> build_chunk_tree(const std::array<const double*, Dim>& x, const double* radius,
                                  const std::vector<LeafRange>& ranges) {
    ChunkLevels<Dim> levels(1);
    levels[0].resize(ranges.size());
    tbb::parallel_for(std::size_t(0), levels[0].size(), [&](std::size_t k) {
        const auto [first, last] = ranges[k];
        std::array<double, Dim> lo, hi;
        lo.fill(std::numeric_limits<double>::infinity());
        hi.fill(-std::numeric_limits<double>::infinity());
        double rmax = 0;
        for (std::size_t i = first; i < last; ++i) {
            for (int d = 0; d < Dim; ++d) {
                lo[d] = std::min(lo[d], x[d][i]);
                hi[d] = std::max(hi[d], x[d][i]);
            }
            rmax = std::max(rmax, radius[i]);
        }
        levels[0][k] = node_from_bounds<Dim>(lo, hi, rmax, first, last);
    });
    while (levels.back().size() > 1) {
        const auto& below = levels.back();
        std::vector<ChunkNode<Dim>> above((below.size() + kFan - 1) / kFan);
        for (std::size_t k = 0; k < above.size(); ++k) {
            const std::size_t first = k * kFan, last = std::min(below.size(), first + kFan);
            std::array<double, Dim> lo, hi;
            lo.fill(std::numeric_limits<double>::infinity());
            hi.fill(-std::numeric_limits<double>::infinity());
            double rmax = 0;
            for (std::size_t c = first; c < last; ++c) {
                for (int d = 0; d < Dim; ++d) {
                    lo[d] = std::min(lo[d], below[c].centre[d] - below[c].half[d]);
                    hi[d] = std::max(hi[d], below[c].centre[d] + below[c].half[d]);
                }
                rmax = std::max(rmax, below[c].rmax);
            }
            above[k] = node_from_bounds<Dim>(lo, hi, rmax, static_cast<std::uint32_t>(first),
                                             static_cast<std::uint32_t>(last));
        }
        levels.push_back(std::move(above));
    }
    return levels;
}

// Leaf boxes as columns, so that one query tests them all in a vector loop.
// Their vectors leave new entries unwritten on resize: the filters shrink and
// regrow them for every leaf, and each entry is written before it is read.
template <int Dim>
struct BoxColumns {
    std::array<UninitialisedVector<double>, Dim> centre, half;
    UninitialisedVector<double> rmax;
    UninitialisedVector<std::uint32_t> leaf;
    std::size_t size() const { return leaf.size(); }
    void resize(std::size_t m) {
        for (int d = 0; d < Dim; ++d) {
            centre[d].resize(m);
            half[d].resize(m);
        }
        rmax.resize(m);
        leaf.resize(m);
    }
    void set(std::size_t c, std::uint32_t k, const ChunkNode<Dim>& node) {
        for (int d = 0; d < Dim; ++d) {
            centre[d][c] = node.centre[d];
            half[d][c] = node.half[d];
        }
        rmax[c] = node.rmax;
        leaf[c] = k;
    }
    void set(std::size_t c, const BoxColumns& from, std::size_t k) {
        for (int d = 0; d < Dim; ++d) {
            centre[d][c] = from.centre[d][k];
            half[d][c] = from.half[d][k];
        }
        rmax[c] = from.rmax[k];
        leaf[c] = from.leaf[k];
    }
};

// flag[c] = 1 where box c comes within max(reach, rmax_c) of the query box
// (centre q, half widths qh; zero for a point), else 0. Widened by 1e-12
// relative so that rounding never drops a box: boxes only select candidates,
// and every pair is then tested exactly.
//
// With FlagWraps (a particle's test against leaves), plus 2 where some pair
// with the box may need the periodic minimum image. Without that bit every
// separation is already the minimum image, and the pair test may skip the
// wrap: the same bits, since the wrap would leave each separation unchanged.
//
// Boxes [first, first + m) of `boxes`, flags to flag[0, m); all of them by default.
template <int Dim, bool FlagWraps = false>
void mark_within_reach(const BoxColumns<Dim>& boxes, const std::array<double, Dim>& q,
                       const std::array<double, Dim>& qh, double reach,
                       const physics::PeriodicWrap<Dim>& wrap, std::uint32_t* flag,
                       std::size_t first = 0, std::size_t m = SIZE_MAX) {
    if (m == SIZE_MAX) m = boxes.size() - first;
    std::array<const double*, Dim> c, h;
    std::array<double, Dim> safe; // |q - x_b| <= |q - c| + h below this: no wrap (inf if open)
    for (int d = 0; d < Dim; ++d) {
        c[d] = boxes.centre[d].data() + first;
        h[d] = boxes.half[d].data() + first;
        safe[d] = wrap.half[d] * (1.0 - 1e-9); // room for rounding
    }
    const double* rmax = boxes.rmax.data() + first;
    const double widen = 1.0 + 1e-12;
#pragma omp simd
    for (std::size_t k = 0; k < m; ++k) {
        double g2 = 0;
        std::uint32_t wraps = 0;
        for (int d = 0; d < Dim; ++d) {
            const double dx = q[d] - c[d][k];
            // max, not a branch: branch-free without AVX too
            const double gap = std::max(std::fabs(wrap.apply(dx, d)) - h[d][k] - qh[d], 0.0);
            g2 += gap * gap;
            if constexpr (FlagWraps)
                wraps |= static_cast<std::uint32_t>(std::fabs(dx) + h[d][k] >= safe[d]);
        }
        const double r = (reach > rmax[k] ? reach : rmax[k]) * widen;
        flag[k] = static_cast<std::uint32_t>(g2 < r * r) | (wraps << 1);
    }
}

// Set in a leaf met (see leaves_met) when its pairs may need the minimum image.
constexpr std::uint32_t kWrapBit = 1u << 31;

// The leaves flagged by mark_within_reach<Dim, true>, in order, each with
// kWrapBit where flagged so. `tagged` and `met` are scratch of n entries;
// `out` must have room for n + physics::kKeepSlack. Returns how many.
inline std::size_t leaves_met(const std::uint32_t* leaf, const std::uint32_t* flag, std::size_t n,
                              std::uint32_t* tagged, std::uint32_t* met, std::uint32_t* out) {
#pragma omp simd
    for (std::size_t c = 0; c < n; ++c) {
        tagged[c] = leaf[c] | (flag[c] >> 1 << 31);
        met[c] = flag[c] & 1u;
    }
    return physics::keep_where(met, n, tagged, out);
}

// The 16 x 16 bit matrix with rows[k] as row k, transposed: bit k of
// column j at to[j * stride] is bit j of rows[k]; columns j < columns only.
inline void transpose_masks(const std::uint16_t* rows, std::uint16_t* to, std::size_t stride,
                            std::uint32_t columns) {
    static_assert(kLeaf == 16, "16-bit masks");
#if defined(__AVX512BW__) && defined(__AVX512VL__)
    const __m256i matrix = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rows));
    for (std::uint32_t j = 0; j < columns; ++j) // the rows with bit j: one instruction
        to[j * stride] =
            _mm256_test_epi16_mask(matrix, _mm256_set1_epi16(static_cast<short>(1u << j)));
#else
    std::uint16_t column[kLeaf] = {};
    for (std::uint32_t k = 0; k < kLeaf; ++k)
        for (std::uint32_t bits = rows[k]; bits; bits &= bits - 1)
            column[__builtin_ctz(bits)] |= static_cast<std::uint16_t>(1u << k);
    for (std::uint32_t j = 0; j < columns; ++j)
        to[j * stride] = column[j];
#endif
}

// One particle's list from its masks against nc candidate leaves (leaf c's
// particles from first[c]): only the non-zero masks are expanded, since each
// expansion stores a whole leaf's slots. May write kLeaf slots past the end.
inline std::size_t emit_row(const std::uint16_t* masks, const std::uint32_t* first, std::size_t nc,
                            std::uint32_t* out) {
    std::size_t used = 0;
#if defined(__AVX512BW__)
    for (std::size_t c0 = 0; c0 < nc; c0 += 32) {
        const auto lanes = static_cast<__mmask32>(nc - c0 >= 32 ? ~0u : (1u << (nc - c0)) - 1u);
        const __m512i m = _mm512_maskz_loadu_epi16(lanes, masks + c0);
        for (std::uint32_t set = _mm512_test_epi16_mask(m, m); set; set &= set - 1) {
            const std::size_t c = c0 + static_cast<std::size_t>(__builtin_ctz(set));
            used += hit_indices(masks[c], first[c], out + used);
        }
    }
#else
    for (std::size_t c = 0; c < nc; ++c)
        if (masks[c]) used += hit_indices(masks[c], first[c], out + used);
#endif
    return used;
}

// The pairs of one particle's row of masks.
inline std::uint64_t row_pairs(const std::uint16_t* masks, std::size_t nc) {
    std::uint64_t pairs = 0;
    for (std::size_t c = 0; c < nc; ++c)
        pairs += static_cast<std::uint64_t>(__builtin_popcount(masks[c]));
    return pairs;
}

// Every level of the tree as box columns (leaf: the node's index).
template <int Dim>
std::vector<BoxColumns<Dim>> level_columns(const ChunkLevels<Dim>& levels) {
    std::vector<BoxColumns<Dim>> cols(levels.size());
    for (std::size_t l = 0; l < levels.size(); ++l) {
        cols[l].resize(levels[l].size());
        for (std::size_t k = 0; k < levels[l].size(); ++k)
            cols[l].set(k, static_cast<std::uint32_t>(k), levels[l][k]);
    }
    return cols;
}

// Scratch of one thread's walks.
struct WalkScratch {
    UninitialisedVector<std::uint32_t> frontier, next, flag;
};

// One thread's scratch for the query's loop bodies, kept between builds in
// thread-local storage (TBB's workers live as long as the process). Only a
// body uses it, and a body calls nothing that could run another build's
// body on this thread; what a whole build shares stays in the build.
template <int Dim>
struct QueryScratch {
    WalkScratch walk;
    UninitialisedVector<std::uint32_t> flag, tagged, met, hit, kept_at, position, first, pairs,
        tail;
    UninitialisedVector<std::uint16_t> masks;
    BoxColumns<Dim> group_near, near;
    static QueryScratch& of_this_thread() {
        thread_local QueryScratch scratch;
        return scratch;
    }
};

// Leaves that may hold a neighbour of a particle of node `near` (a leaf or a
// group of them), in index order, into walk.frontier: breadth first, each
// node's children tested together by one vector loop (a node's children are
// consecutive, so each level's survivors stay in index order). The boxes are
// widened as in mark_within_reach: a superset of the exact test's leaves.
template <int Dim>
const UninitialisedVector<std::uint32_t>&
candidate_leaves(const ChunkLevels<Dim>& levels, const std::vector<BoxColumns<Dim>>& cols,
                 const ChunkNode<Dim>& near, const physics::PeriodicWrap<Dim>& wrap,
                 WalkScratch& walk) {
    resize_for_overwrite(walk.frontier, 1);
    walk.frontier[0] = 0; // the root holds every particle, so it is within reach
    for (std::size_t l = levels.size() - 1; l > 0; --l) {
        const auto& parents = levels[l];
        std::size_t children = 0;
        for (const std::uint32_t p : walk.frontier)
            children += parents[p].last - parents[p].first;
        resize_for_overwrite(walk.next, children);
        std::size_t kept = 0;
        for (const std::uint32_t p : walk.frontier) {
            const std::uint32_t first = parents[p].first;
            const std::size_t m = parents[p].last - first;
            resize_for_overwrite(walk.flag, m);
            mark_within_reach<Dim>(cols[l - 1], near.centre, near.half, near.rmax, wrap,
                                   walk.flag.data(), first, m);
            kept += physics::positions_where(walk.flag.data(), m, first, walk.next.data() + kept);
        }
        walk.next.resize(kept);
        std::swap(walk.frontier, walk.next);
    }
    return walk.frontier;
}

// The boxes [first, first + m) of `from` flagged (flag[0, m)), in order,
// into `to`: the kept entries' positions first, then only those copied (a
// quarter or so).
template <int Dim>
void keep_flagged(const BoxColumns<Dim>& from, std::size_t first, std::size_t m,
                  const std::uint32_t* flag, BoxColumns<Dim>& to,
                  UninitialisedVector<std::uint32_t>& kept_at) {
    resize_for_overwrite(kept_at, m);
    const std::size_t kept =
        physics::positions_where(flag, m, static_cast<std::uint32_t>(first), kept_at.data());
    to.resize(kept);
    for (std::size_t c = 0; c < kept; ++c)
        to.set(c, from, kept_at[c]);
}

} // namespace

template <int Dim>
NeighbourLists NeighbourSearch<Dim>::build(const std::array<const double*, Dim>& x,
                                           const double* radius, std::size_t n,
                                           SearchProfile* profile) const {
    NeighbourLists lists;
    build(x, radius, n, lists, profile);
    return lists;
}

template <int Dim>
void NeighbourSearch<Dim>::build(const std::array<const double*, Dim>& x, const double* radius,
                                 std::size_t n, NeighbourLists& lists,
                                 SearchProfile* profile) const {
    Lap lap;
    SearchProfile times;
    check_box(box_, radius, n);
    lists.offset.assign(n + 1, 0);
    if (n == 0) {
        lists.index.clear();
        if (profile) *profile = times;
        return;
    }
    const physics::PeriodicWrap<Dim> wrap(box_.periods());
    const ChunkLevels<Dim> levels =
        build_chunk_tree<Dim>(x, radius, leaf_ranges<Dim>(box_, x, n, key_scratch_));
    times.tree = lap();
    times.leaves = levels[0].size();
    if (levels[0].size() >= kWrapBit) // leaves_met keeps a flag in the top bit of a leaf's index
        throw std::length_error("the neighbour search holds at most 2^31 leaves, not " +
                                std::to_string(levels[0].size()));

    // Each pair of leaves is tested once, by the earlier leaf (phase 1):
    // bit masks per row, which the later leaf reads transposed (phase 2), so
    // half the pair tests of asking from both sides.
    const auto& leaves = levels[0];
    const std::vector<BoxColumns<Dim>> cols = level_columns(levels);
    tiles_.resize(leaves.size()); // kept between builds: no fresh pages to fault in
    // Phase 1: one tree walk per group of kFan leaves (the level above them),
    // then each leaf filters the group's candidates, and each particle its
    // leaf's: vector loops over columns instead of a branchy walk per leaf.
    const auto& groups = levels.size() > 1 ? levels[1] : levels[0];
    const bool groups_are_leaves = levels.size() == 1;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, groups.size(), 1), [&](const auto& r) {
        auto& scratch = QueryScratch<Dim>::of_this_thread();
        auto& walk = scratch.walk;
        auto &flag = scratch.flag, &tagged = scratch.tagged, &met = scratch.met;
        auto &hit = scratch.hit, &kept_at = scratch.kept_at, &position = scratch.position;
        auto& pairs = scratch.pairs;
        auto &group_near = scratch.group_near, &near = scratch.near;
        const physics::PeriodicWrap<Dim> open; // no period: the identity
        for (std::size_t g = r.begin(); g != r.end(); ++g) {
            const auto& walked = candidate_leaves<Dim>(levels, cols, groups[g], wrap, walk);
            group_near.resize(walked.size());
            for (std::size_t c = 0; c < walked.size(); ++c)
                group_near.set(c, walked[c], leaves[walked[c]]);
            const std::size_t a0 = groups_are_leaves ? g : groups[g].first;
            const std::size_t a1 = groups_are_leaves ? g + 1 : groups[g].last;
            for (std::size_t a = a0; a < a1; ++a) {
                const ChunkNode<Dim>& own = leaves[a];
                // This leaf's tiles: its candidates from itself on (the
                // group's are in index order, so a suffix of them).
                const std::size_t from_a = static_cast<std::size_t>(
                    std::lower_bound(group_near.leaf.begin(), group_near.leaf.end(), a) -
                    group_near.leaf.begin());
                const std::size_t m = group_near.size() - from_a;
                flag.resize(m);
                mark_within_reach<Dim>(group_near, own.centre, own.half, own.rmax, wrap,
                                       flag.data(), from_a, m);
                keep_flagged<Dim>(group_near, from_a, m, flag.data(), near, kept_at);
                const std::size_t nt = near.size();
                LeafTiles& tiles = tiles_[a];
                tiles.rows.assign(nt * kLeaf, 0);
                pairs.assign(nt, 0);
                resize_for_overwrite(flag, nt);
                resize_for_overwrite(tagged, nt);
                resize_for_overwrite(met, nt);
                resize_for_overwrite(hit, nt + physics::kKeepSlack);
                if (position.size() < nt) {
                    resize_for_overwrite(position, nt);
                    std::iota(position.begin(), position.end(), 0u);
                }
                for (std::uint32_t i = own.first; i < own.last; ++i) {
                    std::array<double, Dim> xi;
                    for (int d = 0; d < Dim; ++d)
                        xi[d] = x[d][i];
                    const double ri = radius[i];
                    mark_within_reach<Dim, true>(near, xi, {}, ri, wrap, flag.data());
                    const std::size_t nh = leaves_met(position.data(), flag.data(), nt,
                                                      tagged.data(), met.data(), hit.data());
                    std::uint16_t* row = tiles.rows.data() + (i - own.first);
                    for (std::size_t c = 0; c < nh; ++c) {
                        const std::uint32_t t = hit[c] & ~kWrapBit;
                        const ChunkNode<Dim>& leaf = leaves[near.leaf[t]];
                        const std::uint32_t bits = leaf_hits<Dim>(
                            xi, ri, i, leaf_span<Dim>(x, radius, leaf.first, leaf.last),
                            hit[c] & kWrapBit ? wrap : open);
                        row[t * kLeaf] = static_cast<std::uint16_t>(bits);
                        pairs[t] += static_cast<std::uint32_t>(__builtin_popcount(bits));
                    }
                }
                // Only the tiles with a pair: phase 2 reads each of them.
                resize_for_overwrite(tiles.leaf, nt);
                resize_for_overwrite(tiles.pairs, nt);
                std::size_t kept = 0;
                for (std::size_t t = 0; t < nt; ++t) {
                    if (pairs[t] == 0) continue;
                    tiles.leaf[kept] = near.leaf[t];
                    tiles.pairs[kept] = pairs[t];
                    std::copy_n(tiles.rows.data() + t * kLeaf, kLeaf,
                                tiles.rows.data() + kept * kLeaf);
                    ++kept;
                }
                tiles.leaf.resize(kept);
                tiles.pairs.resize(kept);
                tiles.rows.resize(kept * kLeaf);
            }
        }
    });
    // The earlier leaves' tiles of each leaf, earlier leaves in order, and
    // each leaf's first entry in the lists (the leaves cover the particles
    // in order, so a leaf's lists are one run of the index).
    lower_offset_.assign(leaves.size() + 1, 0);
    leaf_start_.assign(leaves.size() + 1, 0);
    for (std::size_t a = 0; a < leaves.size(); ++a) {
        if (leaves[a].first != (a ? leaves[a - 1].last : 0u))
            throw std::logic_error("neighbour search: leaf " + std::to_string(a) +
                                   " does not start where the one before it ends");
        for (std::size_t t = 0; t < tiles_[a].leaf.size(); ++t) {
            const std::uint32_t c = tiles_[a].leaf[t];
            if (c != a) ++lower_offset_[c + 1];
            leaf_start_[a + 1] += tiles_[a].pairs[t];
            if (c != a) leaf_start_[c + 1] += tiles_[a].pairs[t];
        }
    }
    if (leaves.back().last != n)
        throw std::logic_error("neighbour search: the leaves end at particle " +
                               std::to_string(leaves.back().last) + " of " + std::to_string(n));
    for (std::size_t b = 0; b < leaves.size(); ++b) {
        lower_offset_[b + 1] += lower_offset_[b];
        leaf_start_[b + 1] += leaf_start_[b];
    }
    resize_for_overwrite(lower_, lower_offset_.back());
    {
        std::vector<std::uint64_t> fill(lower_offset_.begin(), lower_offset_.end() - 1);
        for (std::size_t a = 0; a < leaves.size(); ++a)
            for (std::size_t t = 0; t < tiles_[a].leaf.size(); ++t)
                if (const std::uint32_t c = tiles_[a].leaf[t]; c != a)
                    lower_[fill[c]++] = {tiles_[a].rows.data() + t * kLeaf, leaves[a].first,
                                         tiles_[a].pairs[t]};
    }
    // Phase 2: each leaf's lists, from its earlier leaves' tiles transposed
    // and its own tiles' rows, in leaf order (so sorted), straight into the
    // index. A row's expansion may write kLeaf slots past its end: into the
    // leaf's later rows, rewritten after it, but the last rows' could reach
    // the next leaf's, another thread's, so those go through a scratch row.
    const std::uint64_t total_pairs = leaf_start_.back();
    resize_for_overwrite(lists.index, total_pairs + kLeaf);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 8), [&](const auto& r) {
        auto& scratch = QueryScratch<Dim>::of_this_thread();
        auto &masks = scratch.masks, &first = scratch.first, &tail = scratch.tail;
        for (std::size_t b = r.begin(); b != r.end(); ++b) {
            const ChunkNode<Dim>& own = leaves[b];
            const std::size_t n_lower = lower_offset_[b + 1] - lower_offset_[b];
            const LeafTiles& mine = tiles_[b];
            const std::size_t nc = n_lower + mine.leaf.size();
            // masks[row * nc + c]: own particle `row` against candidate leaf c.
            const std::uint32_t count = own.last - own.first;
            resize_for_overwrite(masks, nc * count);
            resize_for_overwrite(first, nc);
            const LowerTile* lower = lower_.data() + lower_offset_[b];
            for (std::size_t c = 0; c < n_lower; ++c) {
                transpose_masks(lower[c].rows, masks.data() + c, nc, count);
                first[c] = lower[c].first;
            }
            for (std::size_t t = 0; t < mine.leaf.size(); ++t) {
                for (std::uint32_t k = 0; k < count; ++k)
                    masks[k * nc + n_lower + t] = mine.rows[t * kLeaf + k];
                first[n_lower + t] = leaves[mine.leaf[t]].first;
            }
            // The rows from `direct` on hold the leaf's last kLeaf entries (or
            // all of them): their expansion goes through `tail`.
            std::uint32_t direct = count;
            std::uint64_t in_tail = 0;
            while (direct > 0 && in_tail < kLeaf) {
                --direct;
                in_tail += row_pairs(masks.data() + direct * nc, nc);
            }
            std::uint64_t at = leaf_start_[b];
            for (std::uint32_t k = 0; k < direct; ++k) {
                at += emit_row(masks.data() + k * nc, first.data(), nc, lists.index.data() + at);
                lists.offset[own.first + k + 1] = at;
            }
            const std::uint64_t tail_start = at;
            resize_for_overwrite(tail, leaf_start_[b + 1] - tail_start + kLeaf);
            for (std::uint32_t k = direct; k < count; ++k) {
                at += emit_row(masks.data() + k * nc, first.data(), nc,
                               tail.data() + (at - tail_start));
                lists.offset[own.first + k + 1] = at;
            }
            std::copy_n(tail.data(), at - tail_start, lists.index.data() + tail_start);
        }
    });
    lists.index.resize(total_pairs);
    times.query = lap();
    if (profile) *profile = times;
}

template class NeighbourSearch<1>;
template class NeighbourSearch<2>;
template class NeighbourSearch<3>;
} // namespace engine
