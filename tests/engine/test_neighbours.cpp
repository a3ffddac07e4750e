// Neighbour lists agree with brute force (periodic included), and the
// classic lattice count: 57 within 2h for the cubic kernel at hfact 1.2.
#include "engine/neighbours.hpp"
#include "support/lattice.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

template <int Dim>
void expect_same_as_brute_force(const engine::Box<Dim>& box, std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::array<std::vector<double>, Dim> x;
    for (int d = 0; d < Dim; ++d) {
        std::uniform_real_distribution<double> u(box.lo[d], box.hi[d]);
        x[d].resize(n);
        for (auto& v : x[d])
            v = u(rng);
    }
    std::uniform_real_distribution<double> rr(0.02, 0.12); // variable search radii
    std::vector<double> radius(n);
    for (auto& r : radius)
        r = rr(rng);
    std::array<const double*, Dim> ptr;
    for (int d = 0; d < Dim; ++d)
        ptr[d] = x[d].data();

    const auto tree = engine::NeighbourSearch<Dim>(box).build(ptr, radius.data(), n);
    const auto brute = engine::brute_force_neighbours<Dim>(box, ptr, radius.data(), n);
    ASSERT_EQ(tree.offset, brute.offset);
    ASSERT_EQ(tree.index, brute.index);
    EXPECT_GT(tree.total(), n); // the test means something: particles do have neighbours
}

TEST(Neighbours, MatchBruteForceOpenBox3D) {
    expect_same_as_brute_force<3>({{0, 0, 0}, {1, 1, 1}, {false, false, false}}, 3000, 1);
}
TEST(Neighbours, MatchBruteForcePeriodic3D) {
    expect_same_as_brute_force<3>({{0, 0, 0}, {1, 1, 1}, {true, true, true}}, 3000, 2);
}
TEST(Neighbours, MatchBruteForcePeriodicSubset2D) {
    expect_same_as_brute_force<2>({{-1, 0}, {0, 0.5}, {true, false}}, 2000, 3);
    expect_same_as_brute_force<2>({{-1, 0}, {0, 0.5}, {false, true}}, 2000, 4);
}
TEST(Neighbours, MatchBruteForce1D) {
    expect_same_as_brute_force<1>({{0}, {1}, {true}}, 500, 5);
    expect_same_as_brute_force<1>({{0}, {1}, {false}}, 500, 6);
}

TEST(Neighbours, ListsAreSymmetricAndSorted) {
    const engine::Box<3> box{{0, 0, 0}, {1, 1, 1}, {true, false, true}};
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1), rr(0.03, 0.15);
    const std::size_t n = 2000;
    std::array<std::vector<double>, 3> x;
    for (auto& c : x) {
        c.resize(n);
        for (auto& v : c)
            v = u(rng);
    }
    std::vector<double> radius(n);
    for (auto& r : radius)
        r = rr(rng);
    const auto lists = engine::NeighbourSearch<3>(box).build(
        {x[0].data(), x[1].data(), x[2].data()}, radius.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto li = lists.of(i);
        ASSERT_TRUE(std::is_sorted(li.begin(), li.end()));
        for (auto j : li) {
            const auto lj = lists.of(j);
            ASSERT_TRUE(std::binary_search(lj.begin(), lj.end(), static_cast<std::uint32_t>(i)));
        }
    }
}

TEST(Neighbours, RejectsPeriodicBoxSmallerThanTwiceTheSearchRadius) {
    const engine::Box<1> box{{0}, {1}, {true}};
    std::vector<double> x = {0.1, 0.5}, r = {0.6, 0.6};
    EXPECT_THROW(engine::NeighbourSearch<1>(box).build({x.data()}, r.data(), 2),
                 std::runtime_error);
}

TEST(Neighbours, FiftySevenOnACubicLatticeWithTheCubicKernel) {
    // Phantom's test: cubic kernel, hfact 1.2, cubic lattice -> 57 neighbours
    // within 2h, the particle itself included.
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    engine::Simulation<3> sim(scene, testing_support::cubic_lattice(16, 1.0, 1.2));
    sim.initialise();
    const auto& p = sim.particles();
    const double* h = p.col(engine::Field::smoothing_length);
    for (std::size_t i = 0; i < p.size(); i += 97) {
        std::size_t inside = 1; // self
        for (auto j : sim.neighbours().of(i)) {
            double r2 = 0;
            for (int d = 0; d < 3; ++d) {
                double dx =
                    p.col(engine::Field::position, d)[i] - p.col(engine::Field::position, d)[j];
                dx -= std::round(dx);
                r2 += dx * dx;
            }
            inside += r2 < 4.0 * h[i] * h[i];
        }
        EXPECT_EQ(inside, 57u) << "particle " << i;
    }
}

} // namespace
