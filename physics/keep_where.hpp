// Stream compaction of one column: the entries whose flag is 1, in order.
// The neighbour loops test every candidate in a vector loop into 0/1 flags,
// then keep the candidates that passed; a scalar loop spends about four
// instructions per candidate on that, more than the test itself. With
// AVX-512 the entries are compressed 16 (or 8) at a time in a register and
// stored at once (the memory form of the compress is microcoded and slow on
// Zen 4), so the output must have room for whole vectors past its end.
//
//   std::uint32_t flag[n];              // 0 or 1 each, from a vector loop
//   std::uint32_t kept[n + physics::kKeepSlack];
//   const std::size_t m = physics::keep_where(flag, n, candidates, kept);
//
// `to` may equal `from` (in-place compaction): every entry is read before a
// store can reach it.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#define PHYSICS_KEEP_WHERE_AVX512 1
#include <immintrin.h>
#endif

namespace physics {

// Entries past the result's end that keep_where may write.
inline constexpr std::size_t kKeepSlack = 16;

template <class T>
std::size_t keep_where_portable(const std::uint32_t* flag, std::size_t n, const T* from, T* to) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < n; ++k) { // branch-free: written always, kept when flagged
        to[kept] = from[k];
        kept += flag[k];
    }
    return kept;
}

#if defined(PHYSICS_KEEP_WHERE_AVX512)
inline std::size_t keep_where_avx512(const std::uint32_t* flag, std::size_t n,
                                     const std::uint32_t* from, std::uint32_t* to) {
    const __m512i one = _mm512_set1_epi32(1);
    std::size_t kept = 0;
    for (std::size_t c = 0; c < n; c += 16) {
        const auto lanes = static_cast<__mmask16>(n - c >= 16 ? 0xFFFFu : (1u << (n - c)) - 1u);
        const __mmask16 keep =
            _mm512_mask_test_epi32_mask(lanes, _mm512_maskz_loadu_epi32(lanes, flag + c), one);
        const __m512i v = _mm512_maskz_loadu_epi32(lanes, from + c);
        _mm512_storeu_si512(to + kept, _mm512_maskz_compress_epi32(keep, v));
        kept += static_cast<std::size_t>(__builtin_popcount(keep));
    }
    return kept;
}

inline std::size_t keep_where_avx512(const std::uint32_t* flag, std::size_t n, const double* from,
                                     double* to) {
    const __m256i one = _mm256_set1_epi32(1);
    std::size_t kept = 0;
    for (std::size_t c = 0; c < n; c += 8) {
        const auto lanes = static_cast<__mmask8>(n - c >= 8 ? 0xFFu : (1u << (n - c)) - 1u);
        const __mmask8 keep =
            _mm256_mask_test_epi32_mask(lanes, _mm256_maskz_loadu_epi32(lanes, flag + c), one);
        const __m512d v = _mm512_maskz_loadu_pd(lanes, from + c);
        _mm512_storeu_pd(to + kept, _mm512_maskz_compress_pd(keep, v));
        kept += static_cast<std::size_t>(__builtin_popcount(keep));
    }
    return kept;
}
#endif

// Copies from[k] for every k < n with flag[k] == 1 (flags are 0 or 1), in
// order, to `to`; returns how many. Writes up to kKeepSlack entries past them.
// The positions offset + k of the entries with flag[k] == 1 (flags are 0 or
// 1), in order, into `to` (room for n); returns how many. Branch-free.
inline std::size_t positions_where(const std::uint32_t* flag, std::size_t n, std::uint32_t offset,
                                   std::uint32_t* to) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < n; ++k) {
        to[kept] = offset + static_cast<std::uint32_t>(k);
        kept += flag[k];
    }
    return kept;
}

// T: std::uint32_t or double.
template <class T>
std::size_t keep_where(const std::uint32_t* flag, std::size_t n, const T* from, T* to) {
#if defined(PHYSICS_KEEP_WHERE_AVX512)
    // Short rows (1D lists hold a handful) cost the vector loop more than the scalar one.
    if (n < 16) return keep_where_portable(flag, n, from, to);
    return keep_where_avx512(flag, n, from, to);
#else
    return keep_where_portable(flag, n, from, to);
#endif
}

} // namespace physics
