#include "apps/common/tube.hpp"

#include "io/atomic_file.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace apps {

using engine::Field;

engine::Particles<1> make_tube_1d(const TubeConfig& cfg, int n, double hfact, bool mhd) {
    if (!(cfg.gamma > 1.0))
        throw std::invalid_argument("--gamma: " + std::to_string(cfg.gamma) +
                                    " is not allowed; an adiabatic gas needs gamma > 1");
    const double L = cfg.half_length;
    const double ratio = cfg.right.rho / cfg.left.rho;
    const int n_left = static_cast<int>(std::lround(n * L));
    const int n_right = static_cast<int>(std::lround(n * ratio * L));
    if (n <= 0 || std::fabs(n * L - static_cast<double>(n_left)) > 1e-9 || n_right < 8)
        throw std::invalid_argument("--n: " + std::to_string(n) +
                                    " must be positive, give a whole number of particles in the "
                                    "tube half-length " +
                                    std::to_string(L) + " and at least 8 in the right state");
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
