// Ryu & Jones (1995) tubes: plateau states against the paper's tables, and
// runs that stay finite and conserve total energy with every MHD term on.
#include "apps/ryu_jones/ryu_jones.hpp"
#include "engine/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace {

// The tube of a case at n particles per unit length, initialised.
std::unique_ptr<engine::Simulation<1>> tube(const apps::ryu_jones::Case& rj, int n) {
    engine::Scene<1> scene;
    scene.box = apps::tube_box_1d(rj.tube.half_length);
    scene.eos = engine::Adiabatic{rj.tube.gamma};
    scene.conductivity = engine::ConductivityConst{1.0};
    scene.mhd = engine::MhdConfig{};
    auto sim =
        std::make_unique<engine::Simulation<1>>(scene, apps::make_tube_1d(rj.tube, n, 1.2, true));
    sim->initialise();
    return sim;
}

double run_energy_error(const std::string& which, int n) {
    const auto rj = apps::ryu_jones::make_case(which);
    auto owned = tube(rj, n);
    auto& sim = *owned;
    const double e0 = sim.diagnostics()["total"];
    while (sim.time() < rj.t_end * (1 - 1e-12))
        sim.step(rj.t_end - sim.time());
    return std::fabs(sim.diagnostics()["total"] - e0) / e0;
}

TEST(RyuJones, RejectsUnknownCase) {
    EXPECT_THROW(apps::ryu_jones::make_case("3c"), std::invalid_argument);
}

// Plateau states of the evolved wave structure against the exact solutions
// tabulated by Ryu & Jones (1995, ApJ 442, 228) for their Figs. 1a and 2a,
// as transcribed (B in units where B^2/2 is the magnetic pressure) into
// SPLASH's exact_mhdshock (danieljprice/splash, src/exact_mhdshock.f90:
// "taken from the tables in Ryu & Jones (1995)"); SWIFT's Ryu & Jones 1A
// example (exact_solution.py) quotes the same 1a numbers. SPLASH draws some
// jumps as one step, so rho, P and v_x are carried unchanged across the
// rotational discontinuities, as they must be. Cross-check done for this
// test: across each discontinuity of the tables the jump conditions
// s[U] = [F(U)] of ideal MHD hold with one speed s for all seven conserved
// variables to <= 2e-3 of the flux jumps (the weak slow rarefaction of 1a,
// a smooth wave, excepted); the wave positions below are those speeds times t
// (SPLASH's hand-placed 1a positions of the contact and slow shock, 0.0505
// and 0.12, disagree with them).
//
// Tolerances, as for Brio-Wu: 3 % relative on rho, P, v_x, B_y, B_z; the
// transverse velocities change sign across the fan, so they get 3 % of
// their range over the tabulated states. Windows stay 0.006 (~5 h) inside
// rotational discontinuities, slow waves and the contact and 0.012 inside
// the fast shocks.
struct State {
    double rho, P, vx, vy, vz, By, Bz;
};
struct Region {
    const char* name;
    double x0, x1; // window at t_end
    State s;
};

void expect_plateaus(const std::string& which, int n, const std::vector<Region>& regions,
                     double vy_tol, double vz_tol) {
    using engine::Field;
    const auto rj = apps::ryu_jones::make_case(which);
    auto owned = tube(rj, n);
    auto& sim = *owned;
    while (sim.time() < rj.t_end * (1 - 1e-12))
        sim.step(rj.t_end - sim.time());
    std::printf("Ryu-Jones %s, n = %d: %zu particles, %zu steps\n", which.c_str(), n,
                sim.particles().size(), sim.steps());
    const auto& p = sim.particles();
    for (const auto& r : regions) {
        const struct {
            const char* q;
            Field f;
            int c;
            double expected, tol;
        } checks[] = {
            {"rho", Field::density, 0, r.s.rho, 0.03 * r.s.rho},
            {"P", Field::pressure, 0, r.s.P, 0.03 * r.s.P},
            {"v_x", Field::velocity, 0, r.s.vx, 0.03 * std::fabs(r.s.vx)},
            {"v_y", Field::velocity, 1, r.s.vy, vy_tol},
            {"v_z", Field::velocity, 2, r.s.vz, vz_tol},
            {"B_y", Field::B, 1, r.s.By, 0.03 * std::fabs(r.s.By)},
            {"B_z", Field::B, 2, r.s.Bz, std::max(0.03 * std::fabs(r.s.Bz), 1e-3)},
        };
        for (const auto& c : checks) {
            const auto m = apps::plateau_mean(p, c.f, c.c, r.x0, r.x1);
            ASSERT_GT(m.count, 8u) << r.name;
            std::printf("  %-26s %-4s on [%.4f, %.4f] (%3zu particles): %9.5f, RJ95 %9.5f "
                        "(%+.2f of tolerance)\n",
                        r.name, c.q, r.x0, r.x1, m.count, m.mean, c.expected,
                        (m.mean - c.expected) / c.tol);
            EXPECT_NEAR(m.mean, c.expected, c.tol) << which << ": " << r.name << ", " << c.q;
        }
    }
}

// Case 2a at t = 0.2: fast shock, rotational discontinuity, slow shock,
// contact, slow shock, rotational discontinuity, fast shock, at
// x = -0.1916, 0.0287, 0.0520, 0.1151, 0.1804, 0.2055, 0.4528. The two
// narrow regions next to the rotational discontinuities (~0.025 wide) are
// the hard part: at n = 800 the left one holds 12 particles inside its
// window and reads B_z 3.7 % low; n = 1620 (25 particles, 40 h across the
// region; a multiple of 27, so that 2a's right state, rho 1 against 1.08,
// holds a whole number of particles) resolves it.
TEST(RyuJones, Case2aPlateausMatchThePaperTables) {
    const std::vector<Region> regions = {
        {"behind left fast shock",
         -0.1796,
         0.0227,
         {1.4903, 1.6558, 0.60588, 0.11235, 0.55686, 1.4383, 0.79907}},
        {"behind left rotational",
         0.0347,
         0.0460,
         {1.4903, 1.6558, 0.60588, 0.22157, 0.30125, 1.5716, 0.48702}},
        {"behind left slow shock",
         0.0580,
         0.1091,
         {1.6343, 1.9317, 0.57538, 0.047602, 0.24734, 1.4126, 0.43772}},
        {"right of contact",
         0.1211,
         0.1744,
         {1.4735, 1.9317, 0.57538, 0.047601, 0.24734, 1.4126, 0.43772}},
        {"behind right slow shock",
         0.1864,
         0.1995,
         {1.3090, 1.5844, 0.53432, -0.18411, 0.17554, 1.6103, 0.49899}},
        {"behind right rotational",
         0.2115,
         0.4408,
         {1.3090, 1.5844, 0.53432, -0.094572, -0.047286, 1.5078, 0.75392}},
    };
    // Ranges over the tabulated states: v_y 0.22157 - (-0.18411), v_z 0.55686 - (-0.047286).
    expect_plateaus("2a", 1620, regions, 0.03 * 0.40568, 0.03 * 0.60415);
}

// Case 1a at t = 0.08: colliding flows (v_x = +-10) make two strong fast
// shocks at x = -0.3842 and 0.3680; inside them a weak slow rarefaction
// near x = -0.01, the contact at 0.0579 and a slow shock at 0.1125. The
// field has no z component, so v_z = B_z = 0 throughout.
TEST(RyuJones, Case1aPlateausMatchThePaperTables) {
    const std::vector<Region> regions = {
        {"behind left fast shock",
         -0.3722,
         -0.0220,
         {2.6797, 150.98, 0.72113, 0.23139, 0, 3.8389, 0}},
        {"behind slow rarefaction",
         0.0020,
         0.0519,
         {2.6713, 150.19, 0.72376, 0.35684, 0, 4.0380, 0}},
        {"right of contact", 0.0639, 0.1065, {3.8508, 150.19, 0.72376, 0.35684, 0, 4.0380, 0}},
        {"behind right slow shock",
         0.1185,
         0.3560,
         {3.7481, 143.57, 0.70505, -0.38804, 0, 5.4272, 0}},
    };
    // Range of v_y over the tabulated states: 0.35684 - (-0.38804).
    expect_plateaus("1a", 400, regions, 0.03 * 0.74488, 1e-3);
}

TEST(RyuJones, TubesConserveEnergy) {
    EXPECT_LT(run_energy_error("1b", 400), 1e-3);
    EXPECT_LT(run_energy_error("2b", 400), 1e-3);
    EXPECT_LT(run_energy_error("2a", 216), 1e-3);
}

} // namespace
