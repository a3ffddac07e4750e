#include "apps/kelvin_helmholtz/kelvin_helmholtz.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <variant>
#include <vector>

namespace apps::kelvin_helmholtz {

using engine::Field;
namespace {
constexpr double pi = std::numbers::pi;
constexpr double rho_m = (rho1 - rho2) / 2, U_m = (U1 - U2) / 2;
constexpr int min_row = 5; // so that sum_i sin^2(4 pi x_i) over a row is exactly N_k / 2

// McNally et al. (2012) eq. 1-4: the same shape for rho and v_x.
double profile(double y, double a1, double a2, double am) {
    y -= std::floor(y);
    if (y < 0.25) return a1 - am * std::exp((y - 0.25) / ramp);
    if (y < 0.5) return a2 + am * std::exp((0.25 - y) / ramp);
    if (y < 0.75) return a2 + am * std::exp((y - 0.75) / ramp);
    return a1 - am * std::exp((0.75 - y) / ramp);
}

struct Row {
    double y, dy; // centre and thickness
    int count;
};

// Rows from y = 0 upwards, each as thick as its N_k particles of mass m need
// for rho at its centre: dy = N m / rho(y_edge + dy/2), solved by fixed-point
// iteration (it contracts: |d/d(dy)| = dy |rho'| / (2 rho) ~ 0.1 at n = 64).
// Marches `rows` rows, or (rows = 0) until the edge nearest y = 1/2.
std::vector<Row> march(double m, std::size_t rows) {
    std::vector<Row> out;
    double edge = 0;
    while (rows ? out.size() < rows : edge < 0.5) {
        double dy = std::sqrt(m / density(edge));
        const int count = std::max(
            min_row, static_cast<int>(std::lround(std::sqrt(density(edge + 0.5 * dy) / m))));
        for (int it = 0; it < 100; ++it) {
            const double next = count * m / density(edge + 0.5 * dy);
            const bool done = std::fabs(next - dy) < 1e-15 * dy;
            dy = next;
            if (done) break;
        }
        if (!rows && edge + dy > 0.5 && edge + dy - 0.5 > 0.5 - edge && !out.empty()) break;
        out.push_back({edge + 0.5 * dy, dy, count});
        edge += dy;
    }
    return out;
}

double top(const std::vector<Row>& rows) {
    return rows.back().y + 0.5 * rows.back().dy;
}
} // namespace

engine::Box<2> box() {
    return {{0.0, 0.0}, {1.0, 1.0}, {true, true}};
}

double density(double y) {
    return profile(y, rho1, rho2, rho_m);
}
double velocity_x(double y) {
    return profile(y, U1, U2, U_m);
}
double velocity_y(double x) {
    return seed_amplitude * std::sin(4 * pi * x);
}
double mean_density() {
    return 0.5 * (rho1 + rho2);
}

engine::Particles<2> make_layers(int n, double hfact, std::optional<double> bx) {
    if (n < 16)
        throw std::invalid_argument("--n: " + std::to_string(n) +
                                    " is too small; use at least 16 particles across");
    // The lower half [0, 1/2) is marched and mirrored to (1/2, 1): the profile
    // is symmetric, rho(1 - y) = rho(y), and the row count comes out even, so
    // the half-spacing offsets alternate across y = 1/2 and y = 0 as well.
    // Close the half exactly at y = 1/2: rescale m with the row count fixed
    // (the rows' thickness goes as sqrt(m)), then stretch the last sliver away
    // (y and m together, so N m / dy is unchanged).
    double m = rho1 / (static_cast<double>(n) * n);
    auto rows = march(m, 0);
    for (int it = 0; it < 20 && std::fabs(top(rows) - 0.5) > 1e-14; ++it) {
        m *= std::pow(0.5 / top(rows), 2);
        rows = march(m, rows.size());
    }
    const double stretch = 0.5 / top(rows);
    m *= stretch;
    for (auto& r : rows) {
        r.y *= stretch;
        r.dy *= stretch;
    }
    const std::size_t half = rows.size();
    for (std::size_t k = half; k-- > 0;)
        rows.push_back({1.0 - rows[k].y, rows[k].dy, rows[k].count});

    std::size_t N = 0;
    for (const auto& r : rows)
        N += static_cast<std::size_t>(r.count);
    engine::FieldSet fields{Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                            Field::internal_energy};
    if (bx) fields.set(Field::B);
    engine::Particles<2> p(N, fields);
    if (bx) p.set_velocity_components(3);
    std::size_t i = 0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const Row& r = rows[k];
        const double offset = k % 2 ? 0.75 : 0.25;
        const double rho = density(r.y), h = hfact * std::sqrt(m / rho);
        for (int a = 0; a < r.count; ++a, ++i) {
            const double x = (a + offset) / r.count;
            p.col(Field::position, 0)[i] = x;
            p.col(Field::position, 1)[i] = r.y;
            p.col(Field::velocity, 0)[i] = velocity_x(r.y);
            p.col(Field::velocity, 1)[i] = velocity_y(x);
            p.col(Field::mass)[i] = m;
            p.col(Field::smoothing_length)[i] = h;
            p.col(Field::internal_energy)[i] = pressure / ((gamma - 1.0) * rho);
            if (bx) p.col(Field::B, 0)[i] = *bx;
        }
    }
    return p;
}

void equalise_pressure(engine::Particles<2>& p, const engine::Scene<2>& scene) {
    const double g = std::get<engine::Adiabatic>(scene.eos).gamma;
    engine::Simulation<2> probe(scene, p);
    probe.initialise();
    // The engine sorts its particles: match by id.
    std::unordered_map<engine::ParticleId, std::size_t> by_id;
    for (std::size_t k = 0; k < p.size(); ++k)
        by_id[p.ids()[k]] = k;
    const auto& q = probe.particles();
    const double* rho = q.col(Field::density);
    double* u = p.col(Field::internal_energy);
    for (std::size_t i = 0; i < q.size(); ++i)
        u[by_id.at(q.ids()[i])] = pressure / ((g - 1.0) * rho[i]);
}

double mode_amplitude(const engine::Particles<2>& p) {
    const double *x = p.col(Field::position, 0), *y = p.col(Field::position, 1);
    const double *vy = p.col(Field::velocity, 1), *m = p.col(Field::mass),
                 *rho = p.col(Field::density);
    double s = 0, c = 0, d = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!(rho[i] > 0))
            throw std::logic_error("mode_amplitude needs the summation density (call it after "
                                   "Simulation::initialise())");
        const double yi = y[i] - std::floor(y[i]);
        const double w = yi < 0.5 ? std::exp(-4 * pi * std::fabs(yi - 0.25))
                                  : std::exp(-4 * pi * std::fabs((1 - yi) - 0.25));
        // SPH quadrature of McNally et al.'s volume integrals: dV -> V_i = m_i / rho_i.
        const double wV = w * m[i] / rho[i];
        s += wV * vy[i] * std::sin(4 * pi * x[i]);
        c += wV * vy[i] * std::cos(4 * pi * x[i]);
        d += wV;
    }
    return 2 * std::sqrt((s / d) * (s / d) + (c / d) * (c / d));
}

} // namespace apps::kelvin_helmholtz
