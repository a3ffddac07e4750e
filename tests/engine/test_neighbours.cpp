// Neighbour lists agree with brute force and with the KD-tree reference
// (periodic included), in any store order and for any thread count; the
// interaction lists hold exactly the pairs inside either support; and the
// classic lattice count: 57 within 2h for the cubic kernel at hfact 1.2.
#include "engine/neighbour_maintenance.hpp"
#include "engine/neighbours.hpp"
#include "support/lattice.hpp"
#include "support/reference_neighbours.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace {

// n points uniform in the unit cube (each coordinate column drawn in turn),
// then n search radii uniform in [rmin, rmax).
std::pair<std::array<std::vector<double>, 3>, std::vector<double>>
uniform_unit_cloud(std::size_t n, double rmin, double rmax, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1), rr(rmin, rmax);
    std::array<std::vector<double>, 3> x;
    for (auto& c : x) {
        c.resize(n);
        for (auto& v : c)
            v = u(rng);
    }
    std::vector<double> radius(n);
    for (auto& r : radius)
        r = rr(rng);
    return {std::move(x), std::move(radius)};
}

// Per block of consecutive particles: itself and the blocks of its
// particles' neighbours, ascending, by the definition.
engine::BlockHalos halos_by_division(const engine::NeighbourLists& lists, std::size_t block_size,
                                     std::size_t n) {
    engine::BlockHalos halos((n + block_size - 1) / block_size);
    for (std::size_t b = 0; b < halos.size(); ++b) {
        std::vector<std::uint32_t> met{static_cast<std::uint32_t>(b)};
        for (std::size_t i = b * block_size; i < std::min(n, (b + 1) * block_size); ++i)
            for (const auto j : lists.of(i))
                met.push_back(static_cast<std::uint32_t>(j / block_size));
        std::sort(met.begin(), met.end());
        met.erase(std::unique(met.begin(), met.end()), met.end());
        halos[b].assign(met.begin(), met.end());
    }
    return halos;
}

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
    const auto brute = testing_support::brute_force_neighbours<Dim>(box, ptr, radius.data(), n);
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

// A clumpy cloud sorted along the Morton curve, as the engine's store is:
// radii spanning a factor 10 (dense clumps, sparse voids), so that lists are
// far from symmetric in the directed sense and leaves hold mixed radii.
TEST(Neighbours, ChunkTreeMatchesKdTreeAndBruteForceOnASortedClumpyCloud) {
    const engine::Box<3> box{{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, {true, true, true}};
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    std::normal_distribution<double> clump(0.0, 0.03);
    const std::size_t n = 4000;
    engine::Particles<3> p(n, {engine::Field::position, engine::Field::smoothing_length});
    for (std::size_t i = 0; i < n; ++i) {
        const bool dense = i % 2 == 0; // half the particles in a clump at the origin
        for (int d = 0; d < 3; ++d) {
            double v = dense ? clump(rng) : u(rng);
            v -= std::floor(v + 0.5); // into [-0.5, 0.5)
            p.col(engine::Field::position, d)[i] = v;
        }
        p.col(engine::Field::smoothing_length)[i] = dense ? 0.006 : 0.06;
    }
    // The maintenance sorts the store, builds with the chunk tree and keeps
    // the search radii it used.
    engine::NeighbourMaintenance<3> nm(box, 2.0, 0.15, 64);
    nm.rebuild(p);
    std::array<const double*, 3> x;
    for (int d = 0; d < 3; ++d)
        x[d] = nm.build_positions()[d].data();
    const auto kd = testing_support::kdtree_neighbours<3>(box, x, nm.search_radii().data(), n);
    const auto brute =
        testing_support::brute_force_neighbours<3>(box, x, nm.search_radii().data(), n);
    ASSERT_EQ(nm.lists().offset, brute.offset);
    ASSERT_EQ(nm.lists().index, brute.index);
    ASSERT_EQ(kd.index, brute.index);
    EXPECT_GT(nm.lists().total(), 20 * n);
}

// On a store sorted along the curve the leaves are the curve's cells (more of
// them than runs of 16; on a line, runs), and the lists stay exact: clumps, voids and a stack
// of coincident particles (more than a leaf holds at one key), in 1D, 2D, 3D.
template <int Dim>
void expect_exact_lists_from_curve_cells(unsigned seed) {
    engine::Box<Dim> box;
    for (int d = 0; d < Dim; ++d) {
        box.lo[d] = 0.0;
        box.hi[d] = 1.0;
        box.periodic[d] = d != 1; // one open axis from 2D on
    }
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> clump(0.0, 0.02);
    const std::size_t n = Dim == 1 ? 600 : 3000;
    const double h_void = Dim == 1 ? 0.004 : Dim == 2 ? 0.03 : 0.1; // ~1.2 void spacings
    engine::Particles<Dim> p(n, {engine::Field::position, engine::Field::smoothing_length});
    for (std::size_t i = 0; i < n; ++i) {
        const int kind = static_cast<int>(i % 10); // 0: coincident, 1-4: clump, 5-9: void
        for (int d = 0; d < Dim; ++d) {
            double v = kind == 0 ? 0.3 : kind < 5 ? 0.7 + clump(rng) : u(rng);
            p.col(engine::Field::position, d)[i] = v - std::floor(v);
        }
        p.col(engine::Field::smoothing_length)[i] = kind == 0  ? 0.1 * h_void
                                                    : kind < 5 ? 0.2 * h_void
                                                               : h_void;
    }
    // Blocks of 49: j * (1 / 49) rounds below j / 49 for j = 49 2^k, where
    // the halos' block of an entry needs its correction.
    engine::NeighbourMaintenance<Dim> nm(box, 2.0, 0.3, 49);
    nm.rebuild(p);
    if (Dim > 1) {
        EXPECT_GT(nm.last_profile().search_phases.leaves, (n + 15) / 16);
    }
    std::array<const double*, Dim> x;
    for (int d = 0; d < Dim; ++d)
        x[d] = nm.build_positions()[d].data();
    const auto brute =
        testing_support::brute_force_neighbours<Dim>(box, x, nm.search_radii().data(), n);
    ASSERT_EQ(nm.lists().offset, brute.offset);
    ASSERT_EQ(nm.lists().index, brute.index);
    EXPECT_GT(nm.lists().total(), 4 * n);
    EXPECT_EQ(nm.halos(), halos_by_division(nm.lists(), nm.block_size(), n));

    // The same cloud in store order shuffled: runs of 16, the same lists.
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), rng);
    std::array<std::vector<double>, Dim> xs;
    std::vector<double> rs(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int d = 0; d < Dim; ++d)
            xs[d].push_back(x[d][order[i]]);
        rs[i] = nm.search_radii()[order[i]];
    }
    std::array<const double*, Dim> xsp;
    for (int d = 0; d < Dim; ++d)
        xsp[d] = xs[d].data();
    engine::SearchProfile profile;
    const auto shuffled = engine::NeighbourSearch<Dim>(box).build(xsp, rs.data(), n, &profile);
    EXPECT_EQ(profile.leaves, (n + 15) / 16);
    EXPECT_EQ(shuffled.index,
              testing_support::brute_force_neighbours<Dim>(box, xsp, rs.data(), n).index);
}

TEST(Neighbours, ExactListsFromCurveCells1D) {
    expect_exact_lists_from_curve_cells<1>(21);
}
TEST(Neighbours, ExactListsFromCurveCells2D) {
    expect_exact_lists_from_curve_cells<2>(22);
}
TEST(Neighbours, ExactListsFromCurveCells3D) {
    expect_exact_lists_from_curve_cells<3>(23);
}

TEST(Neighbours, SameListsForAnyThreadCount) {
    const engine::Box<3> box{{0, 0, 0}, {1, 1, 1}, {true, false, true}};
    const std::size_t n = 6000;
    auto [x, radius] = uniform_unit_cloud(n, 0.02, 0.1, 12);
    const std::array<const double*, 3> ptr{x[0].data(), x[1].data(), x[2].data()};
    engine::NeighbourLists one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = engine::NeighbourSearch<3>(box).build(ptr, radius.data(), n);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        engine::NeighbourSearch<3> search(box);
        search.build(ptr, radius.data(), n, two); // into reused storage, twice
        search.build(ptr, radius.data(), n, two);
    }
    EXPECT_EQ(one.offset, two.offset);
    EXPECT_EQ(one.index, two.index);
}

// After a step, each particle's interaction list is its candidate list
// less exactly the pairs outside both kernel supports, in the same order.
TEST(Neighbours, InteractionListsKeepExactlyThePairsInsideEitherSupport) {
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.numerics.skin = 0.3; // many candidates outside both supports
    auto ic = testing_support::cubic_lattice(12, 1.0, 1.2);
    testing_support::perturb_velocities(ic, 0.5, 3);
    engine::Simulation<3> sim(scene, std::move(ic));
    sim.initialise();
    sim.step(1.0);
    const auto& nm = sim.neighbour_maintenance();
    const auto& p = sim.particles();
    const double* h = p.col(engine::Field::smoothing_length);
    std::size_t dropped = 0, kept = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        std::vector<std::uint32_t> expected;
        for (auto j : nm.lists().of(i)) {
            double r2 = 0;
            for (int d = 0; d < 3; ++d) {
                double dx =
                    p.col(engine::Field::position, d)[i] - p.col(engine::Field::position, d)[j];
                dx -= std::round(dx);
                r2 += dx * dx;
            }
            const double support = 2.0 * std::max(h[i], h[j]);
            if (r2 < support * support)
                expected.push_back(j);
            else
                ++dropped;
        }
        const std::uint32_t* got = nm.interaction_index() + nm.lists().offset[i];
        ASSERT_EQ(std::vector<std::uint32_t>(got, got + nm.interaction_count()[i]), expected)
            << "particle " << i;
        kept += expected.size();
    }
    // The test means something: with skin 0.3 about half the candidates are outside.
    EXPECT_GT(dropped, kept / 4);
    // Every later walk of block b waits for block b's compaction.
    const auto& stages = sim.graph().stages();
    const auto at = [&](const std::string& name) {
        return static_cast<std::size_t>(
            std::find_if(stages.begin(), stages.end(),
                         [&](const auto& s) { return s.name == name; }) -
            stages.begin());
    };
    for (std::size_t b = 0; b < sim.block_count(); ++b) {
        const auto before = sim.graph().predecessors(at("forces"), b);
        EXPECT_NE(std::find(before.begin(), before.end(), std::pair{at("interactions"), b}),
                  before.end())
            << "block " << b;
    }
}

TEST(Neighbours, ListsAreSymmetricAndSorted) {
    const engine::Box<3> box{{0, 0, 0}, {1, 1, 1}, {true, false, true}};
    const std::size_t n = 2000;
    auto [x, radius] = uniform_unit_cloud(n, 0.03, 0.15, 7);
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
                 engine::SupportExceedsBox);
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
