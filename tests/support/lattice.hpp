// Test fixtures: periodic cubic lattices with analytic fields.
#pragma once

#include "engine/simulation.hpp"

#include <cmath>
#include <functional>
#include <random>

namespace testing_support {

// nx * ny * nz particles on a cubic lattice of spacing 1/nx starting at the
// origin (the periodic box is [0,1] x [0,ny/nx] x [0,nz/nx]), density rho0.
inline engine::Particles<3> cubic_lattice(int n, double rho0, double hfact,
                                          engine::FieldSet extra = {}, int ny = 0, int nz = 0) {
    using engine::Field;
    ny = ny ? ny : n;
    nz = nz ? nz : n;
    const std::size_t N = static_cast<std::size_t>(n) * ny * nz;
    engine::Particles<3> p(N, engine::FieldSet{Field::position, Field::velocity, Field::mass,
                                               Field::smoothing_length, Field::internal_energy} |
                                  extra);
    const double dx = 1.0 / n, m = rho0 * dx * dx * dx;
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < ny; ++b)
            for (int c = 0; c < nz; ++c, ++i) {
                p.col(Field::position, 0)[i] = (a + 0.5) * dx;
                p.col(Field::position, 1)[i] = (b + 0.5) * dx;
                p.col(Field::position, 2)[i] = (c + 0.5) * dx;
                p.col(Field::mass)[i] = m;
                p.col(Field::smoothing_length)[i] = hfact * dx;
                p.col(Field::internal_energy)[i] = 1.0;
            }
    return p;
}

// n * n particles on a square lattice of spacing 1/n in the periodic unit square.
inline engine::Particles<2> square_lattice(int n, double rho0, double hfact,
                                           engine::FieldSet extra = {}) {
    using engine::Field;
    const std::size_t N = static_cast<std::size_t>(n) * n;
    engine::Particles<2> p(N, engine::FieldSet{Field::position, Field::velocity, Field::mass,
                                               Field::smoothing_length, Field::internal_energy} |
                                  extra);
    const double dx = 1.0 / n, m = rho0 * dx * dx;
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b, ++i) {
            p.col(Field::position, 0)[i] = (a + 0.5) * dx;
            p.col(Field::position, 1)[i] = (b + 0.5) * dx;
            p.col(Field::mass)[i] = m;
            p.col(Field::smoothing_length)[i] = hfact * dx;
            p.col(Field::internal_energy)[i] = 1.0;
        }
    return p;
}

inline engine::Box<3> unit_box() {
    return {{0, 0, 0}, {1, 1, 1}, {true, true, true}};
}
inline engine::Box<3> slab_box(int n, int ny, int nz) {
    return {{0, 0, 0}, {1, double(ny) / n, double(nz) / n}, {true, true, true}};
}

// Adds seeded random velocity perturbations of amplitude `amp` (a stirred box).
inline void perturb_velocities(engine::Particles<3>& p, double amp, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-amp, amp);
    for (int d = 0; d < 3; ++d)
        for (std::size_t i = 0; i < p.size(); ++i)
            p.col(engine::Field::velocity, d)[i] = u(rng);
}

} // namespace testing_support
