// Isothermal dynamics: a small-amplitude standing sound wave in a periodic
// box must oscillate at the isothermal sound speed c_s of engine::Isothermal,
// not at the adiabatic sqrt(gamma) c_s.
//
// Linear theory (e.g. Landau & Lifshitz, Fluid Mechanics, section 64): with
// P = c_s^2 rho, rho = rho0 and v = v0 sin(kx) at t = 0 evolve as
//   v(x, t)   = v0 sin(kx) cos(omega t),
//   rho(x, t) = rho0 - rho0 (v0 / c_s) cos(kx) sin(omega t),   omega = c_s k.
// With k = 2 pi and c_s = 0.7 the period is 1/0.7 = 1.4286; an adiabatic gas
// with gamma = 5/3 and the same c_s would have 1.1066.
#include "support/lattice.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using engine::Field;

constexpr double k = 2.0 * std::numbers::pi; // one wavelength across the unit box
constexpr double cs = 0.7, rho0 = 1.0, v0 = 1e-3 * cs;
constexpr double period_iso = 2.0 * std::numbers::pi / (cs * k);
const double period_adiabatic = period_iso / std::sqrt(5.0 / 3.0);

struct WaveHistory {
    std::vector<double> t, v_amp; // v_x projected on sin(kx)
    double rho_amp_quarter = 0;   // -(rho - rho0) projected on cos(kx) at t = T/4
    std::size_t steps = 0;
};

// a = sum (f - offset) w / sum w^2 with w = sin(kx) or cos(kx), over particles
// (equal masses on a uniform lattice, so unweighted), from the particle fields.
template <int Dim>
double project(const engine::Particles<Dim>& p, const double* f, bool cosine, double offset = 0) {
    const double* x = p.col(Field::position, 0);
    double num = 0, den = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double w = cosine ? std::cos(k * x[i]) : std::sin(k * x[i]);
        num += (f[i] - offset) * w;
        den += w * w;
    }
    return num / den;
}

template <int Dim>
WaveHistory run_wave(engine::Scene<Dim> scene, engine::Particles<Dim> p, double t_end) {
    for (std::size_t i = 0; i < p.size(); ++i)
        p.col(Field::velocity, 0)[i] = v0 * std::sin(k * p.col(Field::position, 0)[i]);
    scene.eos = engine::Isothermal{cs};
    scene.viscosity = engine::ViscosityConst{0.0}; // no dissipation at all:
    scene.numerics.beta = 0.0;                     // the wave is linear and inviscid
    engine::Simulation<Dim> sim(scene, std::move(p));
    sim.initialise();
    WaveHistory h;
    const auto record = [&] {
        const auto& q = sim.particles();
        h.t.push_back(sim.time());
        h.v_amp.push_back(project(q, q.col(Field::velocity, 0), false));
    };
    record();
    const double tq = 0.25 * period_iso;
    while (sim.time() < tq - 1e-12) {
        sim.step(tq - sim.time()); // land on T/4, where |rho - rho0| peaks
        record();
    }
    h.rho_amp_quarter = -project(sim.particles(), sim.particles().col(Field::density), true, rho0);
    while (sim.time() < t_end - 1e-12) {
        sim.step(t_end - sim.time());
        record();
    }
    h.steps = sim.steps();
    return h;
}

// Period from the zero crossings of the velocity amplitude, interpolated
// linearly between steps (100-400 steps per period: the interpolation error
// is far below the tolerances).
double period_from_crossings(const WaveHistory& h, int* crossings) {
    std::vector<double> zeros;
    for (std::size_t s = 1; s < h.t.size(); ++s) {
        const double a = h.v_amp[s - 1], b = h.v_amp[s];
        if ((a > 0) != (b > 0)) zeros.push_back(h.t[s - 1] + (h.t[s] - h.t[s - 1]) * a / (a - b));
    }
    *crossings = static_cast<int>(zeros.size());
    if (zeros.size() < 2) return std::nan("");
    return 2.0 * (zeros.back() - zeros.front()) / static_cast<double>(zeros.size() - 1);
}

// Checks the period against `period_expected` and the density amplitude at
// T/4 against `rho_amp_expected`, both to `tolerance` relative.
void expect_wave(const WaveHistory& h, double period_expected, double rho_amp_expected,
                 double tolerance, const char* what) {
    int crossings = 0;
    const double period = period_from_crossings(h, &crossings);
    std::printf("%s: period %.5f (expected %.5f; continuum isothermal %.5f, adiabatic %.5f), "
                "%d zero crossings, %zu steps; density amplitude at T/4 %.5e (expected %.5e; "
                "continuum %.5e)\n",
                what, period, period_expected, period_iso, period_adiabatic, crossings, h.steps,
                h.rho_amp_quarter, rho_amp_expected, rho0 * v0 / cs);
    ASSERT_EQ(crossings, 4) << what; // T/4, 3T/4, 5T/4, 7T/4 before t = 2.1 T
    EXPECT_NEAR(period, period_expected, tolerance * period_expected) << what;
    // The adiabatic period is 22.5 % shorter: the wave must clearly not be it.
    EXPECT_GT(std::fabs(period - period_adiabatic), 0.15 * period_iso) << what;
    // Eigenmode relation rho1/rho0 = v0/c_s: a wrong c_s shows here as well,
    // independently of the period.
    EXPECT_NEAR(h.rho_amp_quarter, rho_amp_expected, 2 * tolerance * rho_amp_expected) << what;
}

// 1D: 128 equal-mass particles per wavelength (kh = 0.06, so SPH's dispersion
// is negligible): the continuum isothermal period to 1 % and the density
// amplitude rho0 v0 / c_s to 2 %.
TEST(Isothermal, SoundWavePeriodIsIsothermal1D) {
    constexpr int n = 128;
    const double dx = 1.0 / n;
    engine::Particles<1> p(n, engine::FieldSet{Field::position, Field::velocity, Field::mass,
                                               Field::smoothing_length});
    for (int i = 0; i < n; ++i) {
        p.col(Field::position)[i] = (i + 0.5) * dx;
        p.col(Field::mass)[i] = rho0 * dx;
        p.col(Field::smoothing_length)[i] = 1.2 * dx;
    }
    engine::Scene<1> scene;
    scene.box = {{0.0}, {1.0}, {true}};
    expect_wave(run_wave(scene, std::move(p), 2.1 * period_iso), period_iso, rho0 * v0 / cs, 0.01,
                "1D");
}

// ---------------------------------------------------------------------------
// 3D. On a simple-cubic lattice with the cubic spline at hfact = 1.2 (57
// neighbours) SPH's long-wave sound speed is not c_s but c_s (1 + eps), where
// eps comes from the lattice sums over the kernel (the zeroth-order error of
// SPH, which does not vanish as kh -> 0 at fixed neighbour number; for an
// isothermal gas, c^2 - 2P/rho = -c^2 amplifies it). eps is ~ +2.5 % here and
// about -5 % at hfact = 1.5, so the continuum c_s is the wrong yardstick.
// The expectation is computed instead from the docs/design.md section 4 equations
// (grad-h density, Omega, momentum with P = c_s^2 rho) linearised on the
// same lattice, written out here independently of physics/ and engine/.

// Cubic M4 spline, 3D normalisation 1/pi (Monaghan & Lattanzio 1985).
double m4_w(double q) {
    const double a = std::max(2.0 - q, 0.0), b = std::max(1.0 - q, 0.0);
    return (0.25 * a * a * a - b * b * b) / std::numbers::pi;
}
double m4_dw(double q) {
    const double a = std::max(2.0 - q, 0.0), b = std::max(1.0 - q, 0.0);
    return (-0.75 * a * a + 3.0 * b * b) / std::numbers::pi;
}

struct LatticePrediction {
    double period, rho_amp_quarter;
};

// Displaces the n x cross x cross lattice by xi(x) = xi0 sin(kx) along x,
// solves for h, rho, Omega plane by plane (every particle in a lattice plane
// x = const is equivalent), evaluates the SPH acceleration
//   a_a = -sum_b m [P_a/(Omega_a rho_a^2) F_a + P_b/(Omega_b rho_b^2) F_b] rhat_ab,
// and returns omega from a = -omega^2 xi and the density response.
LatticePrediction lattice_sound_wave(int n, int cross, double hfact) {
    const double dx = 1.0 / n, m = rho0 * dx * dx * dx, xi0 = 1e-6 * dx;
    const int reach = 4; // transverse offsets up to 4 dx > 2 h (h = 1.2 dx)
    EXPECT_LT(2 * reach, cross + 1);
    std::vector<double> x0(n), x(n), h(n, hfact * dx), rho(n), omega(n);
    for (int i = 0; i < n; ++i) {
        x0[i] = (i + 0.5) * dx;
        x[i] = x0[i] + xi0 * std::sin(k * x0[i]);
    }
    // Visits every neighbour (plane j, separation (rx, r)) of a particle in plane i.
    const auto pairs = [&](int i, auto&& f) {
        for (int j = 0; j < n; ++j) {
            double rx = x[i] - x[j];
            rx -= std::round(rx); // periodic box of unit length
            for (int a = -reach; a <= reach; ++a)
                for (int b = -reach; b <= reach; ++b) {
                    const double r = std::sqrt(rx * rx + (a * a + b * b) * dx * dx);
                    f(j, rx, r);
                }
        }
    };
    for (int i = 0; i < n; ++i) {
        double hi = h[i];
        for (int it = 0; it < 50; ++it) { // Newton on m (hfact/h)^3 = sum m W(h)
            double s = 0, ds = 0;
            pairs(i, [&](int, double, double r) {
                const double q = r / hi;
                s += m * m4_w(q) / (hi * hi * hi);
                ds -= m * (3 * m4_w(q) + q * m4_dw(q)) / (hi * hi * hi * hi);
            });
            const double f = m * std::pow(hfact / hi, 3) - s;
            const double df = -3 * m * std::pow(hfact, 3) / std::pow(hi, 4) - ds;
            const double step = f / df;
            hi -= step;
            if (std::fabs(step) < 1e-14 * hi) break;
        }
        double s = 0, ds = 0;
        pairs(i, [&](int, double, double r) {
            const double q = r / hi;
            s += m * m4_w(q) / (hi * hi * hi);
            ds -= m * (3 * m4_w(q) + q * m4_dw(q)) / (hi * hi * hi * hi);
        });
        h[i] = hi;
        rho[i] = s;
        omega[i] = 1 + hi / (3 * s) * ds; // Omega = 1 - (dh/drho) sum m dW/dh
    }
    double a_sin = 0, rho_cos = 0, norm = 0;
    for (int i = 0; i < n; ++i) {
        double ax = 0;
        pairs(i, [&](int j, double rx, double r) {
            if (r == 0) return;
            const double Fa = m4_dw(r / h[i]) / std::pow(h[i], 4);
            const double Fb = m4_dw(r / h[j]) / std::pow(h[j], 4);
            const double Pa = cs * cs * rho[i], Pb = cs * cs * rho[j];
            ax -=
                m *
                (Pa / (omega[i] * rho[i] * rho[i]) * Fa + Pb / (omega[j] * rho[j] * rho[j]) * Fb) *
                rx / r;
        });
        a_sin += ax * std::sin(k * x0[i]);
        rho_cos += rho[i] * std::cos(k * x0[i]);
        norm += std::sin(k * x0[i]) * std::sin(k * x0[i]);
    }
    const double w = std::sqrt(-(a_sin / norm) / xi0);
    // drho = -R xi0 cos(kx); at T/4 the displacement amplitude is v0/omega.
    const double R = -rho_cos / norm / xi0;
    return {2 * std::numbers::pi / w, R * v0 / w};
}

// Thin 3D slab: 32 particles per wavelength on a cubic lattice, 8 x 8 across.
// Bounds as in 1D: period to 1 %, density amplitude to 2 %, against the
// lattice prediction. (Zero dissipation on a simple-cubic lattice lets
// round-off grow in v_y, v_z; at this resolution it stays below 1e-4 by
// t = 2.1 T. It grows faster at higher resolution, since its rate scales as
// c_s/h.)
TEST(Isothermal, SoundWavePeriodIsIsothermal3DSlab) {
    constexpr int n = 32, cross = 8;
    const auto expected = lattice_sound_wave(n, cross, 1.2);
    std::printf("3D lattice prediction: period %.5f (%+.2f %% from the continuum), density "
                "amplitude %.5e\n",
                expected.period, 100 * (expected.period / period_iso - 1),
                expected.rho_amp_quarter);
    auto p = testing_support::cubic_lattice(n, rho0, 1.2, {}, cross, cross);
    p.release(Field::internal_energy); // isothermal: no u
    engine::Scene<3> scene;
    scene.box = testing_support::slab_box(n, cross, cross);
    const auto h = run_wave(scene, std::move(p), 2.1 * period_iso);
    expect_wave(h, expected.period, expected.rho_amp_quarter, 0.01, "3D slab");
    // And the lattice prediction itself is an isothermal sound wave to a few
    // per cent, far from the adiabatic one.
    EXPECT_NEAR(expected.period, period_iso, 0.05 * period_iso);
}

} // namespace
