// SPMHD derivatives on a periodic 3D lattice against analytic fields, with
// the tolerances of docs/references.md ("Derivative checks"), the scale freedom of
// the Tricco & Price switch, and the energy budget of the resistive and
// cleaning terms. Fields vary along x only, on a thin periodic slab with 128
// particles per wavelength (see test_derivatives.cpp for why).
#include "physics/mhd.hpp"
#include "support/lattice.hpp"
#include "support/reference_sums.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>

#include <cmath>
#include <functional>
#include <numbers>

namespace {

using engine::Field;
constexpr double k = 2.0 * std::numbers::pi;
constexpr int n = 128, cross = 8;

struct Fields {
    std::function<std::array<double, 3>(double)> v = [](double) { return std::array<double, 3>{}; };
    std::function<std::array<double, 3>(double)> B;
};

engine::MhdConfig ideal() {
    engine::MhdConfig m;
    m.resistivity = engine::ResistivityConst{0.0};
    m.cleaning = false;
    m.tensile_correction = false;
    return m;
}

std::unique_ptr<engine::Simulation<3>> lattice_mhd(const Fields& f, engine::MhdConfig mhd,
                                                   double alpha = 0.0) {
    auto p = testing_support::cubic_lattice(n, 1.0, 1.2, {Field::B}, cross, cross);
    p.set_velocity_components(3);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.col(Field::position, 0)[i];
        const auto v = f.v(x), B = f.B(x);
        for (int c = 0; c < 3; ++c) {
            p.col(Field::velocity, c)[i] = v[c];
            p.col(Field::B, c)[i] = B[c];
        }
        p.col(Field::internal_energy)[i] = 1.5; // P = 1 for gamma 5/3, rho 1
    }
    engine::Scene<3> scene;
    scene.box = testing_support::slab_box(n, cross, cross);
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.viscosity = engine::ViscosityConst{alpha};
    scene.numerics.beta = 0.0;
    scene.mhd = mhd;
    auto sim = std::make_unique<engine::Simulation<3>>(scene, std::move(p));
    sim->initialise();
    return sim;
}

double max_error(const engine::Simulation<3>& sim, Field f, int c,
                 const std::function<double(double)>& exact, double scale) {
    const auto& p = sim.particles();
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        e = std::max(e, std::fabs(p.col(f, c)[i] - exact(p.col(Field::position, 0)[i])));
    return e / scale;
}

constexpr double d = 0.1; // perturbation amplitude

TEST(MhdDerivatives, DivergenceCurlAndGradientOfB) {
    // B = d (sin kx, sin kx, cos kx): div B = d k cos kx, curl B = d k (0, sin kx, cos kx),
    // |grad B| = d k sqrt(2 cos^2 kx + sin^2 kx).
    Fields f;
    f.B = [](double x) {
        return std::array<double, 3>{d * std::sin(k * x), d * std::sin(k * x), d * std::cos(k * x)};
    };
    auto cfg = ideal();
    cfg.resistivity = engine::ResistivityTP13{0.0, 0.0}; // |grad B| computed, alpha_B = 0
    const auto sim = lattice_mhd(f, cfg);
    const double s = d * k;
    // div B from the force walk, |grad B| from the gradient walk.
    EXPECT_LT(max_error(
                  *sim, Field::div_B, 0, [&](double x) { return s * std::cos(k * x); }, s),
              1e-3);
    EXPECT_LT(max_error(
                  *sim, Field::grad_B_norm, 0,
                  [&](double x) {
                      const double c = std::cos(k * x), sn = std::sin(k * x);
                      return s * std::sqrt(2 * c * c + sn * sn);
                  },
                  s),
              1e-3);
    // The symmetric divergence (a reference sum) agrees with the difference one
    // on uniform density.
    const auto& p = sim->particles();
    double sym_err = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.col(Field::position, 0)[i];
        const auto g = testing_support::reference_div_b<3, physics::CubicSpline>(*sim, i);
        sym_err = std::max(sym_err, std::fabs(g.symmetric - s * std::cos(k * x)));
    }
    EXPECT_LT(sym_err / s, 2e-3);
    // curl B through the engine's one use of it, the PM05 source max(|div B|, |curl B|):
    // |curl B| = d k everywhere, never below |div B| = d k |cos kx|.
    auto pm05 = ideal();
    pm05.resistivity = engine::ResistivityPM05{};
    const auto with_pm05 = lattice_mhd(f, pm05);
    EXPECT_LT(max_error(
                  *with_pm05, Field::pm05_source, 0, [&](double) { return s; }, s),
              1e-3);
}

TEST(MhdDerivatives, InductionEquation) {
    // v = (0, v0 sin kx, 0), B = (B0, 0, 0): dB/dt = B0 v0 k cos kx yhat, and
    // d(B/rho)/dt = dB/dt / rho with rho = 1, div v = 0.
    const double v0 = 0.05, B0 = 1.0;
    Fields f;
    f.v = [&](double x) { return std::array<double, 3>{0, v0 * std::sin(k * x), 0}; };
    f.B = [&](double) { return std::array<double, 3>{B0, 0, 0}; };
    const auto sim = lattice_mhd(f, ideal());
    const double s = B0 * v0 * k;
    const double rho = sim->particles().col(Field::density)[0];
    EXPECT_LT(
        max_error(
            *sim, Field::dBrho_dt, 1, [&](double x) { return s * std::cos(k * x) / rho; }, s / rho),
        2e-3);
    EXPECT_LT(max_error(
                  *sim, Field::dBrho_dt, 0, [](double) { return 0.0; }, s),
              2e-3);
    EXPECT_LT(max_error(
                  *sim, Field::dBrho_dt, 2, [](double) { return 0.0; }, s),
              2e-3);
}

TEST(MhdDerivatives, LorentzForce) {
    // B = (B0, d sin kx, 0) on uniform rho, P: (J x B) = -d^2 k sin kx cos kx xhat + B0 d k cos kx
    // yhat.
    const double B0 = 1.0;
    Fields f;
    f.B = [&](double x) { return std::array<double, 3>{B0, d * std::sin(k * x), 0}; };
    for (bool tensile : {false, true}) {
        auto cfg = ideal();
        cfg.tensile_correction = tensile; // div B = 0 here, so the correction must not matter
        const auto sim = lattice_mhd(f, cfg);
        const double rho = sim->particles().col(Field::density)[0];
        const double s = B0 * d * k / rho;
        EXPECT_LT(max_error(
                      *sim, Field::acceleration, 1,
                      [&](double x) { return B0 * d * k * std::cos(k * x) / rho; }, s),
                  1e-3);
        EXPECT_LT(
            max_error(
                *sim, Field::acceleration, 0,
                [&](double x) { return -d * d * k * std::sin(k * x) * std::cos(k * x) / rho; }, s),
            1e-3);
    }
}

TEST(Tp13Switch, ScaleFreeAndSafeAtZeroField) {
    Fields f;
    f.B = [](double x) {
        return std::array<double, 3>{1.0, 0.3 * std::sin(k * x), 0.2 * std::cos(2 * k * x)};
    };
    engine::MhdConfig cfg = ideal();
    cfg.resistivity = engine::ResistivityTP13{0.0, 1.0};
    const auto strong = lattice_mhd(f, cfg);
    Fields weak = f;
    weak.B = [&](double x) {
        auto B = f.B(x);
        for (auto& c : B)
            c *= 1e-8;
        return B;
    };
    const auto faint = lattice_mhd(weak, cfg);
    const auto& a = strong->particles();
    const auto& b = faint->particles();
    double amax = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        amax = std::max(amax, a.col(Field::alpha_B)[i]);
        EXPECT_NEAR(b.col(Field::alpha_B)[i], a.col(Field::alpha_B)[i],
                    1e-12 * a.col(Field::alpha_B)[i] + 1e-300);
    }
    EXPECT_GT(amax, 1e-3); // the field has gradients: the switch is on somewhere
    // |B| = 0 gives alpha_min, not NaN; the clip holds.
    EXPECT_EQ(physics::tp13_alpha_b(0.01, 0.0, 0.0, 0.05, 1.0), 0.05);
    EXPECT_EQ(physics::tp13_alpha_b(0.01, 5.0, 0.0, 0.05, 1.0), 0.05);
    EXPECT_EQ(physics::tp13_alpha_b(1.0, 5.0, 1.0, 0.0, 1.0), 1.0);
    EXPECT_DOUBLE_EQ(physics::tp13_alpha_b(0.1, 2.0, 1.0, 0.0, 1.0), 0.2);
}

// Difference of two evaluations that differ only in one term: the
// resistive (or cleaning) contribution to du/dt and d(B/rho)/dt.
struct Budget {
    double sum = 0, scale = 0;
};

TEST(MhdEnergy, ResistiveTermsConserveEnergy) {
    // Sheared, moving field: v != 0 so that v_sig^B = |v_ab x rhat| is non-zero.
    Fields f;
    f.v = [](double x) {
        return std::array<double, 3>{0.02 * std::sin(k * x), 0.3 * std::sin(k * x),
                                     0.1 * std::cos(k * x)};
    };
    f.B = [](double x) {
        return std::array<double, 3>{1.0, 0.5 * std::sin(k * x), 0.4 * std::cos(2 * k * x)};
    };
    for (auto signal :
         {physics::ResistiveSignal::cross_velocity, physics::ResistiveSignal::fast_speed}) {
        auto off = ideal();
        auto on = ideal();
        off.signal = on.signal = signal;
        on.resistivity = engine::ResistivityConst{1.0};
        const auto a = lattice_mhd(f, off);
        const auto b = lattice_mhd(f, on);
        const auto& pa = a->particles();
        const auto& pb = b->particles();
        Budget e;
        for (std::size_t i = 0; i < pa.size(); ++i) {
            const double m = pa.col(Field::mass)[i];
            double bdot = 0;
            for (int c = 0; c < 3; ++c)
                bdot += pa.col(Field::B, c)[i] *
                        (pb.col(Field::dBrho_dt, c)[i] - pa.col(Field::dBrho_dt, c)[i]);
            const double du = pb.col(Field::dudt)[i] - pa.col(Field::dudt)[i];
            e.sum += m * (du + bdot);
            e.scale += m * std::fabs(bdot);
        }
        EXPECT_GT(e.scale, 0.0);
        EXPECT_LT(std::fabs(e.sum), 1e-3 * e.scale);
    }
}

TEST(MhdEnergy, HyperbolicCleaningConservesEnergy) {
    // With uniform c_h (uniform rho, P and |B|), v = 0 and no damping, the psi
    // term of the induction equation and the -c_h div B source of psi exchange
    // energy exactly (conjugate operators, Tricco & Price 2012):
    //   sum m [B . d(B/rho)/dt + (psi/c_h)/rho d(psi/c_h)/dt] = 0.
    const double b0 = 0.2;
    auto p = testing_support::cubic_lattice(n, 1.0, 1.2, {Field::B, Field::psi_ch}, cross, cross);
    p.set_velocity_components(3);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.col(Field::position, 0)[i];
        p.col(Field::B, 0)[i] = b0 * std::sin(k * x); // div B != 0, |B| uniform
        p.col(Field::B, 1)[i] = b0 * std::cos(k * x);
        p.col(Field::psi_ch)[i] = 0.05 * std::cos(k * x + 0.3);
        p.col(Field::internal_energy)[i] = 1.5;
    }
    engine::Scene<3> scene;
    scene.box = testing_support::slab_box(n, cross, cross);
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.viscosity = engine::ViscosityConst{0.0};
    scene.numerics.beta = 0.0;
    auto cfg = ideal();
    cfg.cleaning = true;
    cfg.sigma = 0.0;
    scene.mhd = cfg;
    engine::Simulation<3> sim(scene, std::move(p));
    sim.initialise();
    const auto& q = sim.particles();
    Budget e;
    for (std::size_t i = 0; i < q.size(); ++i) {
        const double m = q.col(Field::mass)[i], rho = q.col(Field::density)[i];
        double bdot = 0;
        for (int c = 0; c < 3; ++c)
            bdot += q.col(Field::B, c)[i] * q.col(Field::dBrho_dt, c)[i];
        const double psidot = q.col(Field::psi_ch_pred)[i] / rho * q.col(Field::dpsi_dt)[i];
        e.sum += m * (bdot + psidot);
        e.scale += m * std::fabs(bdot);
    }
    EXPECT_GT(e.scale, 0.0);
    EXPECT_LT(std::fabs(e.sum), 1e-3 * e.scale);
}

TEST(MhdSimulation, BitwiseIdenticalForAnyThreadCountAndSchedule) {
    Fields f;
    f.v = [](double x) {
        return std::array<double, 3>{0.3 * std::sin(k * x), 0.5 * std::cos(k * x), 0.2};
    };
    f.B = [](double x) {
        return std::array<double, 3>{0.3 + 0.1 * std::sin(k * x), 0.5 * std::sin(k * x),
                                     0.4 * std::cos(k * x)};
    };
    engine::MhdConfig cfg; // tp13, cleaning, tensile correction: every MHD stage on
    auto run = [&](int threads, engine::Schedule schedule) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                  static_cast<std::size_t>(threads));
        auto sim = lattice_mhd(f, cfg, 1.0);
        sim->set_schedule(schedule);
        for (int s = 0; s < 8; ++s)
            sim->step(1.0);
        return sim;
    };
    const auto ref = run(1, engine::Schedule::barrier);
    for (int threads : {2, 4})
        for (auto schedule : {engine::Schedule::graph, engine::Schedule::barrier}) {
            const auto sim = run(threads, schedule);
            const auto& a = sim->particles();
            const auto& b = ref->particles();
            ASSERT_EQ(a.ids(), b.ids());
            for (Field fld : {Field::position, Field::velocity, Field::B_over_rho, Field::psi_ch,
                              Field::alpha_B, Field::internal_energy, Field::div_B})
                for (int c = 0; c < a.components(fld); ++c)
                    ASSERT_EQ(0,
                              std::memcmp(a.col(fld, c), b.col(fld, c), a.size() * sizeof(double)))
                        << engine::field_name(fld) << " differs at " << threads << " threads";
        }
    std::vector<std::string> stages;
    for (const auto& s : ref->graph().stages())
        stages.push_back(s.name);
    EXPECT_EQ(stages, (std::vector<std::string>{"density", "interactions", "gradients", "switches",
                                                "forces", "integrate", "diagnostics"}));
}

} // namespace

namespace {

// The cleaning damping defaults by dimension (Tricco & Price 2012: sigma
// 0.2-0.3 in 2D, 0.8-1.2 in 3D). With v = 0 and a uniform field only the
// damping acts: d(psi/c_h)/dt = -sigma c_h (psi/c_h) / h, so the measured
// decay rate over c_h / h is sigma. Before the default by dimension it was 1
// in 2D too.
double measured_sigma_2d() {
    const int side = 24;
    engine::Particles<2> p(side * side,
                           {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                            Field::internal_energy, Field::B, Field::psi_ch});
    for (int a = 0; a < side; ++a)
        for (int b = 0; b < side; ++b) {
            const std::size_t i = static_cast<std::size_t>(a * side + b);
            p.col(Field::position, 0)[i] = (a + 0.5) / side;
            p.col(Field::position, 1)[i] = (b + 0.5) / side;
            p.col(Field::mass)[i] = 1.0 / (side * side);
            p.col(Field::smoothing_length)[i] = 1.2 / side;
            p.col(Field::internal_energy)[i] = 1.5;
            p.col(Field::B, 0)[i] = 0.5;
            p.col(Field::psi_ch)[i] = 1e-3;
        }
    engine::Scene<2> scene;
    scene.box = {{0, 0}, {1, 1}, {true, true}};
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    scene.viscosity = engine::ViscosityConst{0.0};
    engine::MhdConfig cfg; // sigma: the default
    cfg.resistivity = engine::ResistivityConst{0.0};
    scene.mhd = cfg;
    engine::Simulation<2> sim(scene, std::move(p));
    sim.initialise();
    const double dt = 1e-4;
    for (int s = 0; s < 10; ++s)
        sim.step(dt);
    const auto& q = sim.particles();
    const double rho = q.col(Field::density)[0], h = q.col(Field::smoothing_length)[0];
    const double cs = std::sqrt(5.0 / 3.0 * q.col(Field::pressure)[0] / rho);
    const double ch = std::sqrt(cs * cs + 0.25 / rho);
    return -std::log(q.col(Field::psi_ch)[0] / 1e-3) / (sim.time() * ch / h);
}

TEST(Cleaning, DampingDefaultsToTheTwoDimensionalOptimum) {
    EXPECT_NEAR(measured_sigma_2d(), 0.3, 0.3 * 1e-2);
}

} // namespace
