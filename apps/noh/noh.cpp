#include "apps/noh/noh.hpp"

#include "apps/common/radial.hpp"
#include "io/atomic_file.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace apps::noh {

using engine::Field;

engine::Box<2> box(const NohConfig& cfg) {
    const double L = 1.1 * cfg.radius;
    return {{-L, -L}, {L, L}, {false, false}};
}

double exact_density(double r, double t) {
    return r < shock_speed * t ? post_shock_density : rho0 * (1.0 + t / r);
}

engine::Particles<2> make_disc(const NohConfig& cfg, double hfact) {
    if (cfg.n < 10)
        throw std::invalid_argument("--n: " + std::to_string(cfg.n) +
                                    " is too small; use at least 10 particles per unit length");
    const double dx = 1.0 / cfg.n;
    const int half = static_cast<int>(std::ceil(cfg.radius / dx));
    std::vector<std::array<double, 2>> sites;
    for (int a = -half; a < half; ++a)
        for (int b = -half; b < half; ++b) {
            const double x = (a + 0.5) * dx, y = (b + 0.5) * dx;
            if (x * x + y * y < cfg.radius * cfg.radius) sites.push_back({x, y});
        }
    engine::FieldSet fields{Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                            Field::internal_energy};
    if (cfg.bx) fields.set(Field::B);
    engine::Particles<2> p(sites.size(), fields);
    if (cfg.bx) p.set_velocity_components(3);
    for (std::size_t i = 0; i < sites.size(); ++i) {
        const auto [x, y] = sites[i];
        const double r = std::hypot(x, y);
        p.col(Field::position, 0)[i] = x;
        p.col(Field::position, 1)[i] = y;
        p.col(Field::velocity, 0)[i] = -x / r;
        p.col(Field::velocity, 1)[i] = -y / r;
        if (cfg.bx) {
            p.col(Field::velocity, 2)[i] = 0;
            p.col(Field::B, 0)[i] = *cfg.bx;
            p.col(Field::B, 1)[i] = 0;
            p.col(Field::B, 2)[i] = 0;
        }
        p.col(Field::mass)[i] = rho0 * dx * dx;
        p.col(Field::smoothing_length)[i] = hfact * dx;
        p.col(Field::internal_energy)[i] = cfg.u0;
    }
    return p;
}

ImplosionFigures measure(const engine::Particles<2>& p, double t, const NohConfig& cfg) {
    const double* rho = p.col(Field::density);
    const double* m = p.col(Field::mass);
    ImplosionFigures f;
    f.shock_radius_exact = shock_speed * t;
    const double Rs = f.shock_radius_exact;
    const double edge = cfg.radius - t; // the free edge has fallen in this far
    const double width = 0.5 / cfg.n;
    const auto bins =
        radial_bins<2>(p, width, std::max(edge, width), [&](std::size_t i) { return rho[i]; });
    const double threshold = 0.5 * (post_shock_density + rho0 * 4.0);
    for (std::size_t k = 0; k < bins.value.size(); ++k)
        if (bins.mass[k] > 0 && bins.value[k] >= threshold) f.shock_radius = bins.radius[k];
    for (std::size_t k = 0; k < bins.value.size(); ++k)
        if (bins.mass[k] > 0 && bins.value[k] >= 0.9 * post_shock_density) {
            f.dip_width = bins.radius[k];
            break;
        }
    double post = 0, post_m = 0, pre = 0, pre_m = 0, centre = 0, centre_m = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = radius_of<2>(p, i);
        if (r > 0.5 * Rs && r < 0.8 * Rs) post += m[i] * rho[i], post_m += m[i];
        if (r < 0.25 * Rs) centre += m[i] * rho[i], centre_m += m[i];
        if (r > 1.25 * Rs && r < edge - 4.0 / cfg.n)
            pre += m[i] * std::fabs(rho[i] / exact_density(r, t) - 1), pre_m += m[i];
    }
    f.post_shock_density = post_m > 0 ? post / post_m : 0;
    f.centre_density = centre_m > 0 ? centre / centre_m : 0;
    f.pre_shock_error = pre_m > 0 ? pre / pre_m : 0;
    return f;
}

void write_profile(const std::string& dir, const engine::Particles<2>& p, double t,
                   const NohConfig& cfg) {
    std::ostringstream os;
    os.precision(8);
    os << "r,rho,P,v_r\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = radius_of<2>(p, i);
        double vr = 0;
        for (int d = 0; d < 2; ++d)
            vr += p.col(Field::velocity, d)[i] * p.col(Field::position, d)[i];
        os << r << ',' << p.col(Field::density)[i] << ',' << p.col(Field::pressure)[i] << ','
           << (r > 0 ? vr / r : 0.0) << '\n';
    }
    io::write_text_atomic(dir + "/profile.csv", os.str());
    std::ostringstream ex;
    ex.precision(10);
    ex << "r,rho\n";
    const double Rs = shock_speed * t, edge = cfg.radius - t;
    ex << 0.0 << ',' << post_shock_density << '\n' << Rs << ',' << post_shock_density << '\n';
    for (int k = 0; k <= 400; ++k) {
        const double r = Rs + (edge - Rs) * k / 400.0;
        ex << r << ',' << exact_density(r * (1 + 1e-12), t) << '\n';
    }
    io::write_text_atomic(dir + "/exact.csv", ex.str());
}

} // namespace apps::noh
