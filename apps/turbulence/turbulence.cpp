#include "apps/turbulence/turbulence.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace apps::turbulence {

using engine::Field;

namespace {
// Tuned on 32^3 runs (cd10 viscosity, tp13 resistivity): a coefficient of 2
// gave an rms Mach number of 8.05 at 2 T, still rising slowly; with v^2 ~ a l
// the Mach number goes as the square root of the acceleration, so 2 (10 / 8.5)^2
// = 2.8 aims at 10. docs/results/turbulence.md has what it reaches.
constexpr double drive_coefficient = 2.8;
} // namespace

engine::Box<3> box() {
    const double h = 0.5 * box_length;
    return {{-h, -h, -h}, {h, h, h}, {true, true, true}};
}

double turnover_time(double mach, double sound_speed) {
    return box_length / (2.0 * mach * sound_speed);
}

double default_rms_acceleration(double mach, double sound_speed) {
    return drive_coefficient * mach * mach * sound_speed * sound_speed / box_length;
}

physics::ForcingConfig forcing_for(double mach, double sound_speed) {
    physics::ForcingConfig cfg;
    cfg.box_length = box_length;
    cfg.correlation_time = turnover_time(mach, sound_speed);
    cfg.rms_acceleration = default_rms_acceleration(mach, sound_speed);
    cfg.solenoidal_weight = 1.0;
    cfg.update_interval = cfg.correlation_time / 20.0;
    return cfg;
}

engine::Particles<3> make_lattice(int n, double hfact, std::optional<double> b0) {
    if (n < 8)
        throw std::invalid_argument("--n: " + std::to_string(n) +
                                    " is too small; use at least 8 particles per side");
    const std::size_t N = static_cast<std::size_t>(n) * n * n;
    engine::FieldSet fields{Field::position, Field::velocity, Field::mass, Field::smoothing_length};
    if (b0) fields.set(Field::B);
    engine::Particles<3> p(N, fields);
    const double dx = box_length / n, m = rho0 * dx * dx * dx, lo = -0.5 * box_length;
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < n; ++c, ++i) {
                p.col(Field::position, 0)[i] = lo + (a + 0.5) * dx;
                p.col(Field::position, 1)[i] = lo + (b + 0.5) * dx;
                p.col(Field::position, 2)[i] = lo + (c + 0.5) * dx;
                for (int d = 0; d < 3; ++d)
                    p.col(Field::velocity, d)[i] = 0;
                p.col(Field::mass)[i] = m;
                p.col(Field::smoothing_length)[i] = hfact * dx;
                if (b0) {
                    p.col(Field::B, 0)[i] = 0;
                    p.col(Field::B, 1)[i] = 0;
                    p.col(Field::B, 2)[i] = *b0;
                }
            }
    return p;
}

FlowStatistics flow_statistics(const engine::Particles<3>& p, double sound_speed) {
    const double* m = p.col(Field::mass);
    const double* rho = p.col(Field::density);
    double mass = 0, volume = 0, mv2 = 0, vv2 = 0;
    double momentum[3] = {0, 0, 0};
    FlowStatistics s;
    for (std::size_t i = 0; i < p.size(); ++i) {
        double v2 = 0;
        for (int d = 0; d < 3; ++d) {
            const double v = p.col(Field::velocity, d)[i];
            v2 += v * v;
            momentum[d] += m[i] * v;
        }
        mass += m[i];
        mv2 += m[i] * v2;
        volume += m[i] / rho[i];
        vv2 += m[i] / rho[i] * v2;
        s.density_max = std::max(s.density_max, rho[i]);
    }
    s.mach_rms_mass = std::sqrt(mv2 / mass) / sound_speed;
    s.mach_rms_volume = std::sqrt(vv2 / volume) / sound_speed;
    s.momentum = std::sqrt(momentum[0] * momentum[0] + momentum[1] * momentum[1] +
                           momentum[2] * momentum[2]);
    return s;
}

double mean_alpha_b_in_densest(const engine::Particles<3>& p, double fraction) {
    if (!p.has(Field::alpha_B) || p.size() == 0) return 0;
    const double* rho = p.col(Field::density);
    const double* alpha = p.col(Field::alpha_B);
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    const auto count = std::max<std::size_t>(
        1, static_cast<std::size_t>(fraction * static_cast<double>(p.size())));
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count),
                      order.end(), [&](std::size_t a, std::size_t b) { return rho[a] > rho[b]; });
    double sum = 0;
    for (std::size_t k = 0; k < count; ++k)
        sum += alpha[order[k]];
    return sum / static_cast<double>(count);
}

std::optional<GrowthFit> fit_growth(const std::vector<std::pair<double, double>>& ratio_of_time,
                                    double turnover, double t_start, double saturation) {
    // A run can level off far below `saturation` (resistivity that grows with
    // |B| stops it): the exponential phase also ends a decade below the peak.
    double peak = 0;
    for (const auto& [t, ratio] : ratio_of_time)
        if (t / turnover >= t_start) peak = std::max(peak, ratio);
    const double level = std::min(saturation, 0.1 * peak);
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    GrowthFit fit;
    fit.t_start = t_start;
    for (const auto& [t, ratio] : ratio_of_time) {
        const double x = t / turnover;
        if (x < t_start || !(ratio > 0)) continue;
        const double y = std::log(ratio);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        ++fit.samples;
        fit.t_end = x;
        if (ratio > level) break;
    }
    const double n = static_cast<double>(fit.samples);
    const double denominator = n * sxx - sx * sx;
    if (fit.samples < 3 || !(denominator > 0)) return std::nullopt;
    fit.rate = (n * sxy - sx * sy) / denominator;
    fit.log_amplitude = (sy - fit.rate * sx) / n;
    return fit;
}

} // namespace apps::turbulence
