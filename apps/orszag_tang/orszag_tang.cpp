#include "apps/orszag_tang/orszag_tang.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace apps::orszag_tang {

using engine::Field;
namespace {
constexpr double pi = std::numbers::pi;
constexpr double rho0 = 25.0 / (36.0 * pi), P0 = 5.0 / (12.0 * pi);
// 1 / sqrt(4 pi) at the standard beta.
double field_amplitude(double plasma_beta) {
    if (!(plasma_beta > 0) || !std::isfinite(plasma_beta))
        throw std::invalid_argument("--plasma-beta: " + std::to_string(plasma_beta) +
                                    " is not allowed; it must be positive and finite");
    return std::sqrt(2.0 * P0 / plasma_beta);
}
} // namespace

engine::Box<2> box() {
    return {{-0.5, -0.5}, {0.5, 0.5}, {true, true}};
}

engine::Particles<2> make_vortex(int n, double hfact, double plasma_beta) {
    if (n < 16)
        throw std::invalid_argument("--n: " + std::to_string(n) +
                                    " is too small; use at least 16 particles across");
    const std::size_t N = static_cast<std::size_t>(n) * n;
    engine::Particles<2> p(N, {Field::position, Field::velocity, Field::mass,
                               Field::smoothing_length, Field::internal_energy, Field::B});
    p.set_velocity_components(3);
    const double dx = 1.0 / n, m = rho0 * dx * dx, B0 = field_amplitude(plasma_beta);
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b, ++i) {
            const double xc = (a + 0.5) * dx, yc = (b + 0.5) * dx; // from the corner
            p.col(Field::position, 0)[i] = xc - 0.5;
            p.col(Field::position, 1)[i] = yc - 0.5;
            p.col(Field::velocity, 0)[i] = -std::sin(2 * pi * yc);
            p.col(Field::velocity, 1)[i] = std::sin(2 * pi * xc);
            p.col(Field::B, 0)[i] = -B0 * std::sin(2 * pi * yc);
            p.col(Field::B, 1)[i] = B0 * std::sin(4 * pi * xc);
            p.col(Field::mass)[i] = m;
            p.col(Field::smoothing_length)[i] = hfact * dx;
            p.col(Field::internal_energy)[i] = P0 / ((gamma - 1.0) * rho0);
        }
    return p;
}

Energies analytic_initial_energies(double plasma_beta) {
    // <sin^2> = 1/2 over the box: E_kin = rho0/2, E_mag = B0^2/2, E_th = P0/(gamma-1).
    const double B0 = field_amplitude(plasma_beta);
    return {0.5 * rho0, 0.5 * B0 * B0, P0 / (gamma - 1.0)};
}

double fast_speed(double plasma_beta) {
    const double B0 = field_amplitude(plasma_beta);
    return std::sqrt(gamma * P0 / rho0 + B0 * B0 / rho0);
}

} // namespace apps::orszag_tang
