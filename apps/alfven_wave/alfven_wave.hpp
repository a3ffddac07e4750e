// Circularly polarised Alfven wave (Toth 2000; docs/references.md): rho = 1,
// P = 0.1, gamma = 5/3, B_par = 1, v_par = 0, v_perp = B_perp = 0.1 sin(2 pi x_par),
// v_z = B_z = 0.1 cos(2 pi x_par): lambda = 1, v_A = 1, period 1. With
// v_perp = +B_perp the wave travels towards -x_par, so the exact solution at
// time t is the initial one evaluated at x_par + t. With `modes` m > 1 the
// box holds m wavelengths along x_par (lambda = 1/m, period 1/m, k = 2 pi m),
// for the decay rates at several wavenumbers (bench/dissipation).
#pragma once

#include "engine/simulation.hpp"

#include <array>

namespace apps::alfven {

constexpr double gamma = 5.0 / 3.0, amplitude = 0.1;

// Wave geometry: direction of propagation and two perpendicular unit vectors.
struct Geometry {
    std::array<double, 3> k, e1, e2;
};
template <int Dim>
Geometry geometry();
template <int Dim>
engine::Box<Dim> box();
// n: particles along x (2D: 1/cos 30 long; 3D: 3 long); modes: wavelengths per unit x_par.
template <int Dim>
engine::Particles<Dim> make_wave(int n, double hfact, int modes = 1);

struct WaveErrors {
    double l1_B = 0, l1_v = 0; // mean |q_perp - exact| over particles, both perp components
};
template <int Dim>
WaveErrors l1_errors(const engine::Simulation<Dim>& sim, int modes = 1);

// The wave's perpendicular amplitudes |(1/N) sum (q.e2 + i q.e1) exp(-i k.x)|
// for q = B and v: the amplitude of the travelling mode whatever its phase,
// so a phase error does not read as decay. An Alfven wave damped by a shear
// viscosity nu and a resistivity eta decays as exp(-(nu + eta) k^2 t / 2).
struct ModeAmplitudes {
    double B = 0, v = 0;
};
template <int Dim>
ModeAmplitudes mode_amplitudes(const engine::Simulation<Dim>& sim, int modes = 1);

// h k dB / |B|: what the Tricco-Price switch should read on the wave (docs/references.md).
double expected_tp13_alpha(double h, int modes = 1);

} // namespace apps::alfven
