#include "apps/sod/sod.hpp"

#include "apps/common/tube.hpp"
#include "apps/common/validators.hpp"
#include "io/atomic_file.hpp"
#include "physics/exact/riemann.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace apps::sod {
namespace {

using engine::Field;

physics::exact::RiemannSolver exact_solver(const SodConfig& cfg) {
    return {{cfg.rho_left, 0.0, cfg.p_left}, {cfg.rho_right, 0.0, cfg.p_right}, cfg.gamma};
}

void check(const SodConfig& cfg, int multiple) {
    if (!(cfg.gamma > 1.0))
        throw std::invalid_argument("--gamma: " + short_number(cfg.gamma) +
                                    " is not allowed; an adiabatic gas needs gamma > 1");
    if (cfg.n <= 0 || cfg.n % multiple != 0)
        throw std::invalid_argument("--n: " + std::to_string(cfg.n) +
                                    " must be a positive multiple of " + std::to_string(multiple) +
                                    " (equal-mass particles on both sides)");
}

// Ratio of left to right particle spacing for equal masses.
int spacing_ratio(const SodConfig& cfg, int dim) {
    const double r = std::pow(cfg.rho_left / cfg.rho_right, 1.0 / dim);
    const int k = static_cast<int>(std::lround(r));
    if (std::fabs(r - k) > 1e-9)
        throw std::invalid_argument("the density ratio must be a perfect power of the dimension");
    return k;
}

template <int Dim>
void fill_thermal(engine::Particles<Dim>& p, const SodConfig& cfg, double hfact, double m) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.col(Field::position, 0)[i];
        const bool left = x < 0.0 || x >= 1.0;
        const double rho = left ? cfg.rho_left : cfg.rho_right;
        const double P = left ? cfg.p_left : cfg.p_right;
        p.col(Field::mass)[i] = m;
        p.col(Field::internal_energy)[i] = P / ((cfg.gamma - 1.0) * rho);
        p.col(Field::smoothing_length)[i] = hfact * std::pow(m / rho, 1.0 / Dim);
    }
}

const engine::FieldSet initial_fields{Field::position, Field::velocity, Field::mass,
                                      Field::smoothing_length, Field::internal_energy};

} // namespace

template <>
engine::Box<1> tube_box<1>(const SodConfig&) {
    return tube_box_1d();
}

template <>
engine::Box<3> tube_box<3>(const SodConfig& cfg) {
    // Cross-section of 16 left-state lattice cells (8 right-state cells).
    const double w = 16.0 / cfg.n;
    return {{-0.5, 0.0, 0.0}, {1.5, w, w}, {true, true, true}};
}

engine::Particles<1> make_tube_1d(const SodConfig& cfg, double hfact) {
    TubeConfig tube;
    tube.left = {cfg.rho_left, cfg.p_left, {}, {}};
    tube.right = {cfg.rho_right, cfg.p_right, {}, {}};
    tube.gamma = cfg.gamma;
    return apps::make_tube_1d(tube, cfg.n, hfact, false);
}

engine::Particles<3> make_tube_3d(const SodConfig& cfg, double hfact) {
    const int ratio = spacing_ratio(cfg, 3);
    check(cfg, 2 * ratio);
    const double dx = 1.0 / cfg.n, m = cfg.rho_left * dx * dx * dx;
    const int cross = 16;
    std::vector<std::array<double, 3>> pos;
    auto lattice = [&](double x0, double length, double spacing, int ny) {
        const int nx = static_cast<int>(std::lround(length / spacing));
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j)
                for (int k = 0; k < ny; ++k)
                    pos.push_back(
                        {x0 + (i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing});
    };
    lattice(-0.5, 0.5, dx, cross);
    lattice(0.0, 1.0, dx * ratio, cross / ratio);
    lattice(1.0, 0.5, dx, cross);
    engine::Particles<3> p(pos.size(), initial_fields);
    for (std::size_t i = 0; i < pos.size(); ++i)
        for (int d = 0; d < 3; ++d)
            p.col(Field::position, d)[i] = pos[i][d];
    fill_thermal(p, cfg, hfact, m);
    return p;
}

template <int Dim>
SodErrors l1_errors(const engine::Simulation<Dim>& sim, const SodConfig& cfg) {
    const auto solver = exact_solver(cfg);
    const auto& p = sim.particles();
    SodErrors e;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.col(Field::position, 0)[i];
        if (x < -0.5 || x > 0.5) continue;
        const auto w = solver.at(x, sim.time());
        const double u_exact = w.p / ((cfg.gamma - 1.0) * w.rho);
        e.rho += std::fabs(p.col(Field::density)[i] - w.rho);
        e.vx += std::fabs(p.col(Field::velocity, 0)[i] - w.u);
        e.P += std::fabs(p.col(Field::pressure)[i] - w.p);
        e.u += std::fabs(p.col(Field::internal_energy)[i] - u_exact);
        ++e.particles;
    }
    const double inv = e.particles ? 1.0 / static_cast<double>(e.particles) : 0.0;
    e.rho *= inv;
    e.vx *= inv;
    e.P *= inv;
    e.u *= inv;
    return e;
}

template <int Dim>
void write_profiles(const std::string& dir, const engine::Simulation<Dim>& sim,
                    const SodConfig& cfg) {
    const auto& p = sim.particles();
    std::ostringstream part;
    part.precision(10);
    const bool conduction = p.has(Field::alpha_cond);
    part << "x,rho,vx,P,u,alpha" << (conduction ? ",alpha_u\n" : "\n");
    for (std::size_t i = 0; i < p.size(); ++i) {
        part << p.col(Field::position, 0)[i] << ',' << p.col(Field::density)[i] << ','
             << p.col(Field::velocity, 0)[i] << ',' << p.col(Field::pressure)[i] << ','
             << p.col(Field::internal_energy)[i] << ',' << p.col(Field::alpha_visc)[i];
        if (conduction) part << ',' << p.col(Field::alpha_cond)[i];
        part << '\n';
    }
    io::write_text_atomic(dir + "/profiles.csv", part.str());
    const auto solver = exact_solver(cfg);
    std::ostringstream ex;
    ex.precision(10);
    ex << "x,rho,vx,P,u\n";
    const int samples = 4001;
    for (int k = 0; k < samples; ++k) {
        const double x = -0.5 + 1.0 * k / (samples - 1); // the comparison window
        const auto w = solver.at(x, sim.time());
        ex << x << ',' << w.rho << ',' << w.u << ',' << w.p << ','
           << w.p / ((cfg.gamma - 1.0) * w.rho) << '\n';
    }
    io::write_text_atomic(dir + "/exact.csv", ex.str());
}

template SodErrors l1_errors<1>(const engine::Simulation<1>&, const SodConfig&);
template SodErrors l1_errors<3>(const engine::Simulation<3>&, const SodConfig&);
template void write_profiles<1>(const std::string&, const engine::Simulation<1>&, const SodConfig&);
template void write_profiles<3>(const std::string&, const engine::Simulation<3>&, const SodConfig&);

} // namespace apps::sod
