#include "apps/common/tube.hpp"
#include "apps/common/validators.hpp"

#include "io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace apps {

using engine::Field;

namespace {
std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}
bool whole(double x) {
    return std::fabs(x - std::round(x)) <= 1e-9 * std::max(1.0, std::fabs(x));
}
} // namespace

TubeFit tube_fit(const TubeConfig& cfg, long long n) {
    const double L = cfg.half_length;
    const double left = static_cast<double>(n) * L;
    const double right = static_cast<double>(n) * cfg.right.rho / cfg.left.rho * L;
    TubeFit f;
    f.ok =
        n > 0 && whole(left) && whole(right) && std::round(right) >= 8 && right < 2e9 && left < 2e9;
    if (f.ok) {
        f.n_left = static_cast<int>(std::lround(left));
        f.n_right = static_cast<int>(std::lround(right));
    }
    return f;
}

std::vector<int> valid_tube_n(const TubeConfig& cfg, int n) {
    std::vector<int> out;
    for (int k = n - 1; k > 0 && n - k < 100000; --k)
        if (tube_fit(cfg, k).ok) {
            out.push_back(k);
            break;
        }
    for (long long k = n + 1; k - n < 100000 && k < 1000000000; ++k)
        if (tube_fit(cfg, k).ok) {
            out.push_back(static_cast<int>(k));
            break;
        }
    return out;
}

void check_tube_n(const TubeConfig& cfg, int n) {
    const double L = cfg.half_length;
    const double ratio = cfg.right.rho / cfg.left.rho;
    if (!tube_fit(cfg, n).ok) {
        std::string near;
        for (const int k : valid_tube_n(cfg, n))
            near += (near.empty() ? "" : " or ") + std::to_string(k);
        throw std::invalid_argument(
            "--n: " + std::to_string(n) + " gives " + number(n * L) + " particles in the left " +
            "half-length " + number(L) + " and " + number(n * ratio * L) +
            " in the right (rho_R / rho_L = " + number(ratio) + "); both must be whole numbers " +
            "(equal masses, exact densities) and the right at least 8" +
            (near.empty() ? std::string() : "; nearest valid --n: " + near));
    }
}

engine::Particles<1> make_tube_1d(const TubeConfig& cfg, int n, double hfact, bool mhd) {
    if (!(cfg.gamma > 1.0))
        throw std::invalid_argument("--gamma: " + short_number(cfg.gamma) +
                                    " is not allowed; an adiabatic gas needs gamma > 1");
    check_tube_n(cfg, n);
    const double L = cfg.half_length;
    const auto fit = tube_fit(cfg, n);
    const int n_left = fit.n_left, n_right = fit.n_right;
    const double m = cfg.left.rho * L / static_cast<double>(n_left);
    std::vector<double> x;
    x.reserve(static_cast<std::size_t>(n_left + n_right));
    for (int k = 0; k < n_left; ++k)
        x.push_back(-L + (k + 0.5) * L / n_left);
    for (int k = 0; k < n_right; ++k)
        x.push_back((k + 0.5) * L / n_right);
    const double rho_right = m * static_cast<double>(n_right) / L; // exact lattice density
    engine::FieldSet fields{Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                            Field::internal_energy};
    if (mhd) fields.set(Field::B);
    engine::Particles<1> p(x.size(), fields);
    if (mhd) p.set_velocity_components(3);
    for (std::size_t i = 0; i < x.size(); ++i) {
        const bool left = x[i] < 0.0;
        const TubeState& s = left ? cfg.left : cfg.right;
        const double rho = left ? cfg.left.rho : rho_right;
        p.col(Field::position)[i] = x[i];
        p.col(Field::mass)[i] = m;
        p.col(Field::internal_energy)[i] = s.P / ((cfg.gamma - 1.0) * rho);
        p.col(Field::smoothing_length)[i] = hfact * m / rho;
        for (int c = 0; c < p.velocity_components(); ++c)
            p.col(Field::velocity, c)[i] = s.v[c];
        if (mhd)
            for (int c = 0; c < 3; ++c)
                p.col(Field::B, c)[i] = s.B[c];
    }
    return p;
}

Plateau plateau_mean(const engine::Particles<1>& p, Field f, int component, double x0, double x1) {
    Plateau r{x0, x1};
    const double* x = p.col(Field::position);
    const double* y = p.col(f, component);
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (x[i] >= x0 && x[i] <= x1) s += y[i], ++r.count;
    r.mean = r.count ? s / static_cast<double>(r.count) : std::nan("");
    return r;
}

void write_tube_csv(const std::string& path, const engine::Particles<1>& p,
                    const std::vector<std::pair<std::string, std::pair<Field, int>>>& cols) {
    std::ostringstream os;
    os.precision(10);
    os << "x";
    for (const auto& c : cols)
        os << "," << c.first;
    os << "\n";
    const double* x = p.col(Field::position);
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (x[i] < -0.5 || x[i] > 0.5) continue;
        os << x[i];
        for (const auto& c : cols)
            os << "," << p.col(c.second.first, c.second.second)[i];
        os << "\n";
    }
    io::write_text_atomic(path, os.str());
}

} // namespace apps
