#include "apps/gresho/gresho.hpp"

#include "apps/common/radial.hpp"
#include "io/atomic_file.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace apps::gresho {

using engine::Field;

engine::Box<2> box() {
    return {{-0.5, -0.5}, {0.5, 0.5}, {true, true}};
}

double v_phi(double r) {
    if (r < 0.2) return 5 * r;
    if (r < 0.4) return 2 - 5 * r;
    return 0;
}

double pressure(double r) {
    if (r < 0.2) return 5 + 12.5 * r * r;
    if (r < 0.4) return 9 + 12.5 * r * r - 20 * r + 4 * std::log(5 * r);
    return 3 + 4 * std::log(2.0);
}

engine::Particles<2> make_vortex(int n, double hfact) {
    if (n < 16)
        throw std::invalid_argument("--n: " + std::to_string(n) +
                                    " is too small; use at least 16 particles per side");
    const std::size_t N = static_cast<std::size_t>(n) * n;
    engine::Particles<2> p(N, {Field::position, Field::velocity, Field::mass,
                               Field::smoothing_length, Field::internal_energy});
    const double dx = 1.0 / n;
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b, ++i) {
            const double x = -0.5 + (a + 0.5) * dx, y = -0.5 + (b + 0.5) * dx;
            const double r = std::hypot(x, y), v = v_phi(r);
            p.col(Field::position, 0)[i] = x;
            p.col(Field::position, 1)[i] = y;
            p.col(Field::velocity, 0)[i] = -v * y / r;
            p.col(Field::velocity, 1)[i] = v * x / r;
            p.col(Field::mass)[i] = rho0 * dx * dx;
            p.col(Field::smoothing_length)[i] = hfact * dx;
            p.col(Field::internal_energy)[i] = pressure(r) / ((gamma - 1) * rho0);
        }
    return p;
}

namespace {
double measured_vphi(const engine::Particles<2>& p, std::size_t i, double r) {
    const double x = p.col(Field::position, 0)[i], y = p.col(Field::position, 1)[i];
    return (x * p.col(Field::velocity, 1)[i] - y * p.col(Field::velocity, 0)[i]) / r;
}
} // namespace

double l1_vphi(const engine::Particles<2>& p) {
    const double* m = p.col(Field::mass);
    double sum = 0, mass = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = radius_of<2>(p, i);
        if (!(r < 0.5) || r == 0) continue;
        sum += m[i] * std::fabs(measured_vphi(p, i, r) - v_phi(r));
        mass += m[i];
    }
    return sum / mass;
}

void write_profile(const std::string& dir, const engine::Particles<2>& p) {
    std::ostringstream os;
    os.precision(8);
    os << "r,v_phi,P\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = radius_of<2>(p, i);
        os << r << ',' << (r > 0 ? measured_vphi(p, i, r) : 0.0) << ',' << p.col(Field::pressure)[i]
           << '\n';
    }
    io::write_text_atomic(dir + "/profile.csv", os.str());
    std::ostringstream ex;
    ex.precision(10);
    ex << "r,v_phi,P\n";
    for (int k = 0; k <= 700; ++k) {
        const double r = 0.7071 * k / 700.0;
        ex << r << ',' << v_phi(r) << ',' << pressure(std::max(r, 1e-9)) << '\n';
    }
    io::write_text_atomic(dir + "/exact.csv", ex.str());
}

} // namespace apps::gresho
