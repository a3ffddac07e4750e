// Orszag-Tang vortex: initial energies against docs/references.md, and a short
// run that stays finite with cleaning keeping div B small.
#include "apps/orszag_tang/orszag_tang.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace {

engine::Scene<2> vortex_scene() {
    engine::Scene<2> scene;
    scene.box = apps::orszag_tang::box();
    scene.eos = engine::Adiabatic{apps::orszag_tang::gamma};
    scene.conductivity = engine::ConductivityConst{1.0};
    engine::MhdConfig mhd;
    mhd.sigma = 0.3;
    mhd.clean_factor = 3.0; // the app's default (c_h = 3 v_fast)
    scene.mhd = mhd;
    return scene;
}

// --no-cleaning drops the psi equation and the cleaning wave's timestep limit:
// with c_h = 3 v_fast that limit is 3x tighter than the Courant condition, so
// the run to t = 0.05 at 32^2 took 18 steps instead of 10 before the fix.
TEST(OrszagTang, NoCleaningRunsNoCleaningAndTakesCourantSteps) {
    auto steps_to = [](bool cleaning) {
        auto scene = vortex_scene();
        scene.mhd->cleaning = cleaning;
        engine::Simulation<2> sim(scene, apps::orszag_tang::make_vortex(32, 1.2));
        sim.initialise();
        EXPECT_EQ(sim.particles().has(engine::Field::psi_ch), cleaning);
        EXPECT_EQ(sim.diagnostics().has("psi_energy"), cleaning);
        while (sim.time() < 0.05 - 1e-12)
            sim.step(0.05 - sim.time());
        return sim.steps();
    };
    const std::size_t with = steps_to(true), without = steps_to(false);
    std::printf("Orszag-Tang 32^2 to t = 0.05: %zu steps with cleaning (c_h = 3 v_fast), %zu "
                "without\n",
                with, without);
    EXPECT_LE(without, 11u);
    EXPECT_GE(with, 2 * without - 2); // the cleaning limit binds when cleaning is on
}

// --plasma-beta scales B0 = sqrt(2 P0 / beta): the standard vortex is 10/3
// (B0 = 1/sqrt(4 pi)), E_mag goes as 1/beta, the fast speed is
// sqrt(c_s^2 + B0^2 / rho0) = sqrt(1 + 1.2 / beta), and the particles carry
// that field; a beta that is not positive is refused with its name.
TEST(OrszagTang, PlasmaBetaScalesTheField) {
    namespace ot = apps::orszag_tang;
    const double standard = ot::analytic_initial_energies().magnetic;
    EXPECT_DOUBLE_EQ(ot::analytic_initial_energies(ot::standard_plasma_beta).magnetic, standard);
    EXPECT_NEAR(ot::analytic_initial_energies(0.01).magnetic, standard * (10.0 / 3.0) / 0.01,
                1e-12 * standard / 0.01);
    EXPECT_NEAR(ot::fast_speed(), std::sqrt(1.36), 1e-12);
    EXPECT_NEAR(ot::fast_speed(1e-4), std::sqrt(1.0 + 1.2e4), 1e-9);
    const auto weak = ot::make_vortex(16, 1.2), strong = ot::make_vortex(16, 1.2, 1e-4);
    const double scale = std::sqrt((10.0 / 3.0) / 1e-4);
    for (std::size_t i = 0; i < weak.size(); ++i)
        for (int k = 0; k < 2; ++k)
            EXPECT_NEAR(strong.col(engine::Field::B, k)[i],
                        scale * weak.col(engine::Field::B, k)[i], 1e-12 * scale);
    EXPECT_THROW(ot::make_vortex(16, 1.2, 0.0), std::invalid_argument);
    try {
        ot::analytic_initial_energies(-1.0);
        ADD_FAILURE() << "a negative beta was taken";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("--plasma-beta"), std::string::npos) << e.what();
    }
}

TEST(OrszagTang, InitialEnergiesMatchTheReference) {
    const auto e = apps::orszag_tang::analytic_initial_energies();
    // docs/references.md: E_kin = 0.11052, E_mag = 0.039789, E_th = 0.19894.
    EXPECT_NEAR(e.kinetic, 0.11052, 5e-6);
    EXPECT_NEAR(e.magnetic, 0.039789, 5e-7);
    EXPECT_NEAR(e.thermal, 0.19894, 5e-6);
    engine::Simulation<2> sim(vortex_scene(), apps::orszag_tang::make_vortex(64, 1.2));
    sim.initialise();
    const auto& s = sim.diagnostics();
    // Kinetic and thermal energies are particle sums of the set fields: exact
    // (lattice sums of sin^2 are exact). The magnetic energy divides by the
    // SPH density, which the kernel sum on a lattice gets to ~3e-4.
    EXPECT_NEAR(s["kinetic"], e.kinetic, 1e-6 * e.kinetic);
    EXPECT_NEAR(s["thermal"], e.thermal, 1e-6 * e.thermal);
    EXPECT_NEAR(s["magnetic"], e.magnetic, 1e-3 * e.magnetic);
}

TEST(OrszagTang, ShortRunStaysFiniteAndNearlyDivergenceFree) {
    engine::Simulation<2> sim(vortex_scene(), apps::orszag_tang::make_vortex(48, 1.2));
    sim.initialise();
    const double e0 = sim.diagnostics()["total"];
    double worst = 0;
    while (sim.time() < 0.2 - 1e-12) {
        sim.step(0.2 - sim.time());
        worst = std::max(worst, sim.diagnostics()["divb_error_mean"]);
    }
    EXPECT_NEAR(sim.diagnostics()["total"], e0, 1e-2 * e0);
    EXPECT_LT(worst, 2e-2);
    EXPECT_GT(sim.diagnostics()["alpha_b_max"], 0.0); // the switch sees the forming shocks
}

} // namespace

namespace {

// The seed's central comparison at 128^2 (docs/references.md): the Tricco-Price
// switch is less dissipative than alpha_B = 1, so it keeps more magnetic
// energy; the run goes to t = 1 with total energy conserved to 1e-2.
struct VortexRun {
    double emag_half = 0, energy_drift = 0, worst_divb = 0;
    bool finished = false;
};

VortexRun run_vortex(engine::ResistivitySwitch sw, double t_end) {
    engine::Scene<2> scene = vortex_scene();
    scene.mhd->resistivity = sw;
    engine::Simulation<2> sim(scene, apps::orszag_tang::make_vortex(128, 1.2));
    sim.initialise();
    const double e0 = sim.diagnostics()["total"];
    VortexRun r;
    for (double t_out : {0.5, t_end}) {
        while (sim.time() < t_out - 1e-12) {
            sim.step(t_out - sim.time());
            r.worst_divb = std::max(r.worst_divb, sim.diagnostics()["divb_error_mean"]);
        }
        if (t_out == 0.5) r.emag_half = sim.diagnostics()["magnetic"];
    }
    r.energy_drift = std::fabs(sim.diagnostics()["total"] - e0) / e0;
    r.finished = sim.time() >= t_end - 1e-12;
    return r;
}

TEST(OrszagTang, TriccoPriceKeepsMoreMagneticEnergyThanConstantResistivityAt128) {
    const auto tp13 = run_vortex(engine::ResistivityTP13{0.0, 1.0}, 1.0);
    const auto fixed = run_vortex(engine::ResistivityConst{1.0}, 0.5);
    std::printf("OT 128^2: E_mag(0.5) tp13 %.5f, const %.5f; tp13 energy drift to t=1 %.2e, worst "
                "mean h|divB|/|B| %.3e\n",
                tp13.emag_half, fixed.emag_half, tp13.energy_drift, tp13.worst_divb);
    EXPECT_TRUE(tp13.finished); // no NaN stopped it
    EXPECT_LT(tp13.energy_drift, 1e-2);
    EXPECT_GT(tp13.emag_half, fixed.emag_half);
    EXPECT_LT(tp13.worst_divb, 1e-2); // docs/references.md: 0.1-1 % with cleaning
}

} // namespace
