// Reference sums over a raw neighbour list, written independently of the
// engine's walks, for tests that check what a walk computed.
#pragma once

#include "engine/simulation.hpp"
#include "physics/math.hpp"
#include "physics/periodic.hpp"

#include <cmath>
#include <cstdint>

namespace testing_support {

// Both forms of div B at particle i of the simulation's last force evaluation:
//   difference: -1/(Omega_a rho_a) sum_b m_b (B_a - B_b) . grad_a W_ab(h_a)
//   symmetric:  rho_a sum_b m_b [B_a/(Omega_a rho_a^2) . grad W(h_a) + B_b/(Omega_b rho_b^2) .
//   grad W(h_b)]
struct DivB {
    double difference = 0, symmetric = 0;
};

template <int Dim, class K>
DivB reference_div_b(const engine::Simulation<Dim>& sim, std::size_t i) {
    using engine::Field;
    const auto& p = sim.particles();
    const physics::PeriodicWrap<Dim> wrap(sim.scene().box.periods());
    const double* h = p.col(Field::smoothing_length);
    const double* m = p.col(Field::mass);
    const double* rho = p.col(Field::density);
    const double* omega = p.col(Field::omega);
    const double* B[3] = {p.col(Field::B, 0), p.col(Field::B, 1), p.col(Field::B, 2)};
    auto grad_factor = [&](double r, double hh) { // dW/dr(r, h) / r
        const double q = r / hh;
        if (q >= K::radius || r == 0) return 0.0;
        return K::template norm<Dim>() / physics::ipow<Dim + 1>(hh) * K::template dshape<Dim>(q) /
               r;
    };
    double diff = 0, sym_a = 0, sym_b = 0;
    for (const std::uint32_t j : sim.neighbours().of(i)) {
        double dx[3] = {0, 0, 0}, r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            dx[d] = wrap.apply(p.col(Field::position, d)[i] - p.col(Field::position, d)[j], d);
            r2 += dx[d] * dx[d];
        }
        const double r = std::sqrt(r2);
        const double fa = m[j] * grad_factor(r, h[i]), fb = m[j] * grad_factor(r, h[j]);
        double dB_dx = 0, Ba_dx = 0, Bb_dx = 0;
        for (int c = 0; c < 3; ++c) {
            dB_dx += (B[c][i] - B[c][j]) * dx[c];
            Ba_dx += B[c][i] * dx[c];
            Bb_dx += B[c][j] * dx[c];
        }
        diff += fa * dB_dx;
        sym_a += fa * Ba_dx;
        sym_b += fb * Bb_dx / (omega[j] * rho[j] * rho[j]);
    }
    return {-diff / (omega[i] * rho[i]), rho[i] * (sym_a / (omega[i] * rho[i] * rho[i]) + sym_b)};
}

} // namespace testing_support
