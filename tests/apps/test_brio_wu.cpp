// Brio & Wu (1988) at 800 particles in the left half against the plateau
// states of docs/references.md (values read off reference solutions, ~3 %).
#include "apps/brio_wu/brio_wu.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using engine::Field;

std::unique_ptr<engine::Simulation<1>> run_brio_wu(engine::ResistivitySwitch sw) {
    const auto tube = apps::brio_wu::config();
    engine::Scene<1> scene;
    scene.box = apps::tube_box_1d();
    scene.eos = engine::Adiabatic{tube.gamma};
    scene.viscosity = engine::ViscosityConst{1.0};
    scene.conductivity = engine::ConductivityConst{1.0};
    engine::MhdConfig mhd;
    mhd.resistivity = sw;
    scene.mhd = mhd;
    auto sim =
        std::make_unique<engine::Simulation<1>>(scene, apps::make_tube_1d(tube, 1600, 1.2, true));
    sim->initialise();
    while (sim->time() < 0.1 - 1e-12)
        sim->step(0.1 - sim->time());
    return sim;
}

void expect_plateaus(const engine::Simulation<1>& sim) {
    const auto& p = sim.particles();
    for (const auto& c : apps::brio_wu::plateau_checks()) {
        const auto m = apps::plateau_mean(p, c.field, c.component, c.x0, c.x1);
        ASSERT_GT(m.count, 5u) << c.name;
        if (c.name == "P after fast rarefaction") {
            // The tabulated pair (0.676, 0.447) is not isentropic (rho^2 = 0.457
            // for gamma = 2), so P is checked against the exact isentrope of the
            // measured density instead: the fast rarefaction must not heat.
            const auto rho = apps::plateau_mean(p, Field::density, 0, c.x0, c.x1);
            EXPECT_NEAR(m.mean, rho.mean * rho.mean, 5e-3 * m.mean) << c.name;
            continue;
        }
        EXPECT_NEAR(m.mean, c.expected, 0.03 * std::fabs(c.expected)) << c.name;
    }
}

TEST(BrioWu, PlateausWithTriccoPriceSwitch) {
    expect_plateaus(*run_brio_wu(engine::ResistivityTP13{0.0, 1.0}));
}

TEST(BrioWu, PlateausWithConstantResistivity) {
    const auto sim = run_brio_wu(engine::ResistivityConst{1.0});
    expect_plateaus(*sim);
    // B_x is constant in the continuum 1D problem. SPMHD evolves B/rho with
    // rho from the kernel sum, so B_x drifts only by the small mismatch
    // between the two (measured 3.6e-4 relative at t = 0.1).
    const auto& p = sim->particles();
    for (std::size_t i = 0; i < p.size(); ++i)
        ASSERT_NEAR(p.col(Field::B, 0)[i], 0.75, 1e-3 * 0.75);
}

TEST(BrioWu, SwitchStaysOffInUniformRegionsAndOnAtTheWaves) {
    const auto sim = run_brio_wu(engine::ResistivityTP13{0.0, 1.0});
    const auto& p = sim->particles();
    double far = 0, waves = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.col(Field::position)[i], a = p.col(Field::alpha_B)[i];
        if (x > -0.45 && x < -0.3) far = std::max(far, a); // ahead of the left fast rarefaction
        if (x > -0.05 && x < 0.2) waves = std::max(waves, a);
    }
    EXPECT_LT(far, 1e-10); // undisturbed state: grad B = 0 to round-off
    EXPECT_GT(waves, 0.1); // the compound wave, contact and slow shock
}

} // namespace
