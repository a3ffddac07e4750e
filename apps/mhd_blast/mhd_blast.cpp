#include "apps/mhd_blast/mhd_blast.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace apps::mhd_blast {

using engine::Field;

double BlastConfig::b0() const {
    return std::sqrt(2 * p_out / beta);
}

engine::Box<2> box() {
    return {{-0.5, -0.5}, {0.5, 0.5}, {true, true}};
}

engine::Particles<2> make_blast(const BlastConfig& cfg, int n, double hfact) {
    if (n < 16 || n % 2 != 0)
        throw std::invalid_argument("--n: " + std::to_string(n) +
                                    " is not allowed; use an even number, at least 16");
    if (!(cfg.beta > 0)) throw std::invalid_argument("--plasma-beta must be positive");
    const std::size_t N = static_cast<std::size_t>(n) * n;
    engine::Particles<2> p(N, {Field::position, Field::velocity, Field::mass,
                               Field::smoothing_length, Field::internal_energy, Field::B});
    p.set_velocity_components(3);
    const double dx = 1.0 / n, b = cfg.b0() / std::sqrt(2.0);
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int c = 0; c < n; ++c, ++i) {
            const double x = -0.5 + (a + 0.5) * dx, y = -0.5 + (c + 0.5) * dx;
            const double P = std::hypot(x, y) < cfg.radius ? cfg.p_in : cfg.p_out;
            p.col(Field::position, 0)[i] = x;
            p.col(Field::position, 1)[i] = y;
            for (int d = 0; d < 3; ++d)
                p.col(Field::velocity, d)[i] = 0;
            p.col(Field::mass)[i] = rho0 * dx * dx;
            p.col(Field::smoothing_length)[i] = hfact * dx;
            p.col(Field::internal_energy)[i] = P / ((gamma - 1) * rho0);
            p.col(Field::B, 0)[i] = b;
            p.col(Field::B, 1)[i] = b;
            p.col(Field::B, 2)[i] = 0;
        }
    return p;
}

double asymmetry(const engine::Particles<2>& p) {
    // Bin particles on a grid of the initial spacing to find the partner of
    // each: the nearest particle to -x within the cell and its neighbours.
    const std::size_t N = p.size();
    const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(N)))));
    const double *x = p.col(Field::position, 0), *y = p.col(Field::position, 1);
    const double *rho = p.col(Field::density), *m = p.col(Field::mass);
    auto wrap = [](double v) { return v - std::floor(v + 0.5); }; // into [-0.5, 0.5)
    auto cell = [&](double v) {
        return std::clamp(static_cast<int>(std::floor((wrap(v) + 0.5) * n)), 0, n - 1);
    };
    std::unordered_map<long, std::vector<std::size_t>> grid;
    for (std::size_t i = 0; i < N; ++i)
        grid[static_cast<long>(cell(x[i])) * n + cell(y[i])].push_back(i);
    double sum = 0, mass = 0;
    for (std::size_t i = 0; i < N; ++i) {
        const double tx = wrap(-x[i]), ty = wrap(-y[i]);
        const int cx = cell(tx), cy = cell(ty);
        double best = 1e300;
        std::size_t partner = i;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy) {
                const long key = static_cast<long>((cx + dx + n) % n) * n + (cy + dy + n) % n;
                const auto it = grid.find(key);
                if (it == grid.end()) continue;
                for (const std::size_t j : it->second) {
                    const double ex = wrap(x[j] - tx), ey = wrap(y[j] - ty);
                    const double d2 = ex * ex + ey * ey;
                    if (d2 < best) best = d2, partner = j;
                }
            }
        sum += m[i] * std::fabs(rho[i] - rho[partner]) / rho[i];
        mass += m[i];
    }
    return sum / mass;
}

} // namespace apps::mhd_blast
