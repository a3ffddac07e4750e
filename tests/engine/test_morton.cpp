// Morton keys (engine/morton.hpp): the shift-and-mask interleave equals the
// bit-by-bit definition, and keys order points along the Z curve.
#include "engine/morton.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

// The definition: bits taken most significant first, axis 0 first in each.
template <int Dim>
std::uint64_t interleave_bit_by_bit(const std::array<std::uint32_t, Dim>& c) {
    std::uint64_t k = 0;
    for (int b = engine::MortonGrid<Dim>::bits - 1; b >= 0; --b)
        for (int d = 0; d < Dim; ++d)
            k = (k << 1) | ((c[d] >> b) & 1u);
    return k;
}

template <int Dim>
void expect_interleave_matches_definition(unsigned seed) {
    constexpr int bits = engine::MortonGrid<Dim>::bits;
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<std::uint32_t> u(0, (1u << bits) - 1);
    for (int trial = 0; trial < 20000; ++trial) {
        std::array<std::uint32_t, Dim> c;
        for (auto& v : c)
            v = trial == 0 ? (1u << bits) - 1 : u(rng); // all ones first: every bit placed
        std::uint64_t fast = 0;
        for (int d = 0; d < Dim; ++d)
            fast |= engine::MortonGrid<Dim>::spread(c[d]) << (Dim - 1 - d);
        ASSERT_EQ(fast, interleave_bit_by_bit<Dim>(c)) << "trial " << trial;
    }
}

TEST(Morton, InterleaveMatchesTheBitByBitDefinition2D) {
    expect_interleave_matches_definition<2>(1);
}
TEST(Morton, InterleaveMatchesTheBitByBitDefinition3D) {
    expect_interleave_matches_definition<3>(2);
}

TEST(Morton, KeysFollowTheZCurveInAUnitBox) {
    const engine::Box<2> box{{0, 0}, {1, 1}, {true, true}};
    const double x0[] = {0.1, 0.9, 0.1, 0.9}, x1[] = {0.1, 0.1, 0.9, 0.9};
    const engine::MortonGrid<2> grid(box, {x0, x1}, 4);
    // Z order of the quadrants: (lo, lo), then axis 1 varies fastest.
    EXPECT_LT(grid.key({0.1, 0.1}), grid.key({0.1, 0.9}));
    EXPECT_LT(grid.key({0.1, 0.9}), grid.key({0.9, 0.1}));
    EXPECT_LT(grid.key({0.9, 0.1}), grid.key({0.9, 0.9}));
}

} // namespace
