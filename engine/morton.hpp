// Morton (Z-order) keys: the bits of quantised coordinates interleaved, so
// that particles close in space get close keys. NeighbourMaintenance sorts the
// store by them; the neighbour search cuts its leaves at the cells they imply.
//
//   engine::MortonGrid<3> grid(box, x, n);   // quantisation of this box
//   std::uint64_t k = grid.key({x0, y0, z0});  // key_bits significant bits
//   engine::morton_keys<3>(box, x, n, keys);   // every point's
#pragma once

#include "engine/neighbours.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace engine {

template <int Dim>
struct MortonGrid {
    static constexpr int bits = Dim == 1 ? 63 : Dim == 2 ? 31 : 21; // per axis
    static constexpr int key_bits = Dim * bits;

    std::array<double, Dim> lo{}, span{};

    // Periodic axes span the box; open axes the points' own extent.
    MortonGrid(const Box<Dim>& box, const std::array<const double*, Dim>& x, std::size_t n) {
        for (int d = 0; d < Dim; ++d) {
            lo[d] = box.lo[d];
            span[d] = std::max(box.length(d), 1e-300);
            if (box.periodic[d] || n == 0) continue;
            const auto [mn, mx] = std::minmax_element(x[d], x[d] + n);
            lo[d] = *mn;
            span[d] = std::max(*mx - *mn, 1e-300);
        }
    }

    std::uint64_t key(const std::array<double, Dim>& p) const {
        // At most 31 bits per axis are quantised: 1D keys keep 31 bits of 63.
        const double scale = std::ldexp(1.0, std::min(bits, 31)) - 1.0;
        std::array<std::uint32_t, Dim> c;
        for (int d = 0; d < Dim; ++d)
            c[d] =
                static_cast<std::uint32_t>(std::clamp((p[d] - lo[d]) / span[d], 0.0, 1.0) * scale);
        if constexpr (Dim == 1) return c[0];
        // Bit b of axis d goes to bit Dim b + (Dim - 1 - d).
        std::uint64_t k = 0;
        for (int d = 0; d < Dim; ++d)
            k |= spread(c[d]) << (Dim - 1 - d);
        return k;
    }

    // The low `bits` bits of c moved to every Dim-th bit (bit b to bit Dim b),
    // by the usual shift-and-mask steps: a few operations instead of a loop
    // over the bits (which made the keys a third of a 2D rebuild).
    static std::uint64_t spread(std::uint32_t c) {
        std::uint64_t v = c;
        if constexpr (Dim == 3) {
            v &= 0x1fffffULL;
            v = (v | v << 32) & 0x1f00000000ffffULL;
            v = (v | v << 16) & 0x1f0000ff0000ffULL;
            v = (v | v << 8) & 0x100f00f00f00f00fULL;
            v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
            v = (v | v << 2) & 0x1249249249249249ULL;
        } else if constexpr (Dim == 2) {
            v &= 0x7fffffffULL;
            v = (v | v << 16) & 0x0000ffff0000ffffULL;
            v = (v | v << 8) & 0x00ff00ff00ff00ffULL;
            v = (v | v << 4) & 0x0f0f0f0f0f0f0f0fULL;
            v = (v | v << 2) & 0x3333333333333333ULL;
            v = (v | v << 1) & 0x5555555555555555ULL;
        }
        return v;
    }
};

// The keys of n points (coordinate columns x[d]) on the grid of `box`, in parallel.
template <int Dim>
void morton_keys(const Box<Dim>& box, const std::array<const double*, Dim>& x, std::size_t n,
                 std::vector<std::uint64_t>& key) {
    const MortonGrid<Dim> grid(box, x, n);
    key.resize(n);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
        std::array<double, Dim> xi;
        for (int d = 0; d < Dim; ++d)
            xi[d] = x[d][i];
        key[i] = grid.key(xi);
    });
}

} // namespace engine
