// Orszag-Tang vortex: initial energies against REFERENCES.md, and a short
// run that stays finite with cleaning keeping div B small.
#include "apps/orszag_tang/orszag_tang.hpp"

#include <gtest/gtest.h>

namespace {

engine::Scene<2> vortex_scene() {
    engine::Scene<2> scene;
    scene.box = apps::orszag_tang::box();
    scene.eos = engine::Adiabatic{apps::orszag_tang::gamma};
    scene.conductivity = engine::ConductivityConst{1.0};
    engine::MhdConfig mhd;
    mhd.sigma = 0.3;
    scene.mhd = mhd;
    return scene;
}

TEST(OrszagTang, InitialEnergiesMatchTheReference) {
    const auto e = apps::orszag_tang::analytic_initial_energies();
    // REFERENCES.md: E_kin = 0.11052, E_mag = 0.039789, E_th = 0.19894.
    EXPECT_NEAR(e.kinetic, 0.11052, 5e-6);
    EXPECT_NEAR(e.magnetic, 0.039789, 5e-7);
    EXPECT_NEAR(e.thermal, 0.19894, 5e-6);
    engine::Simulation<2> sim(vortex_scene(), apps::orszag_tang::make_vortex(64, 1.2));
    sim.initialise();
    const auto s = sim.sums();
    // Kinetic and thermal energies are particle sums of the set fields: exact
    // (lattice sums of sin^2 are exact). The magnetic energy divides by the
    // SPH density, which the kernel sum on a lattice gets to ~3e-4.
    EXPECT_NEAR(s.kinetic, e.kinetic, 1e-6 * e.kinetic);
    EXPECT_NEAR(s.thermal, e.thermal, 1e-6 * e.thermal);
    EXPECT_NEAR(s.magnetic, e.magnetic, 1e-3 * e.magnetic);
}

TEST(OrszagTang, ShortRunStaysFiniteAndNearlyDivergenceFree) {
    engine::Simulation<2> sim(vortex_scene(), apps::orszag_tang::make_vortex(48, 1.2));
    sim.initialise();
    const double e0 = sim.sums().total();
    double worst = 0;
    while (sim.time() < 0.2 - 1e-12) {
        sim.step(0.2 - sim.time());
        worst = std::max(worst, sim.sums().divb_error_mean());
    }
    EXPECT_NEAR(sim.sums().total(), e0, 1e-2 * e0);
    EXPECT_LT(worst, 2e-2);
    EXPECT_GT(sim.sums().alpha_b_max, 0.0); // the switch sees the forming shocks
}

} // namespace
