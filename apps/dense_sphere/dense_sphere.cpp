#include "apps/dense_sphere/dense_sphere.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apps::dense_sphere {

using engine::Field;

engine::Box<3> box() {
    return {{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, {true, true, true}};
}

namespace {
int refinement(const SphereConfig& cfg) {
    const double k = std::cbrt(cfg.contrast);
    const int ki = static_cast<int>(std::lround(k));
    if (ki < 1 || std::fabs(k - ki) > 1e-9)
        throw std::invalid_argument("--contrast: " + std::to_string(cfg.contrast) +
                                    " is not allowed; equal masses need a perfect cube (8, 27, "
                                    "64, 125, ..., 1000)");
    return ki;
}
} // namespace

engine::Particles<3> make_sphere(const SphereConfig& cfg, double hfact) {
    if (cfg.n < 8)
        throw std::invalid_argument("--n: " + std::to_string(cfg.n) +
                                    " is too small; use at least 8 particles per side");
    const int k = refinement(cfg);
    const double dx = 1.0 / cfg.n, dxi = dx / k, R = cfg.radius;
    std::vector<std::array<double, 3>> inside, outside;
    const int fine = static_cast<int>(std::ceil(R / dxi));
    for (int a = -fine; a < fine; ++a)
        for (int b = -fine; b < fine; ++b)
            for (int c = -fine; c < fine; ++c) {
                const std::array<double, 3> x{(a + 0.5) * dxi, (b + 0.5) * dxi, (c + 0.5) * dxi};
                if (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] < R * R) inside.push_back(x);
            }
    for (int a = 0; a < cfg.n; ++a)
        for (int b = 0; b < cfg.n; ++b)
            for (int c = 0; c < cfg.n; ++c) {
                const std::array<double, 3> x{-0.5 + (a + 0.5) * dx, -0.5 + (b + 0.5) * dx,
                                              -0.5 + (c + 0.5) * dx};
                if (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] >= R * R) outside.push_back(x);
            }
    engine::Particles<3> p(inside.size() + outside.size(),
                           {Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                            Field::internal_energy});
    const double m = dx * dx * dx; // rho = 1 outside
    std::size_t i = 0;
    for (const auto* set : {&inside, &outside})
        for (const auto& x : *set) {
            const bool dense = set == &inside;
            const double rho = dense ? cfg.contrast : 1.0;
            for (int d = 0; d < 3; ++d) {
                p.col(Field::position, d)[i] = x[d];
                p.col(Field::velocity, d)[i] = 0;
            }
            p.col(Field::mass)[i] = m;
            p.col(Field::smoothing_length)[i] = hfact * (dense ? dxi : dx);
            p.col(Field::internal_energy)[i] = pressure / ((gamma - 1) * rho);
            ++i;
        }
    return p;
}

SphereFigures measure(const engine::Simulation<3>& sim, const SphereConfig& cfg) {
    const auto& p = sim.particles();
    const double *P = p.col(Field::pressure), *m = p.col(Field::mass);
    const auto& ids = p.ids();
    // make_sphere puts the sphere first, so its ids are the lowest.
    const int k = refinement(cfg);
    const double dxi = 1.0 / cfg.n / k;
    std::size_t dense = 0;
    const int fine = static_cast<int>(std::ceil(cfg.radius / dxi));
    for (int a = -fine; a < fine; ++a)
        for (int b = -fine; b < fine; ++b)
            for (int c = -fine; c < fine; ++c) {
                const double x = (a + 0.5) * dxi, y = (b + 0.5) * dxi, z = (c + 0.5) * dxi;
                dense += x * x + y * y + z * z < cfg.radius * cfg.radius;
            }
    const auto& nm = sim.neighbour_maintenance();
    SphereFigures f;
    f.neighbours_min = static_cast<std::size_t>(-1);
    double err = 0, mass = 0, r2 = 0, dense_mass = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double e = std::fabs(P[i] / pressure - 1);
        f.pressure_error_max = std::max(f.pressure_error_max, e);
        err += m[i] * e;
        mass += m[i];
        double v2 = 0, x2 = 0;
        for (int d = 0; d < 3; ++d) {
            v2 += p.col(Field::velocity, d)[i] * p.col(Field::velocity, d)[i];
            x2 += p.col(Field::position, d)[i] * p.col(Field::position, d)[i];
        }
        f.velocity_max = std::max(f.velocity_max, std::sqrt(v2));
        const std::size_t nb = nm.interaction_count()[i];
        f.neighbours_min = std::min(f.neighbours_min, nb);
        f.neighbours_max = std::max(f.neighbours_max, nb);
        if (static_cast<std::size_t>(ids[i]) < dense) r2 += m[i] * x2, dense_mass += m[i];
    }
    f.pressure_error_mean = err / mass;
    // A uniform ball has <r^2> = 3 R^2 / 5.
    f.radius = std::sqrt(r2 / dense_mass * 5.0 / 3.0);
    return f;
}

} // namespace apps::dense_sphere
