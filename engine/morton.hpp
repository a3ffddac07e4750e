// Morton (Z-order) keys: the bits of quantised coordinates interleaved, so
// that particles close in space get close keys. NeighbourMaintenance sorts the
// store by them; the neighbour search cuts its leaves at the cells they imply.
//
//   engine::MortonGrid<3> grid(box, x, n);   // quantisation of this box
//   std::uint64_t k = grid.key({x0, y0, z0});  // key_bits significant bits
#pragma once

#include "engine/neighbours.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace engine {

template <int Dim>
struct MortonGrid {
    static constexpr int bits = Dim == 1 ? 63 : Dim == 2 ? 31 : 21; // per axis
    static constexpr int key_bits = Dim * bits;

    std::array<double, Dim> lo{}, span{};

    // Periodic axes span the box; open axes the points' own extent.
    MortonGrid(const Box<Dim>& box, const std::array<const double*, Dim>& x, std::size_t n) {
        for (int d = 0; d < Dim; ++d) {
            const auto [mn, mx] = std::minmax_element(x[d], x[d] + n);
            const bool open = !box.periodic[d] && n > 0;
            lo[d] = open ? *mn : box.lo[d];
            span[d] = std::max(open ? *mx - *mn : box.length(d), 1e-300);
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
        std::uint64_t k = 0;
        for (int b = bits - 1; b >= 0; --b)
            for (int d = 0; d < Dim; ++d)
                k = (k << 1) | ((c[d] >> b) & 1u);
        return k;
    }
};

} // namespace engine
