#include "apps/pairing/pairing.hpp"

#include "physics/random.hpp"

#include <stdexcept>
#include <string>

namespace apps::pairing {

using engine::Field;

engine::Box<3> box() {
    return {{0, 0, 0}, {1, 1, 1}, {true, true, true}};
}

engine::Particles<3> make_perturbed_lattice(int n, double hfact, double amplitude,
                                            std::uint64_t seed) {
    if (n < 8)
        throw std::invalid_argument("--n: " + std::to_string(n) +
                                    " is too small; use at least 8 particles per side");
    if (!(amplitude >= 0 && amplitude < 1))
        throw std::invalid_argument("--perturbation: " + std::to_string(amplitude) +
                                    " is not in [0, 1) lattice spacings");
    const std::size_t N = static_cast<std::size_t>(n) * n * n;
    engine::Particles<3> p(N, {Field::position, Field::velocity, Field::mass,
                               Field::smoothing_length, Field::internal_energy});
    physics::Random rng(seed);
    const double dx = 1.0 / n;
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < n; ++c, ++i) {
                const int site[3] = {a, b, c};
                for (int d = 0; d < 3; ++d) {
                    const double shift = amplitude * (rng.uniform_open_zero() - 0.5);
                    p.col(Field::position, d)[i] = (site[d] + 0.5 + shift) * dx;
                    p.col(Field::velocity, d)[i] = 0;
                }
                p.col(Field::mass)[i] = rho0 * dx * dx * dx;
                p.col(Field::smoothing_length)[i] = hfact * dx;
                p.col(Field::internal_energy)[i] = pressure / ((gamma - 1) * rho0);
            }
    return p;
}

} // namespace apps::pairing
