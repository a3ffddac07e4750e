// The neighbour search's innermost test (engine/leaf_pairs.hpp): for leaves of
// every length from 1 to 16, with the query particle inside or outside the
// leaf, in open and periodic boxes, the vector kernel and the portable one
// both return exactly the brute-force set, in index order, self excluded; and
// a pair's bit is the same whichever of its particles asks, which the search
// needs to hand one test's answer to both sides.
#include "engine/leaf_pairs.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace {

template <int Dim>
struct Cloud {
    std::array<std::vector<double>, Dim> x;
    std::vector<double> radius;
    std::array<const double*, Dim> columns() const {
        std::array<const double*, Dim> c;
        for (int d = 0; d < Dim; ++d)
            c[d] = x[d].data();
        return c;
    }
};

// n points in [0, 1)^Dim, radii in [0.05, 0.1 + 0.1 Dim): a leaf then holds
// both neighbours and non-neighbours of most query points.
template <int Dim>
Cloud<Dim> random_cloud(std::size_t n, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0, 1), r(0.05, 0.1 + 0.1 * Dim);
    Cloud<Dim> c;
    for (auto& col : c.x) {
        col.resize(n);
        for (auto& v : col)
            v = u(rng);
    }
    c.radius.resize(n);
    for (auto& v : c.radius)
        v = r(rng);
    return c;
}

template <int Dim>
std::vector<std::uint32_t> brute_force(const Cloud<Dim>& c, std::uint32_t a, std::uint32_t first,
                                       std::uint32_t last, const physics::PeriodicWrap<Dim>& wrap) {
    std::vector<std::uint32_t> out;
    for (std::uint32_t b = first; b < last; ++b) {
        if (b == a) continue;
        double r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            const double dx = wrap.apply(c.x[d][a] - c.x[d][b], d);
            r2 += dx * dx;
        }
        const double reach = std::max(c.radius[a], c.radius[b]);
        if (r2 < reach * reach) out.push_back(b);
    }
    return out;
}

template <int Dim>
void expect_kernels_match_brute_force(const physics::PeriodicWrap<Dim>& wrap, unsigned seed) {
    std::mt19937_64 rng(seed);
    const Cloud<Dim> cloud = random_cloud<Dim>(64, rng);
    const auto x = cloud.columns();
    std::size_t kept_total = 0, tested_total = 0;
    for (std::uint32_t count = 1; count <= engine::kLeafSize; ++count)
        for (std::uint32_t first : {0u, 16u, 40u})
            for (std::uint32_t a = 0; a < 64; a += 3) {
                const std::uint32_t last = first + count;
                const auto leaf = engine::leaf_span<Dim>(x, cloud.radius.data(), first, last);
                std::array<double, Dim> xa;
                for (int d = 0; d < Dim; ++d)
                    xa[d] = cloud.x[d][a];
                const auto expected = brute_force<Dim>(cloud, a, first, last, wrap);
                // Slots past the returned count are scratch: poison them to see they are ignored.
                std::vector<std::uint32_t> fast(engine::kLeafSize, 999u),
                    portable(engine::kLeafSize, 999u);
                const auto nf = engine::hit_indices(
                    engine::leaf_hits<Dim>(xa, cloud.radius[a], a, leaf, wrap), first, fast.data());
                const auto np = engine::hit_indices_portable(
                    engine::leaf_hits_portable<Dim>(xa, cloud.radius[a], a, leaf, wrap), first,
                    portable.data());
                fast.resize(nf);
                portable.resize(np);
                ASSERT_EQ(fast, expected) << "leaf [" << first << ", " << last << "), a = " << a;
                ASSERT_EQ(portable, expected) << "leaf [" << first << ", " << last << ")";
                kept_total += expected.size();
                tested_total += count;
            }
    // The test means something: thousands of candidates, and a few per cent
    // to half of them neighbours (6 % in the open 3D box, 29 % on the line).
    EXPECT_GT(kept_total, tested_total / 20);
    EXPECT_LT(kept_total, tested_total / 2);
}

// Every pair of a random cloud (periodic, so that many pairs are minimum
// images), asked from both sides: the bits agree, in both kernels. Particles
// are one-particle leaves, so that each bit is one pair's answer.
template <int Dim>
void expect_hits_symmetric(const physics::PeriodicWrap<Dim>& wrap, unsigned seed) {
    std::mt19937_64 rng(seed);
    // Unequal radii: a test of r_ab against the asker's radius alone fails here.
    const Cloud<Dim> cloud = random_cloud<Dim>(80, rng);
    const auto x = cloud.columns();
    std::size_t hits = 0;
    for (std::uint32_t a = 0; a < 80; ++a)
        for (std::uint32_t b = 0; b < 80; ++b) {
            std::array<double, Dim> xa, xb;
            for (int d = 0; d < Dim; ++d)
                xa[d] = cloud.x[d][a], xb[d] = cloud.x[d][b];
            const auto leaf_a = engine::leaf_span<Dim>(x, cloud.radius.data(), a, a + 1);
            const auto leaf_b = engine::leaf_span<Dim>(x, cloud.radius.data(), b, b + 1);
            const auto ab = engine::leaf_hits<Dim>(xa, cloud.radius[a], a, leaf_b, wrap);
            const auto ba = engine::leaf_hits<Dim>(xb, cloud.radius[b], b, leaf_a, wrap);
            ASSERT_EQ(ab, ba) << "a = " << a << ", b = " << b;
            ASSERT_EQ(engine::leaf_hits_portable<Dim>(xa, cloud.radius[a], a, leaf_b, wrap), ab);
            hits += ab;
        }
    EXPECT_GT(hits, 80u); // neighbours found, not an empty agreement
}

TEST(LeafPairs, HitsAgreeFromBothSides) {
    expect_hits_symmetric<3>(physics::PeriodicWrap<3>({1.0, 1.0, 1.0}), 5);
    expect_hits_symmetric<2>(physics::PeriodicWrap<2>({1.0, 0.0}), 6);
    expect_hits_symmetric<1>(physics::PeriodicWrap<1>({1.0}), 7);
}

TEST(LeafPairs, OpenBox3D) {
    expect_kernels_match_brute_force<3>({}, 1);
}

TEST(LeafPairs, PeriodicBox3D) {
    // A short period so that many pairs are close only through the boundary.
    expect_kernels_match_brute_force<3>(physics::PeriodicWrap<3>({1.0, 1.0, 1.0}), 2);
}

TEST(LeafPairs, PeriodicSubset2D) {
    expect_kernels_match_brute_force<2>(physics::PeriodicWrap<2>({1.0, 0.0}), 3);
}

TEST(LeafPairs, Line1D) {
    expect_kernels_match_brute_force<1>(physics::PeriodicWrap<1>({1.0}), 4);
}

} // namespace
