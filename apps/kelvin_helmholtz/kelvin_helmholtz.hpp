// Kelvin-Helmholtz instability in 2D (McNally, Lyra & Passy 2012, docs/references.md):
// unit periodic box [0, 1)^2, gamma = 5/3, P = 2.5, a dense (rho2 = 2) band
// moving at U2 = -0.5 in 1/4 < y < 3/4 between rho1 = 1 layers at U1 = +0.5,
// the interfaces smoothed over L = 0.025, seeded with v_y = 0.01 sin(4 pi x).
// Optionally magnetised with a uniform B_x (ndspmhd-like).
#pragma once

#include "engine/simulation.hpp"

#include <array>
#include <optional>

namespace apps::kelvin_helmholtz {

constexpr double gamma = 5.0 / 3.0;
constexpr double pressure = 2.5;
constexpr double rho1 = 1.0, rho2 = 2.0;
constexpr double U1 = 0.5, U2 = -0.5;
constexpr double ramp = 0.025;          // L, the smoothing length of the interfaces
constexpr double seed_amplitude = 0.01; // v_y amplitude; M(0)

engine::Box<2> box();

// The analytic profiles (y, x in [0, 1)).
double density(double y);
double velocity_x(double y);
double velocity_y(double x);
// Integral of rho over the unit box: (rho1 + rho2) / 2 (the ramps cancel).
double mean_density();

// Equal-mass particles in rows uniform in x, alternate rows offset by half a
// spacing; `n` particles across in the rho1 layers. Row k holds
// N_k = round(sqrt(rho(y_k)/m)) >= 5 particles and is N_k m / rho(y_k) thick,
// so the local spacing is near isotropic and the row density matches the
// profile at its centre. With `bx`, the particles carry B = (bx, 0, 0) and
// three velocity components.
engine::Particles<2> make_layers(int n, double hfact, std::optional<double> bx = std::nullopt);

// Sets u_i = P / ((gamma - 1) rho_i) with rho_i the engine's summation density
// for `scene` (from a throwaway Simulation), so that the initial pressure is
// uniform to round-off. With u from the analytic rho, the kernel-smoothed
// ramps (h^2 rho'' / 2 ~ 3% of rho at n = 64) start pressure waves whose v_y
// noise (~0.02) swamps the 0.01 seed.
void equalise_pressure(engine::Particles<2>& p, const engine::Scene<2>& scene);

// McNally et al.'s mode amplitude M = 2 sqrt((s/d)^2 + (c/d)^2) with
//   s = sum_i w_i v_y,i sin(4 pi x_i) V_i,  c = the same with cos,  d = sum_i w_i V_i,
//   w = exp(-4 pi |y - 1/4|) (y < 1/2), exp(-4 pi |(1 - y) - 1/4|) (y >= 1/2).
// Their volume integrals are evaluated by SPH quadrature, V_i = m_i / rho_i
// (summation density: call after Simulation::initialise()).
double mode_amplitude(const engine::Particles<2>& p);

// McNally et al.'s converged M(t) (Pencil Code at 4096^2, their Fig. 4), for
// the hydro run. Read off the paper's vector figure (the digitisation
// published as mcnally2012_fig4_Mref.txt in the luna-reference-solutions
// data): SPH at 128^2 reaches about 0.6 of M(1.5).
struct ReferenceAmplitude {
    double time, M;
};
inline constexpr std::array<ReferenceAmplitude, 3> mcnally_reference{
    {{0.5, 1.0501e-2}, {1.0, 4.7485e-2}, {1.5, 1.4795e-1}}};

} // namespace apps::kelvin_helmholtz
