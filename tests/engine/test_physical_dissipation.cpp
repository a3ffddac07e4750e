// Explicit physical viscosity and Ohmic resistivity (physics/physical_dissipation.hpp,
// physics/effects/physical_dissipation.hpp) against linear theory, with every
// numerical dissipation off (alpha = beta = 0, alpha_B = 0, no conductivity):
//   - a shear wave v_y = A sin(kx) obeys dv_y/dt = nu d2v_y/dx2 and decays as
//     exp(-nu k^2 t) (no pressure: it does not compress);
//   - a field mode B_y = A sin(kx) with v = 0 obeys dB_y/dt = eta d2B_y/dx2 and
//     decays as exp(-eta k^2 t) (its magnetic pressure is O(A^2));
//   - a longitudinal mode v = A khat sin(k.x), along x and along the diagonal,
//     decays at (nu + zeta) k^2, which checks the bulk viscosity.
// Each decay rate is fitted to the amplitude of every step and must be within
// 2 % at two resolutions. A sheared lattice is not free to slide: its
// pressure pushes it back, and without viscosity the shear mode oscillates
// (at c_s = 0.3 with omega = 0.36, measured: period 17, not a decay). With
// viscosity the velocity then decays at about nu k^2 - omega^2 / (nu k^2), so
// the shear wave is run at c_s = 0.01 with nu = 0.01, where omega^2 / (nu k^2)^2
// is 1e-3 (omega scales with c_s). The dissipated energy reappears as heat, the
// diffusion timestep limits bind when nu or eta is large, and the runs stay
// stable there.
#include "support/lattice.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

namespace {

using engine::Field;
constexpr double k = 2.0 * std::numbers::pi; // one wavelength across the unit square
constexpr double amplitude = 1e-3;           // linear: the O(A^2) terms are 1e-6 of the rest
constexpr double cs = 0.3;                   // isothermal; the Courant and diffusion steps match
constexpr double shear_cs = 0.01;            // the lattice's restoring force 1e-3 of the viscous

engine::Scene<2> inviscid_scene(bool mhd, double sound_speed = cs) {
    engine::Scene<2> scene;
    scene.box = {{0, 0}, {1, 1}, {true, true}};
    scene.eos = engine::Isothermal{sound_speed};
    scene.viscosity = engine::ViscosityConst{0.0};
    scene.numerics.beta = 0.0;
    if (mhd) {
        engine::MhdConfig m;
        m.resistivity = engine::ResistivityConst{0.0};
        m.tensile_correction = false;
        scene.mhd = m; // cleaning on: the physical-dissipation walks are built with it
    }
    return scene;
}

// The least-squares slope of ln(amplitude) against t: the decay rate.
double fitted_rate(const std::vector<double>& t, const std::vector<double>& a) {
    double st = 0, sy = 0, stt = 0, sty = 0;
    const double n = static_cast<double>(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
        const double y = std::log(a[i]);
        st += t[i], sy += y, stt += t[i] * t[i], sty += t[i] * y;
    }
    return -(n * sty - st * sy) / (n * stt - st * st);
}

struct Decay {
    double rate = 0; // fitted
    std::size_t steps = 0;
    bool monotonic = true; // the amplitude fell at every step
};

// A sine mode f = amp e sin(k.x), k = 2 pi (mx, my) on the periodic unit
// square; e = (0, 1) with k along x is the transverse mode of the tests below.
struct Mode {
    Field f = Field::velocity;
    int mx = 1, my = 0;
    std::array<double, 2> e{0.0, 1.0};
    double amp = amplitude;
    double phase(const double* x, const double* y, std::size_t i) const {
        return k * (mx * x[i] + my * y[i]);
    }
    double k2() const { return k * k * (mx * mx + my * my); }
};

// An n^2 lattice at rest carrying `mode`; B is allocated, and v has three
// components, in MHD.
engine::Particles<2> sine_mode(int n, bool mhd, const Mode& mode, double hfact = 1.2) {
    auto p = testing_support::square_lattice(n, 1.0, hfact,
                                             mhd ? engine::FieldSet{Field::B} : engine::FieldSet{});
    if (mhd) p.set_velocity_components(3);
    const double *x = p.col(Field::position, 0), *y = p.col(Field::position, 1);
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int c = 0; c < 2; ++c)
            p.col(mode.f, c)[i] = mode.amp * mode.e[c] * std::sin(mode.phase(x, y, i));
    return p;
}

// The mode's amplitude: sum (e.f) sin(k.x) / sum sin^2(k.x), equal masses on
// a lattice that hardly moves.
double mode_amplitude(const engine::Particles<2>& p, const Mode& mode) {
    const double *x = p.col(Field::position, 0), *y = p.col(Field::position, 1);
    const double *f0 = p.col(mode.f, 0), *f1 = p.col(mode.f, 1);
    double num = 0, den = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double w = std::sin(mode.phase(x, y, i));
        num += (mode.e[0] * f0[i] + mode.e[1] * f1[i]) * w;
        den += w * w;
    }
    return num / den;
}

// Runs the lattice carrying `mode` to t_end and fits its decay rate.
Decay decay_of(engine::Scene<2> scene, int n, const Mode& mode, double t_end) {
    engine::Simulation<2> sim(
        scene, sine_mode(n, scene.mhd.has_value(), mode, scene.numerics.resolved_hfact()));
    sim.initialise();
    std::vector<double> t, a;
    Decay d;
    const auto record = [&] {
        const double now = mode_amplitude(sim.particles(), mode);
        if (!a.empty() && !(now < a.back())) d.monotonic = false;
        t.push_back(sim.time());
        a.push_back(now);
    };
    record();
    while (sim.time() < t_end - 1e-12) {
        sim.step(t_end - sim.time());
        record();
    }
    d.rate = fitted_rate(t, a);
    d.steps = sim.steps();
    return d;
}

// Each rate is fitted over 0.4 e-foldings, about 140 (n = 32) and 290 (n = 64) steps.
TEST(PhysicalDissipation, ShearWaveDecaysAtNuK2AtTwoResolutions) {
    const double nu = 1e-2, expected = nu * k * k;
    for (const int n : {32, 64}) {
        auto scene = inviscid_scene(false, shear_cs);
        scene.physical_viscosity = engine::ExplicitViscosity{nu, 0.0};
        const Decay d = decay_of(scene, n, Mode{}, 0.4 / expected);
        std::printf("shear wave n = %d: rate %.6f, nu k^2 %.6f, ratio %.5f, %zu steps\n", n, d.rate,
                    expected, d.rate / expected, d.steps);
        EXPECT_NEAR(d.rate / expected, 1.0, 0.02) << "n = " << n;
        EXPECT_TRUE(d.monotonic) << "n = " << n;
    }
}

TEST(PhysicalDissipation, FieldModeDecaysAtEtaK2AtTwoResolutions) {
    const double eta = 2e-3, expected = eta * k * k;
    for (const int n : {32, 64}) {
        auto scene = inviscid_scene(true);
        scene.ohmic_resistivity = engine::ExplicitResistivity{eta};
        const Decay d = decay_of(scene, n, Mode{.f = Field::B}, 0.4 / expected);
        std::printf("field mode n = %d: rate %.6f, eta k^2 %.6f, ratio %.5f, %zu steps\n", n,
                    d.rate, expected, d.rate / expected, d.steps);
        EXPECT_NEAR(d.rate / expected, 1.0, 0.02) << "n = " << n;
        EXPECT_TRUE(d.monotonic) << "n = " << n;
    }
}

// The rate at which the discrete operator itself damps a longitudinal mode
// v = A khat sin(k.x) on the uniform lattice, where every particle is alike
// (K_ab = 1/rho, F_bar = F/Omega), summed over the neighbours of particle 0:
//   lambda = -(m/rho) / Omega sum_b F(r_ab) / r_ab (1 - cos k.x_ab) [c_v + c_r (khat.rhat)^2].
double lattice_rate(const engine::Particles<2>& p, const Mode& mode,
                    const physics::PhysicalViscosity& term) {
    using Kernel = physics::CubicSpline;
    const double *x = p.col(Field::position, 0), *y = p.col(Field::position, 1);
    const double h = p.col(Field::smoothing_length)[0], rho = p.col(Field::density)[0];
    const double inv_omega = p.col(Field::inv_omega_rho2)[0] * rho * rho;
    const double kx = k * mode.mx, ky = k * mode.my, kk = std::hypot(kx, ky);
    double sum = 0;
    for (std::size_t b = 1; b < p.size(); ++b) {
        const double dx = x[0] - x[b] - std::round(x[0] - x[b]);
        const double dy = y[0] - y[b] - std::round(y[0] - y[b]);
        const double r = std::hypot(dx, dy);
        if (r >= Kernel::radius * h) continue;
        const double F = Kernel::norm<2>() * Kernel::dw(r / h) / (h * h * h);
        const double along = (kx * dx + ky * dy) / (kk * r);
        sum += F / r * (1.0 - std::cos(kx * dx + ky * dy)) * (term.c_v + term.c_r * along * along);
    }
    return -p.col(Field::mass)[0] / rho * inv_omega * sum;
}

// A longitudinal mode tests what the shear wave cannot: the bulk viscosity
// and the (v_ab.rhat) rhat part of the term. In 2D it obeys
// dv/dt = [(2 - 2/d) nu + zeta] grad div v, a decay at (nu + zeta) k^2; at
// nu = 0.004, zeta = 0.006 dropping zeta moves that by 60 %, and a c_r of
// d beta for (d+2) beta by 45 %. On a square lattice the (khat.rhat)^2 sum is
// not isotropic (its fourth moment has a cos 4 theta part), so a mode along x
// decays about 5 % fast and one along the diagonal 6 % slow, at any n for
// this hfact. Two checks, bounds set before the runs:
//   - the engine damps each mode at the rate its own discrete operator gives
//     on this lattice (lattice_rate) within 1 %: what is left out there, the
//     pressure's push (omega^2 / lambda^2 = 2e-3 at c_s = 0.003), the advection
//     (A = 1e-4) and the time stepping, is well below that;
//   - the mean over the two directions, where the cos 4 theta part cancels,
//     is (nu + zeta) k^2 within 2 %, the bound of the transverse tests.
TEST(PhysicalDissipation, LongitudinalModesDecayAtNuPlusZetaK2) {
    const double nu = 0.004, zeta = 0.006, r = 1.0 / std::numbers::sqrt2;
    const auto term = physics::PhysicalViscosity::of_dimension(nu, zeta, 2);
    const Mode along_x{.mx = 1, .my = 0, .e = {1.0, 0.0}, .amp = 1e-4};
    const Mode diagonal{.mx = 1, .my = 1, .e = {r, r}, .amp = 1e-4};
    for (const int n : {32, 64}) {
        auto scene = inviscid_scene(false, 0.003);
        scene.physical_viscosity = engine::ExplicitViscosity{nu, zeta};
        double mean = 0;
        for (const Mode& mode : {along_x, diagonal}) {
            const double continuum = (nu + zeta) * mode.k2();
            engine::Simulation<2> initial(scene, sine_mode(n, false, mode));
            initial.initialise();
            const double lattice = lattice_rate(initial.particles(), mode, term);
            const Decay d = decay_of(scene, n, mode, 0.4 / continuum);
            std::printf("longitudinal k = (%d, %d) n = %d: rate %.6f, lattice operator %.6f "
                        "(ratio %.5f), (nu + zeta) k^2 %.6f (ratio %.5f), %zu steps\n",
                        mode.mx, mode.my, n, d.rate, lattice, d.rate / lattice, continuum,
                        d.rate / continuum, d.steps);
            EXPECT_NEAR(d.rate / lattice, 1.0, 0.01)
                << "k = (" << mode.mx << ", " << mode.my << "), n = " << n;
            EXPECT_TRUE(d.monotonic) << "n = " << n;
            mean += 0.5 * d.rate / continuum;
        }
        std::printf("longitudinal n = %d: mean over the two directions / (nu + zeta) k^2 %.5f\n", n,
                    mean);
        EXPECT_NEAR(mean, 1.0, 0.02) << "n = " << n;
    }
}

// Without the terms, the same modes keep their amplitude: what decays above
// is the physical dissipation, not the scheme.
TEST(PhysicalDissipation, WithoutTheTermsTheModesDoNotDecay) {
    const double shear_rate = 1e-2 * k * k, field_rate = 2e-3 * k * k; // the tests above
    const Decay shear = decay_of(inviscid_scene(false, shear_cs), 32, Mode{}, 0.4 / shear_rate);
    const Decay field = decay_of(inviscid_scene(true), 32, Mode{.f = Field::B}, 0.4 / field_rate);
    std::printf("no terms: shear rate %.3g (nu k^2 %.3g), field rate %.3g (eta k^2 %.3g)\n",
                shear.rate, shear_rate, field.rate, field_rate);
    EXPECT_LT(std::abs(shear.rate), 0.01 * shear_rate);
    EXPECT_LT(std::abs(field.rate), 0.01 * field_rate);
}

// The smallest h over the particles.
double h_min(const engine::Particles<2>& p) {
    const double* h = p.col(Field::smoothing_length);
    double m = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i)
        m = std::min(m, h[i]);
    return m;
}

// With a large nu, zeta or eta the step is C h_min^2 / D (D = nu + zeta for the
// longitudinal mode in 2D, the fastest), far below the Courant step, and the
// mode still decays at every step: the limit keeps the explicit diffusion stable.
TEST(PhysicalDissipation, DiffusionTimestepLimitsBindWhenNuOrEtaIsLarge) {
    struct Case {
        const char* name;
        double nu, zeta, eta, diffusivity;
    };
    for (const Case c : {Case{"nu", 0.5, 0.0, 0.0, 0.5}, Case{"nu + zeta", 0.2, 0.3, 0.0, 0.5},
                         Case{"eta", 0.0, 0.0, 0.5, 0.5}}) {
        const bool mhd = c.eta > 0;
        auto scene = inviscid_scene(mhd);
        if (c.nu > 0 || c.zeta > 0)
            scene.physical_viscosity = engine::ExplicitViscosity{c.nu, c.zeta};
        if (mhd) scene.ohmic_resistivity = engine::ExplicitResistivity{c.eta};
        const Field f = mhd ? Field::B : Field::velocity;
        engine::Simulation<2> sim(scene, sine_mode(32, mhd, Mode{.f = f}));
        sim.initialise();
        const double courant = 0.3 * h_min(sim.particles()) / cs;
        double previous = amplitude;
        for (int s = 0; s < 40; ++s) {
            const double limit = 0.1 * std::pow(h_min(sim.particles()), 2) / c.diffusivity;
            ASSERT_NEAR(sim.next_dt() / limit, 1.0, 1e-12) << c.name << ", step " << s;
            ASSERT_LT(sim.next_dt(), 0.02 * courant) << c.name;
            sim.step(1.0);
            const auto& q = sim.particles();
            const double a = mode_amplitude(q, Mode{.f = f});
            ASSERT_LT(a, previous) << c.name << ", step " << s;
            ASSERT_GT(a, 0.0) << c.name << ", step " << s;
            previous = a;
        }
    }
}

// An adiabatic box where both terms work at once on a larger mode: the
// kinetic and magnetic energy they remove reappears as heat, to the
// integrator's second order (halving every timestep factor cuts the energy
// error about fourfold).
TEST(PhysicalDissipation, DissipatedEnergyReappearsAsHeat) {
    struct Result {
        double lost, error;
    };
    const auto run = [](double factor) {
        auto scene = inviscid_scene(true);
        scene.eos = engine::Adiabatic{5.0 / 3.0};
        scene.physical_viscosity = engine::ExplicitViscosity{5e-3, 2e-3};
        scene.ohmic_resistivity = engine::ExplicitResistivity{5e-3};
        scene.numerics.courant *= factor;
        scene.numerics.diffusion_factor *= factor;
        scene.numerics.force_factor *= factor;
        auto p = testing_support::square_lattice(32, 1.0, 1.2, {Field::B});
        p.set_velocity_components(3);
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double s = std::sin(k * p.col(Field::position, 0)[i]);
            p.col(Field::velocity, 1)[i] = 0.3 * s;
            p.col(Field::B, 1)[i] = 0.3 * s;
            p.col(Field::internal_energy)[i] = 0.3;
        }
        engine::Simulation<2> sim(scene, std::move(p));
        sim.initialise();
        const auto& d0 = sim.diagnostics();
        const double e0 = d0["total"], mech0 = d0["kinetic"] + d0["magnetic"];
        while (sim.time() < 2.0 - 1e-12)
            sim.step(2.0 - sim.time());
        const auto& d = sim.diagnostics();
        return Result{mech0 - (d["kinetic"] + d["magnetic"]), d["total"] - e0};
    };
    const Result coarse = run(1.0), fine = run(0.5);
    std::printf("energy: lost %.5g (coarse) %.5g (fine); total error %.3g, %.3g (ratio %.2f)\n",
                coarse.lost, fine.lost, coarse.error, fine.error, coarse.error / fine.error);
    EXPECT_GT(coarse.lost, 0.0);
    EXPECT_LT(std::abs(coarse.error), 1e-2 * coarse.lost);
    EXPECT_GT(std::abs(coarse.error / fine.error), 3.0);
}

} // namespace

namespace {

// Half the unit box a jittered 32^3 lattice, half an 8^3 one, equal masses:
// the density jumps about 60-fold and h 4-fold at x = 0 and 1/2, as across
// the shocks of Mach 10 turbulence. The fluid is cold (c_s = 1e-3) and at rest;
// B is uniform plus seeded noise on every particle, so every wavelength is in it.
std::unique_ptr<engine::Simulation<3>> density_jump(double eta, double diffusion_factor) {
    constexpr int fine = 32, coarse = 8;
    constexpr double b0 = 1e-3, noise_amp = 3e-4;
    const std::size_t n_fine = std::size_t(fine / 2) * fine * fine;
    const std::size_t n_coarse = std::size_t(coarse / 2) * coarse * coarse;
    engine::Particles<3> p(n_fine + n_coarse, engine::FieldSet{Field::position, Field::velocity,
                                                               Field::mass, Field::smoothing_length,
                                                               Field::internal_energy, Field::B});
    p.set_velocity_components(3);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::size_t i = 0;
    const auto place = [&](int n, double x0) {
        const double dx = 1.0 / n;
        for (int a = 0; a < n / 2; ++a)
            for (int b = 0; b < n; ++b)
                for (int c = 0; c < n; ++c, ++i) {
                    const double at[3] = {x0 + (a + 0.5) * dx, (b + 0.5) * dx, (c + 0.5) * dx};
                    for (int d = 0; d < 3; ++d)
                        p.col(Field::position, d)[i] = at[d] + 0.2 * dx * u(rng);
                    p.col(Field::mass)[i] = 1.0 / (double(fine) * fine * fine);
                    p.col(Field::smoothing_length)[i] = 1.2 * dx;
                    p.col(Field::internal_energy)[i] = 1.0;
                    for (int c2 = 0; c2 < 3; ++c2)
                        p.col(Field::B, c2)[i] = (c2 == 2 ? b0 : 0.0) + noise_amp * u(rng);
                }
    };
    place(fine, 0.0);
    place(coarse, 0.5);
    engine::Scene<3> scene;
    scene.box = testing_support::unit_box();
    scene.eos = engine::Isothermal{1e-3};
    scene.viscosity = engine::ViscosityConst{0.0};
    scene.numerics.beta = 0.0;
    scene.numerics.diffusion_factor = diffusion_factor;
    engine::MhdConfig m;
    m.resistivity = engine::ResistivityConst{0.0};
    m.tensile_correction = false;
    scene.mhd = m;
    scene.ohmic_resistivity = engine::ExplicitResistivity{eta};
    auto sim = std::make_unique<engine::Simulation<3>>(scene, std::move(p));
    sim->initialise();
    return sim;
}

// The rate the force walk leaves in ohmic_rate is the operator's diagonal,
//   lambda_a = eta rho_a sum_b m_b |F_a/(Omega_a rho_a^2) + F_b/(Omega_b rho_b^2)| / r,
// summed here over every particle of the box (minimum image) with the M4
// kernel written out, for every 41st particle on both sides of the jump.
TEST(PhysicalDissipation, OhmicRateIsTheOperatorsDiagonal) {
    const double eta = 0.7;
    auto sim = density_jump(eta, 0.1);
    const auto& p = sim->particles();
    const double *h = p.col(Field::smoothing_length), *rho = p.col(Field::density),
                 *omega = p.col(Field::omega), *m = p.col(Field::mass);
    const auto dW_dr = [](double r, double hh) { // M4 in 3D, support 2h
        const double q = r / hh;
        const double w = q < 1 ? -3 * q + 2.25 * q * q : (q < 2 ? -0.75 * (2 - q) * (2 - q) : 0);
        return w / (std::numbers::pi * std::pow(hh, 4));
    };
    std::size_t fine = 0, coarse = 0;
    for (std::size_t a = 0; a < p.size(); a += 41) {
        double sum = 0;
        for (std::size_t b = 0; b < p.size(); ++b) {
            double r2 = 0;
            for (int d = 0; d < 3; ++d) {
                double dx = p.col(Field::position, d)[a] - p.col(Field::position, d)[b];
                dx -= std::round(dx);
                r2 += dx * dx;
            }
            const double r = std::sqrt(r2);
            if (b == a || r >= 2 * std::max(h[a], h[b])) continue;
            sum += m[b] *
                   std::fabs(dW_dr(r, h[a]) / (omega[a] * rho[a] * rho[a]) +
                             dW_dr(r, h[b]) / (omega[b] * rho[b] * rho[b])) /
                   r;
        }
        const double want = eta * rho[a] * sum;
        ASSERT_NEAR(p.col(Field::ohmic_rate)[a], want, 1e-9 * want) << "particle " << a;
        (p.col(Field::position, 0)[a] < 0.5 ? fine : coarse) += 1;
    }
    EXPECT_GT(fine, 100u);
    EXPECT_GT(coarse, 5u);
}

// The Ohmic term only dissipates, so E_mag must fall at every step. With the
// h^2 rule five times too loose (diffusion_factor 0.5: alone it grows the
// field a thousandfold in five steps, measured) the relaxation limit
// dt < 0.6 / lambda_a must set the step and keep it falling; at the default
// 0.1 it binds too, by a few per cent, where the jump makes the fine side's
// operator stiffer than h^2 / eta says.
TEST(PhysicalDissipation, RelaxationLimitHoldsTheFieldAcrossADensityJump) {
    for (const double factor : {0.1, 0.5}) {
        auto sim = density_jump(1.0, factor);
        const auto& p = sim->particles();
        const double* rho = p.col(Field::density);
        const auto [lo, hi] = std::minmax_element(rho, rho + p.size());
        ASSERT_GT(*hi / *lo, 30.0);
        const double* h = p.col(Field::smoothing_length);
        const double h_rule = factor * std::pow(*std::min_element(h, h + p.size()), 2);
        EXPECT_LT(sim->next_dt(), 0.97 * h_rule) << "diffusion_factor " << factor;
        double previous = sim->diagnostics()["magnetic"];
        const double start = previous;
        for (int s = 0; s < 60; ++s) {
            sim->step(1.0);
            const double e = sim->diagnostics()["magnetic"];
            ASSERT_LT(e, previous) << "diffusion_factor " << factor << ", step " << s;
            previous = e;
        }
        std::printf("diffusion_factor %.1f: dt / (h^2 rule) %.3f, E_mag after 60 steps %.4f of "
                    "the start\n",
                    factor, sim->next_dt() / h_rule, previous / start);
    }
}

} // namespace
