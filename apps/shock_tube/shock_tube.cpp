#include "apps/shock_tube/shock_tube.hpp"

#include "physics/random.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apps::shock_tube {

using engine::Field;

namespace {
constexpr double rho1 = 1.0, p1 = 1.0;
double upstream_b(const ShockConfig& cfg) {
    return cfg.beta ? std::sqrt(2 * p1 / *cfg.beta) : 0.0;
}
// Spacings across the 2D slab: the search radius is capped at half the width,
// and h doubles where the seam's rarefaction halves the density.
constexpr int slab = 16;
} // namespace

Jump solve_jump(const ShockConfig& cfg) {
    if (!(cfg.mach > 1))
        throw std::invalid_argument("--mach: " + std::to_string(cfg.mach) +
                                    " is not allowed; a shock needs a Mach number above 1");
    Jump j;
    j.b_upstream = upstream_b(cfg);
    const double b1 = j.b_upstream;
    const double cf = std::sqrt(gamma * p1 / rho1 + b1 * b1 / rho1);
    const double u1 = cfg.mach * cf; // inflow speed in the shock frame
    j.shock_speed = u1;
    const double h = gamma / (gamma - 1);
    // Downstream pressure from momentum, then the energy flux residual per unit mass.
    auto p2_of = [&](double r) {
        return p1 + 0.5 * b1 * b1 * (1 - r * r) + rho1 * u1 * u1 * (1 - 1 / r);
    };
    auto residual = [&](double r) {
        const double u2 = u1 / r, rho2 = r * rho1, b2 = r * b1;
        return (0.5 * u1 * u1 + h * p1 / rho1 + b1 * b1 / rho1) -
               (0.5 * u2 * u2 + h * p2_of(r) / rho2 + b2 * b2 / rho2);
    };
    // residual(1) = 0 (no shock); the shock root lies in (1, (g+1)/(g-1)).
    double lo = 1 + 1e-12, hi = (gamma + 1) / (gamma - 1) - 1e-12;
    // Move lo off the trivial root: the residual changes sign between the roots.
    const double s_hi = residual(hi) > 0 ? 1 : -1;
    for (int k = 0; k < 200 && (residual(lo) > 0 ? 1 : -1) == s_hi; ++k)
        lo = 1 + (lo - 1) * 2 + 1e-9;
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        ((residual(mid) > 0 ? 1 : -1) == s_hi ? hi : lo) = mid;
    }
    const double r = 0.5 * (lo + hi);
    j.compression = r;
    j.pressure = p2_of(r);
    j.velocity = u1 * (1 - 1 / r);
    j.b_downstream = r * b1;
    return j;
}

template <int Dim>
engine::Box<Dim> box(const ShockConfig& cfg) {
    engine::Box<Dim> b;
    b.lo[0] = -half_length;
    b.hi[0] = half_length;
    b.periodic[0] = true;
    if constexpr (Dim == 2) {
        b.lo[1] = 0;
        b.hi[1] = static_cast<double>(slab) / cfg.n;
        b.periodic[1] = true;
    }
    return b;
}

template <int Dim>
engine::Particles<Dim> make_shock(const ShockConfig& cfg, double hfact) {
    if (cfg.n < 20)
        throw std::invalid_argument("--n: " + std::to_string(cfg.n) +
                                    " is too small; use at least 20 particles per unit length");
    const Jump j = solve_jump(cfg);
    const double dx = 1.0 / cfg.n;
    const int along = static_cast<int>(std::lround(2 * half_length * cfg.n));
    const int across = Dim == 2 ? slab : 1;
    engine::FieldSet fields{Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                            Field::internal_energy};
    if (cfg.beta) fields.set(Field::B);
    engine::Particles<Dim> p(static_cast<std::size_t>(along) * across, fields);
    if (cfg.beta) p.set_velocity_components(3);
    physics::Random rng(7);
    std::size_t i = 0;
    for (int a = 0; a < along; ++a)
        for (int c = 0; c < across; ++c, ++i) {
            double shift[2] = {0, 0};
            if (Dim == 2 && cfg.perturbation > 0)
                for (double& s : shift)
                    s = cfg.perturbation * (rng.uniform_open_zero() - 0.5) * dx;
            const double x = -half_length + (a + 0.5) * dx + shift[0];
            const bool post = x < 0;
            const double rho = post ? j.compression * rho1 : rho1;
            const double P = post ? j.pressure : p1;
            p.col(Field::position, 0)[i] = x;
            if constexpr (Dim == 2) p.col(Field::position, 1)[i] = (c + 0.5) * dx + shift[1];
            for (int d = 0; d < p.velocity_components(); ++d)
                p.col(Field::velocity, d)[i] = d == 0 && post ? j.velocity : 0.0;
            p.col(Field::mass)[i] = rho * std::pow(dx, Dim);
            p.col(Field::smoothing_length)[i] = hfact * dx * std::pow(rho1 / rho, 1.0 / Dim);
            p.col(Field::internal_energy)[i] = P / ((gamma - 1) * rho);
            if (cfg.beta) {
                p.col(Field::B, 0)[i] = 0;
                p.col(Field::B, 1)[i] = post ? j.b_downstream : j.b_upstream;
                p.col(Field::B, 2)[i] = 0;
            }
        }
    return p;
}

template <int Dim>
ShockFigures measure(const engine::Particles<Dim>& p, double t, const ShockConfig& cfg) {
    const Jump j = solve_jump(cfg);
    const double xs = j.shock_speed * t, rho2 = j.compression * rho1;
    const double *x = p.col(Field::position, 0), *rho = p.col(Field::density);
    ShockFigures f;
    double l1 = 0, plateau = 0, peak = 0;
    std::size_t n_window = 0, n_plateau = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (x[i] < -0.5 || x[i] > 0.5) continue;
        const double exact = x[i] < xs ? rho2 : rho1;
        l1 += std::fabs(rho[i] - exact);
        ++n_window;
        peak = std::max(peak, rho[i]);
        if (x[i] > xs - 0.3 && x[i] < xs - 0.1) plateau += rho[i], ++n_plateau;
    }
    f.l1_density = n_window ? l1 / static_cast<double>(n_window) / rho2 : 0;
    f.plateau_error =
        n_plateau ? std::fabs(plateau / static_cast<double>(n_plateau) / rho2 - 1) : 0;
    f.overshoot = peak / rho2 - 1;
    return f;
}

template engine::Box<1> box<1>(const ShockConfig&);
template engine::Box<2> box<2>(const ShockConfig&);
template engine::Particles<1> make_shock<1>(const ShockConfig&, double);
template engine::Particles<2> make_shock<2>(const ShockConfig&, double);
template ShockFigures measure<1>(const engine::Particles<1>&, double, const ShockConfig&);
template ShockFigures measure<2>(const engine::Particles<2>&, double, const ShockConfig&);

} // namespace apps::shock_tube
