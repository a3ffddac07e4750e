// The Sod shock tube against the exact Riemann solution (docs/references.md).
#include "apps/sod/sod.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace {

struct SodRun {
    apps::sod::SodErrors errors;
    double energy0 = 0, energy1 = 0;
    std::size_t steps = 0;
};

// Kernel and hfact; the default is the engine's (cubic spline, 1.2).
struct Smoothing {
    physics::AnyKernel kernel = physics::CubicSpline{};
    double hfact = 1.2;
};

SodRun run_sod(int n, double gamma = 1.4, Smoothing sm = {}) {
    apps::sod::SodConfig cfg;
    cfg.n = n;
    cfg.gamma = gamma;
    engine::Scene<1> scene;
    scene.box = apps::sod::tube_box<1>(cfg);
    scene.eos = engine::Adiabatic{gamma};
    scene.viscosity = engine::ViscosityConst{1.0};
    scene.conductivity = engine::ConductivityConst{1.0};
    scene.numerics.kernel = sm.kernel;
    scene.numerics.hfact = sm.hfact;
    engine::Simulation<1> sim(scene, apps::sod::make_tube_1d(cfg, sm.hfact));
    sim.initialise();
    SodRun r;
    r.energy0 = sim.diagnostics()["total"];
    while (sim.time() < 0.2 - 1e-12)
        sim.step(0.2 - sim.time());
    r.energy1 = sim.diagnostics()["total"];
    r.errors = apps::sod::l1_errors<1>(sim, cfg);
    r.steps = sim.steps();
    return r;
}

// Limits. The tube is resolved with equal-mass particles, so L1 errors come
// from the discontinuities, each smeared over ~4h: with h ~ 5.6e-3 behind the
// shock at n = 800 and jumps of 0.14 (shock) and 0.16 (contact) in density,
// a first-order scheme gives mean |rho - rho_exact| of a few 1e-3; Price
// (2008, JCP 227, 10040) and Price (2012, JCP 231, 759) show 1D Sod profiles
// with alpha = 1, conductivity and ~450 particles at this level. We allow
// rho, P < 5e-3, v_x < 8e-3, u < 1.3e-2 at 400 particles in the left half
// (measured 3.6e-3, 3.6e-3, 6.1e-3, 1.0e-2), and require convergence at a
// rate of at least 0.5 (discontinuities cap SPH at first order; the contact
// converges at ~0.6 in density).
TEST(Sod, L1ErrorsBelowLimitsAndConverging) {
    const SodRun coarse = run_sod(800); // 400 particles in the left half
    const SodRun fine = run_sod(1600);  // 800 particles in the left half
    EXPECT_LT(coarse.errors.rho, 5e-3);
    EXPECT_LT(coarse.errors.P, 5e-3);
    EXPECT_LT(coarse.errors.vx, 8e-3);
    EXPECT_LT(coarse.errors.u, 1.3e-2);
    const auto order = [](double a, double b) { return std::log2(a / b); };
    EXPECT_GT(order(coarse.errors.rho, fine.errors.rho), 0.5);
    EXPECT_GT(order(coarse.errors.P, fine.errors.P), 0.5);
    EXPECT_GT(order(coarse.errors.vx, fine.errors.vx), 0.5);
    EXPECT_GT(order(coarse.errors.u, fine.errors.u), 0.5);
    std::printf("Sod L1 orders 400->800: rho %.2f  vx %.2f  P %.2f  u %.2f\n",
                order(coarse.errors.rho, fine.errors.rho), order(coarse.errors.vx, fine.errors.vx),
                order(coarse.errors.P, fine.errors.P), order(coarse.errors.u, fine.errors.u));
}

TEST(Sod, TotalEnergyConservedWithViscosityAndConductivity) {
    const SodRun r = run_sod(800);
    EXPECT_GT(r.steps, 100u);
    EXPECT_NEAR(r.energy1, r.energy0, 1e-3 * r.energy0);
}

TEST(Sod, GammaFiveThirdsAlsoMatchesTheExactSolution) {
    const SodRun r = run_sod(800, 5.0 / 3.0);
    EXPECT_LT(r.errors.rho, 5e-3);
    EXPECT_LT(r.errors.vx, 8e-3);
}

// The 3D lattice tube of apps/sod (16 x 16 left-state cells across, 8 x 8
// right-state cells, planar symmetry) against the exact solution.
//
// Why not the default cubic spline at hfact = 1.2: the lattice keeps its
// transverse spacing (dx on the left) while the flow stretches it along x, by
// rho_L / rho*_L = 2.35 at the rarefaction tail, and h = hfact (m/rho)^(1/3)
// follows the volume, not the x spacing: h/dx_x falls from 1.2 to 0.68. On
// such a lattice the SPH x-gradient normalisation
//   kappa = -(1/(Omega rho)) sum_b m x_ab dW_ab/dx   (1 in the continuum)
// is 0.45 (stretch 2.35) and 0.78 (stretch 1.96) for the cubic at 1.2 (also
// ~0.8 for Wendland C4 at 1.5 and the quintic at 1.0), but stays 1 on the
// compressed right side, so the contact holds a pressure jump: at hfact = 1.2
// and n = 64 or 128 the left star reads P = 0.39, u = 0.85, rho = 0.51 and the
// right one P = 0.277 (exact 0.30313, 0.92745, 0.42632): a 30 % error that
// does not converge with n. The engine's accelerations on this lattice agree
// with a direct evaluation of docs/design.md section 4 to six digits, so this is the
// particle arrangement, not the force code. kappa is within 3 % of 1 on every
// lattice the exact solution produces (stretch 1 ... 2.35, compression 2) for
// Wendland C2 at hfact >= 1.7 (0.970 at 2.35), a kernel without the pairing
// instability at any neighbour number (Dehnen & Aly 2012, MNRAS 425, 1068),
// so this test uses Wendland C2 at 1.7 (~165 neighbours), at n = 64
// (18432 particles).
//
// Limits. L1 errors (particle-wise, x in [-0.5, 0.5], t = 0.2): at most 1.5
// times those of a 1D tube with the same n, kernel and hfact (the same
// smoothing per lattice spacing, plus lattice noise behind the shock and the
// spacing jump of the two lattices at the contact), and below the 1D n = 800
// limits scaled to n = 64 at first order (rho, P < 6.3e-2, v_x < 0.1). These
// two turned out loose (3D measured 0.35-0.45 of 1D at the same n): with
// equal masses the 3D spacing grows as rho^(-1/3), the 1D one as rho^(-1), so
// the right state, where the shock and contact that dominate L1 sit, is
// resolved by spacing 2/n in 3D but 8/n in 1D. Hence also: at most 1.5 times
// the 1D errors at 4n, whose right-state spacing is the 3D one (set before
// running the 1D at 4n). Star state (exact solution, docs/references.md,
// gamma = 1.4: p* = 0.30313, u* = 0.92745, rho*_L = 0.42632,
// rho*_R = 0.26557) to 3 %, measured from x = -0.014 (tail) to 0.185
// (contact) and from 0.185 to 0.350 (shock) less 1.25 h at the tail and
// contact and 2 h at the shock (h ~ 0.035 left, 0.041 right).
std::unique_ptr<engine::Simulation<3>> run_sod_3d(const apps::sod::SodConfig& cfg, Smoothing sm) {
    engine::Scene<3> scene;
    scene.box = apps::sod::tube_box<3>(cfg);
    scene.eos = engine::Adiabatic{cfg.gamma};
    scene.viscosity = engine::ViscosityConst{1.0};
    scene.conductivity = engine::ConductivityConst{1.0};
    scene.numerics.kernel = sm.kernel;
    scene.numerics.hfact = sm.hfact;
    auto sim =
        std::make_unique<engine::Simulation<3>>(scene, apps::sod::make_tube_3d(cfg, sm.hfact));
    sim->initialise();
    while (sim->time() < 0.2 - 1e-12)
        sim->step(0.2 - sim->time());
    return sim;
}

void expect_sod_3d(int n, Smoothing sm, double h_left, double h_right) {
    using engine::Field;
    apps::sod::SodConfig cfg;
    cfg.n = n;
    const auto sim = run_sod_3d(cfg, sm);
    const auto e3 = apps::sod::l1_errors<3>(*sim, cfg);
    const auto e1 = run_sod(cfg.n, cfg.gamma, sm).errors;
    const auto e4 = run_sod(4 * cfg.n, cfg.gamma, sm).errors;
    std::printf("Sod 3D n = %d (%zu particles, %zu steps): L1 rho %.3e vx %.3e P %.3e; 1D at the "
                "same n: rho %.3e vx %.3e P %.3e; 1D at 4n: rho %.3e vx %.3e P %.3e\n",
                cfg.n, sim->particles().size(), sim->steps(), e3.rho, e3.vx, e3.P, e1.rho, e1.vx,
                e1.P, e4.rho, e4.vx, e4.P);
    const double scale = 800.0 / n; // first-order growth from the n = 800 limits
    EXPECT_GT(e3.particles, 5000u);
    EXPECT_LT(e3.rho, 1.5 * e1.rho);
    EXPECT_LT(e3.P, 1.5 * e1.P);
    EXPECT_LT(e3.vx, 1.5 * e1.vx);
    EXPECT_LT(e3.rho, 1.5 * e4.rho);
    EXPECT_LT(e3.P, 1.5 * e4.P);
    EXPECT_LT(e3.vx, 1.5 * e4.vx);
    EXPECT_LT(e3.rho, 5e-3 * scale);
    EXPECT_LT(e3.P, 5e-3 * scale);
    EXPECT_LT(e3.vx, 8e-3 * scale);

    // Star-region plateaus from the particle fields.
    const auto& p = sim->particles();
    const auto mean = [&](Field f, double x0, double x1) {
        double s = 0;
        std::size_t count = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double x = p.col(Field::position, 0)[i];
            if (x >= x0 && x <= x1) s += p.col(f, 0)[i], ++count;
        }
        EXPECT_GT(count, 100u);
        return s / static_cast<double>(count);
    };
    const double tail = -0.014, contact = 0.185, shock = 0.350;
    const double l0 = tail + 1.25 * h_left, l1 = contact - 1.25 * h_left;
    const double r0 = contact + 1.25 * h_right, r1 = shock - 2 * h_right;
    const struct {
        const char* name;
        Field f;
        double x0, x1, expected;
    } checks[] = {
        {"p* (left of contact)", Field::pressure, l0, l1, 0.30313},
        {"p* (right of contact)", Field::pressure, r0, r1, 0.30313},
        {"u* (left of contact)", Field::velocity, l0, l1, 0.92745},
        {"u* (right of contact)", Field::velocity, r0, r1, 0.92745},
        {"rho*_L", Field::density, l0, l1, 0.42632},
        {"rho*_R", Field::density, r0, r1, 0.26557},
    };
    for (const auto& c : checks) {
        const double m = mean(c.f, c.x0, c.x1);
        std::printf("  %-22s on [%.3f, %.3f]: %.5f, exact %.5f (%+.2f %%)\n", c.name, c.x0, c.x1, m,
                    c.expected, 100 * (m / c.expected - 1));
        EXPECT_NEAR(m, c.expected, 0.03 * c.expected) << c.name;
    }
}

TEST(Sod, ThreeDimensionalTubeMatchesTheExactSolution) {
    expect_sod_3d(64, {physics::WendlandC2{}, 1.7}, 0.035, 0.041);
}

// The same checks with the engine's default cubic spline at hfact = 1.2, at
// n = 128 so that h (0.012 left, 0.015 right) matches the windows' margins.
// Disabled: it fails by ~30 % in the star state for the lattice reason above
// (run with --gtest_also_run_disabled_tests to see it; ~30 s).
TEST(Sod, DISABLED_ThreeDimensionalTubeWithDefaultCubicAtHfact12) {
    expect_sod_3d(128, {}, 0.012, 0.015);
}

TEST(Sod, SetupMatchesTheLeftAndRightStates) {
    apps::sod::SodConfig cfg;
    cfg.n = 800;
    const auto p = apps::sod::make_tube_1d(cfg, 1.2);
    EXPECT_EQ(p.size(), 400u + 100u + 400u);
    // Equal masses: spacing 1/800 on the left, 8/800 on the right.
    EXPECT_DOUBLE_EQ(p.col(engine::Field::mass)[0], 1.0 / 800);
    const auto p3 = apps::sod::make_tube_3d(cfg, 1.2);
    EXPECT_EQ(p3.size(), 800u * 256u + 400u * 64u);
}

TEST(Sod, RejectsImpossibleSetups) {
    apps::sod::SodConfig cfg;
    cfg.n = 40; // only 5 particles in the right state
    EXPECT_THROW(apps::sod::make_tube_1d(cfg, 1.2), std::invalid_argument);
    cfg.n = 800;
    cfg.gamma = 1.0;
    EXPECT_THROW(apps::sod::make_tube_1d(cfg, 1.2), std::invalid_argument);
}

} // namespace
