// The 2D MHD blast wave (Londrillo & Del Zanna 2000; Stone et al. 2008;
// docs/references.md, "Stability cases"): an over-pressured disc in a uniform
// oblique field, the low-beta case where SPMHD's negative stresses and the
// tensile instability appear. Set-up (Londrillo & Del Zanna's): periodic box
// [-0.5, 0.5)^2, rho = 1, gamma = 1.4, P = 1 outside and P = 100 inside
// r < 0.125, B = B0 (1, 1, 0) / sqrt(2) with B0 = 10: beta = 2 P / B0^2 = 0.02
// outside; --plasma-beta 2e-4 gives B0 = 100.
//
//   apps::mhd_blast::BlastConfig cfg;  cfg.beta = 2e-4;
//   engine::Simulation<2> sim(scene, apps::mhd_blast::make_blast(cfg, 64, 1.2));
#pragma once

#include "engine/simulation.hpp"

namespace apps::mhd_blast {

constexpr double gamma = 1.4;
constexpr double rho0 = 1.0;

struct BlastConfig {
    double p_out = 1.0, p_in = 100.0;
    double radius = 0.125;
    double beta = 0.02; // outside: B0 = sqrt(2 p_out / beta)
    double b0() const;
};

engine::Box<2> box(); // [-0.5, 0.5)^2, periodic

// n x n equal masses on a square lattice (cell-centred), at rest; u from P
// (the pressure jump at r = radius is sharp, as in the papers).
engine::Particles<2> make_blast(const BlastConfig& cfg, int n, double hfact);

// Point symmetry about the origin: the blast must stay symmetric under
// x -> -x (the lattice and the field are symmetric under the inversion). The
// mass-weighted mean of |rho_i - rho(-x_i)| / rho over particles, with
// rho(-x) from the nearest particle to -x_i (lattice sites map onto sites).
double asymmetry(const engine::Particles<2>& p);

} // namespace apps::mhd_blast
