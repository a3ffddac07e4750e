#include "apps/alfven_wave/alfven_wave.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace apps::alfven {

using engine::Field;
namespace {
constexpr double pi = std::numbers::pi;

double dot(const std::array<double, 3>& a, const double* x, int dim) {
    double s = 0;
    for (int d = 0; d < dim; ++d)
        s += a[d] * x[d];
    return s;
}
// A particle's position (zero beyond Dim), velocity and B = rho (B/rho).
struct ParticleState {
    double x[3] = {0, 0, 0}, v[3] = {0, 0, 0}, B[3] = {0, 0, 0};
};
template <int Dim>
ParticleState particle_state(const engine::Particles<Dim>& p, std::size_t i) {
    ParticleState s;
    for (int d = 0; d < Dim; ++d)
        s.x[d] = p.col(Field::position, d)[i];
    const double rho = p.col(Field::density)[i];
    for (int d = 0; d < 3; ++d) {
        s.v[d] = p.col(Field::velocity, d)[i];
        s.B[d] = rho * p.col(Field::B_over_rho, d)[i];
    }
    return s;
}
} // namespace

template <>
Geometry geometry<2>() {
    const double c = std::cos(pi / 6), s = std::sin(pi / 6);
    return {{c, s, 0}, {-s, c, 0}, {0, 0, 1}};
}

template <>
Geometry geometry<3>() {
    // Phantom's 3D setup: sin(alpha) = 2/3, sin(beta) = 2/sqrt(5): k = (1, 2, 2)/3.
    const double sa = 2.0 / 3.0, ca = std::sqrt(5.0) / 3.0;
    const double sb = 2.0 / std::sqrt(5.0), cb = 1.0 / std::sqrt(5.0);
    const std::array<double, 3> k{ca * cb, ca * sb, sa}, e1{-sb, cb, 0};
    const std::array<double, 3> e2{k[1] * e1[2] - k[2] * e1[1], k[2] * e1[0] - k[0] * e1[2],
                                   k[0] * e1[1] - k[1] * e1[0]};
    return {k, e1, e2};
}

template <>
engine::Box<2> box<2>() {
    return {{0, 0}, {1.0 / std::cos(pi / 6), 1.0 / std::sin(pi / 6)}, {true, true}};
}
template <>
engine::Box<3> box<3>() {
    return {{-1.5, -0.75, -0.75}, {1.5, 0.75, 0.75}, {true, true, true}};
}

template <int Dim>
engine::Particles<Dim> make_wave(int n, double hfact, int modes) {
    if (n < 8) throw std::invalid_argument("--n: " + std::to_string(n) + " is too small (>= 8)");
    if (modes < 1)
        throw std::invalid_argument("--modes: " + std::to_string(modes) + " must be at least 1");
    const auto bx = box<Dim>();
    const auto g = geometry<Dim>();
    std::array<int, Dim> cells;
    std::array<double, Dim> spacing;
    std::size_t N = 1;
    for (int d = 0; d < Dim; ++d) {
        cells[d] = static_cast<int>(std::lround(n * bx.length(d) / bx.length(0)));
        spacing[d] = bx.length(d) / cells[d];
        N *= static_cast<std::size_t>(cells[d]);
    }
    engine::Particles<Dim> p(N, {Field::position, Field::velocity, Field::mass,
                                 Field::smoothing_length, Field::internal_energy, Field::B});
    p.set_velocity_components(3);
    double volume = 1;
    for (int d = 0; d < Dim; ++d)
        volume *= spacing[d];
    for (std::size_t i = 0; i < N; ++i) {
        std::size_t rest = i;
        double x[3] = {0, 0, 0};
        for (int d = Dim - 1; d >= 0; --d) {
            const auto c = static_cast<std::size_t>(cells[d]);
            x[d] = bx.lo[d] + (static_cast<double>(rest % c) + 0.5) * spacing[d];
            rest /= c;
        }
        const double phase = 2 * pi * modes * dot(g.k, x, Dim);
        const double s = amplitude * std::sin(phase), c = amplitude * std::cos(phase);
        for (int d = 0; d < Dim; ++d)
            p.col(Field::position, d)[i] = x[d];
        for (int d = 0; d < 3; ++d) {
            p.col(Field::velocity, d)[i] = s * g.e1[d] + c * g.e2[d];
            p.col(Field::B, d)[i] = g.k[d] + s * g.e1[d] + c * g.e2[d];
        }
        p.col(Field::mass)[i] = volume; // rho = 1
        p.col(Field::smoothing_length)[i] = hfact * std::pow(volume, 1.0 / Dim);
        p.col(Field::internal_energy)[i] = 0.1 / ((gamma - 1.0) * 1.0);
    }
    return p;
}

template <int Dim>
WaveErrors l1_errors(const engine::Simulation<Dim>& sim, int modes) {
    const auto& p = sim.particles();
    const auto g = geometry<Dim>();
    const double t = sim.time();
    WaveErrors e;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto [x, v, B] = particle_state(p, i);
        const double phase = 2 * pi * modes * (dot(g.k, x, Dim) + t);
        const double s = amplitude * std::sin(phase), c = amplitude * std::cos(phase);
        e.l1_B += std::fabs(dot(g.e1, B, 3) - s) + std::fabs(dot(g.e2, B, 3) - c);
        e.l1_v += std::fabs(dot(g.e1, v, 3) - s) + std::fabs(dot(g.e2, v, 3) - c);
    }
    const double inv = 1.0 / (2.0 * static_cast<double>(p.size()));
    e.l1_B *= inv;
    e.l1_v *= inv;
    return e;
}

template <int Dim>
ModeAmplitudes mode_amplitudes(const engine::Simulation<Dim>& sim, int modes) {
    const auto& p = sim.particles();
    const auto g = geometry<Dim>();
    // Sums of (q.e2 + i q.e1) exp(-i phase): re = q2 cos + q1 sin, im = q1 cos - q2 sin.
    double B_re = 0, B_im = 0, v_re = 0, v_im = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto [x, v, B] = particle_state(p, i);
        const double phase = 2 * pi * modes * dot(g.k, x, Dim);
        const double c = std::cos(phase), s = std::sin(phase);
        const double B1 = dot(g.e1, B, 3), B2 = dot(g.e2, B, 3);
        const double v1 = dot(g.e1, v, 3), v2 = dot(g.e2, v, 3);
        B_re += B2 * c + B1 * s;
        B_im += B1 * c - B2 * s;
        v_re += v2 * c + v1 * s;
        v_im += v1 * c - v2 * s;
    }
    const double inv = 1.0 / static_cast<double>(p.size());
    return {std::hypot(B_re, B_im) * inv, std::hypot(v_re, v_im) * inv};
}

double expected_tp13_alpha(double h, int modes) {
    // |grad B| = k dB (a rotating perpendicular field of magnitude dB), |B| = sqrt(1 + dB^2).
    return h * 2 * pi * modes * amplitude / std::sqrt(1.0 + amplitude * amplitude);
}

template engine::Particles<2> make_wave<2>(int, double, int);
template engine::Particles<3> make_wave<3>(int, double, int);
template WaveErrors l1_errors<2>(const engine::Simulation<2>&, int);
template WaveErrors l1_errors<3>(const engine::Simulation<3>&, int);
template ModeAmplitudes mode_amplitudes<2>(const engine::Simulation<2>&, int);
template ModeAmplitudes mode_amplitudes<3>(const engine::Simulation<3>&, int);

} // namespace apps::alfven
