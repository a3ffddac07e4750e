#include "apps/field_loop/field_loop.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace apps::field_loop {

using engine::Field;

engine::Box<2> box() {
    return {{-1.0, -0.5}, {1.0, 0.5}, {true, true}};
}

std::array<double, 2> field(double x, double y) {
    const double r = std::hypot(x, y);
    if (!(r < radius) || r == 0) return {0.0, 0.0};
    return {-a0 * y / r, a0 * x / r}; // (dA/dy, -dA/dx)
}

double magnetic_energy_exact() {
    return 0.5 * std::numbers::pi * radius * radius * a0 * a0;
}

engine::Particles<2> make_loop(int n, double hfact) {
    if (n < 16 || n % 2 != 0)
        throw std::invalid_argument("--n: " + std::to_string(n) +
                                    " is not allowed; use an even number of particles per unit "
                                    "length, at least 16 (no particle on the loop's axis)");
    const std::size_t N = static_cast<std::size_t>(2 * n) * n;
    engine::Particles<2> p(N, {Field::position, Field::velocity, Field::mass,
                               Field::smoothing_length, Field::internal_energy, Field::B});
    p.set_velocity_components(3);
    const double dx = 1.0 / n;
    std::size_t i = 0;
    for (int a = 0; a < 2 * n; ++a)
        for (int b = 0; b < n; ++b, ++i) {
            const double x = -1.0 + (a + 0.5) * dx, y = -0.5 + (b + 0.5) * dx;
            const auto B = field(x, y);
            p.col(Field::position, 0)[i] = x;
            p.col(Field::position, 1)[i] = y;
            p.col(Field::velocity, 0)[i] = vx;
            p.col(Field::velocity, 1)[i] = vy;
            p.col(Field::velocity, 2)[i] = 0;
            p.col(Field::mass)[i] = rho0 * dx * dx;
            p.col(Field::smoothing_length)[i] = hfact * dx;
            p.col(Field::internal_energy)[i] = pressure / ((gamma - 1) * rho0);
            p.col(Field::B, 0)[i] = B[0];
            p.col(Field::B, 1)[i] = B[1];
            p.col(Field::B, 2)[i] = 0;
        }
    return p;
}

} // namespace apps::field_loop
