// The innermost test of the neighbour search: which particles of a leaf (a run
// of at most kLeafSize consecutive particles) lie within max(r_a, r_b) of a
// particle a, self excluded, as a bit mask (bit k: particle first + k). The
// search keeps masks, not indices, because one mask serves both sides of a
// pair of leaves: r_ab and max(r_a, r_b) come out the same bits whichever
// particle asks (a - b is exactly -(b - a), and so is its minimum image).
//
//   const std::uint32_t hits = engine::leaf_hits<3>(xa, ra, a, leaf, wrap);
//   std::uint32_t slots[engine::kLeafSize];              // may all be written
//   const auto k = engine::hit_indices(hits, leaf.first, slots);
//
// With AVX-512 (the default native build on this project's machines) the 16
// candidates are two 8-wide vectors, and hit_indices compresses the indices
// in a register and stores them at once. Elsewhere a vector loop and a bit
// loop do the same. The same arithmetic in both (minimum image, r^2 summed
// over axes in order), so both give the brute force definition's sets;
// tests/engine/test_leaf_pairs.cpp checks them against it.
#pragma once

#include "physics/periodic.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace engine {

inline constexpr std::size_t kLeafSize = 16;

// A leaf's particles, contiguous in the store: x[d][k] and radius[k] for
// k < count belong to particle first + k.
template <int Dim>
struct LeafSpan {
    std::array<const double*, Dim> x;
    const double* radius;
    std::uint32_t first;
    std::uint32_t count; // 1 to kLeafSize
};

template <int Dim>
LeafSpan<Dim> leaf_span(const std::array<const double*, Dim>& x, const double* radius,
                        std::uint32_t first, std::uint32_t last) {
    LeafSpan<Dim> leaf{{}, radius + first, first, last - first};
    for (int d = 0; d < Dim; ++d)
        leaf.x[d] = x[d] + first;
    return leaf;
}

template <int Dim>
std::uint32_t leaf_hits_portable(const std::array<double, Dim>& xa, double ra, std::uint32_t a,
                                 const LeafSpan<Dim>& leaf,
                                 const physics::PeriodicWrap<Dim>& wrap) {
    std::uint32_t keep[kLeafSize];
    const std::array<const double*, Dim> xb = leaf.x;
    const double* rb = leaf.radius;
#pragma omp simd
    for (std::size_t k = 0; k < leaf.count; ++k) {
        double r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            const double dx = wrap.apply(xa[d] - xb[d][k], d);
            r2 += dx * dx;
        }
        const double reach = ra > rb[k] ? ra : rb[k];
        keep[k] = static_cast<std::uint32_t>(r2 < reach * reach) << k;
    }
    std::uint32_t hits = 0;
    for (std::uint32_t k = 0; k < leaf.count; ++k)
        hits |= keep[k];
    const std::uint32_t self = a - leaf.first; // wraps to a huge value when a is elsewhere
    return self < leaf.count ? hits & ~(1u << self) : hits;
}

// The particles first + k for each bit k of `hits`, in order, at `out`; may
// write all kLeafSize slots. Returns how many.
inline std::uint32_t hit_indices_portable(std::uint32_t hits, std::uint32_t first,
                                          std::uint32_t* out) {
    std::uint32_t kept = 0;
    for (; hits; hits &= hits - 1)
        out[kept++] = first + static_cast<std::uint32_t>(__builtin_ctz(hits));
    return kept;
}

#if defined(__AVX512F__)
namespace detail {

// dx - L ((dx > L/2) - (dx < -L/2)), as physics::PeriodicWrap::apply, lane-wise:
// each lane gets dx - L, dx + L or dx, the same roundings as the scalar form.
inline __m512d wrap_lanes(__m512d dx, double length, double half) {
    const __m512d L = _mm512_set1_pd(length);
    const __mmask8 above = _mm512_cmp_pd_mask(dx, _mm512_set1_pd(half), _CMP_GT_OQ);
    const __mmask8 below = _mm512_cmp_pd_mask(dx, _mm512_set1_pd(-half), _CMP_LT_OQ);
    dx = _mm512_mask_sub_pd(dx, above, dx, L);
    return _mm512_mask_add_pd(dx, below, dx, L);
}

// Lanes of one 8-wide half of a leaf (offset 0 or 8) within reach of a.
template <int Dim>
__mmask8 within_reach(const std::array<double, Dim>& xa, double ra, const LeafSpan<Dim>& leaf,
                      const physics::PeriodicWrap<Dim>& wrap, std::uint32_t offset,
                      __mmask8 lanes) {
    __m512d r2 = _mm512_setzero_pd();
    for (int d = 0; d < Dim; ++d) {
        __m512d dx =
            _mm512_sub_pd(_mm512_set1_pd(xa[d]), _mm512_maskz_loadu_pd(lanes, leaf.x[d] + offset));
        if (wrap.length[d] > 0) dx = wrap_lanes(dx, wrap.length[d], wrap.half[d]);
        r2 = d == 0 ? _mm512_mul_pd(dx, dx) : _mm512_fmadd_pd(dx, dx, r2);
    }
    // ra > rb ? ra : rb, as a blend (GCC 12 warns falsely about _mm512_max_pd).
    const __m512d own = _mm512_set1_pd(ra);
    const __m512d theirs = _mm512_maskz_loadu_pd(lanes, leaf.radius + offset);
    const __m512d reach =
        _mm512_mask_blend_pd(_mm512_cmp_pd_mask(own, theirs, _CMP_GT_OQ), theirs, own);
    return _mm512_mask_cmp_pd_mask(lanes, r2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
}

} // namespace detail

template <int Dim>
std::uint32_t leaf_hits_avx512(const std::array<double, Dim>& xa, double ra, std::uint32_t a,
                               const LeafSpan<Dim>& leaf, const physics::PeriodicWrap<Dim>& wrap) {
    static_assert(kLeafSize == 16, "two 8-wide halves");
    const unsigned lanes = leaf.count >= 16 ? 0xFFFFu : (1u << leaf.count) - 1u;
    const auto low = static_cast<__mmask8>(lanes & 0xFFu);
    const auto high = static_cast<__mmask8>(lanes >> 8);
    unsigned hits = detail::within_reach<Dim>(xa, ra, leaf, wrap, 0, low);
    if (high)
        hits |= static_cast<unsigned>(detail::within_reach<Dim>(xa, ra, leaf, wrap, 8, high)) << 8;
    const std::uint32_t self = a - leaf.first;
    return self < leaf.count ? hits & ~(1u << self) : hits;
}

inline std::uint32_t hit_indices_avx512(std::uint32_t hits, std::uint32_t first,
                                        std::uint32_t* out) {
    static_assert(kLeafSize == 16, "one 16-wide index vector");
    const __m512i index =
        _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(first)),
                         _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
    // Compress in a register, then one plain store: the memory form of the
    // compress is microcoded and slow on Zen 4.
    _mm512_storeu_si512(out, _mm512_maskz_compress_epi32(static_cast<__mmask16>(hits), index));
    return static_cast<std::uint32_t>(__builtin_popcount(hits));
}
#endif

// Bit k set where particle first + k of the leaf lies within max(r_a, r_b)
// of a (xa, ra), self excluded.
template <int Dim>
std::uint32_t leaf_hits(const std::array<double, Dim>& xa, double ra, std::uint32_t a,
                        const LeafSpan<Dim>& leaf, const physics::PeriodicWrap<Dim>& wrap) {
#if defined(__AVX512F__)
    return leaf_hits_avx512<Dim>(xa, ra, a, leaf, wrap);
#else
    return leaf_hits_portable<Dim>(xa, ra, a, leaf, wrap);
#endif
}

inline std::uint32_t hit_indices(std::uint32_t hits, std::uint32_t first, std::uint32_t* out) {
#if defined(__AVX512F__)
    return hit_indices_avx512(hits, first, out);
#else
    return hit_indices_portable(hits, first, out);
#endif
}

} // namespace engine
