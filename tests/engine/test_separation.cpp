// engine/separation.hpp: the pairing check. A square lattice's closest pair
// sits exactly one local spacing apart; a particle moved towards its
// neighbour is found, with its ids, for any thread count.
#include "engine/separation.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

namespace {

using engine::Field;

engine::Simulation<2> square_lattice(int n, double shift) {
    engine::Scene<2> scene;
    scene.box = {{0, 0}, {1, 1}, {true, true}};
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    const std::size_t N = static_cast<std::size_t>(n) * n;
    engine::Particles<2> p(N, {Field::position, Field::velocity, Field::mass,
                               Field::smoothing_length, Field::internal_energy});
    const double dx = 1.0 / n;
    for (std::size_t i = 0; i < N; ++i) {
        p.col(Field::position, 0)[i] = (static_cast<double>(i / n) + 0.5) * dx;
        p.col(Field::position, 1)[i] = (static_cast<double>(i % n) + 0.5) * dx;
        p.col(Field::mass)[i] = dx * dx;
        p.col(Field::smoothing_length)[i] = 1.2 * dx;
        p.col(Field::internal_energy)[i] = 1.0;
    }
    // Particle 5 (id 5) moves towards particle 6, its neighbour in y.
    p.col(Field::position, 1)[5] += shift * dx;
    return engine::Simulation<2>(scene, std::move(p));
}

TEST(ClosestPair, LatticeSpacingIsOneLocalSpacing) {
    auto sim = square_lattice(16, 0.0);
    sim.initialise();
    const auto c = engine::closest_pair(sim);
    // h / hfact is the spacing to the lattice sum's error (about 1e-4 here).
    EXPECT_NEAR(c.ratio, 1.0, 1e-3);
    EXPECT_TRUE(c.found());
    EXPECT_LT(c.id_a, c.id_b);
}

TEST(ClosestPair, FindsTheDisplacedParticleWithAnyThreadCount) {
    engine::ClosestPair one, two;
    for (int threads : {1, 2}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        auto sim = square_lattice(16, 0.4);
        sim.initialise();
        (threads == 1 ? one : two) = engine::closest_pair(sim);
    }
    EXPECT_EQ(one.id_a, 5);
    EXPECT_EQ(one.id_b, 6);
    // 0.6 dx apart, over spacings (h / hfact) that the density solve moved by a few per cent.
    EXPECT_NEAR(one.ratio, 0.6, 0.05);
    EXPECT_EQ(one.ratio, two.ratio);
    EXPECT_EQ(one.id_a, two.id_a);
    EXPECT_EQ(one.id_b, two.id_b);
}

} // namespace
