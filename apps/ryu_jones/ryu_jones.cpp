#include "apps/ryu_jones/ryu_jones.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace apps::ryu_jones {

Case make_case(const std::string& name) {
    const double s = 1.0 / std::sqrt(4.0 * std::numbers::pi);
    Case c;
    c.name = name;
    c.tube.gamma = 5.0 / 3.0;
    c.tube.half_length = 2.0; // fast waves: keep the seam's waves out of [-0.5, 0.5]
    auto state = [](double rho, double P, std::array<double, 3> v, std::array<double, 3> B) {
        return TubeState{rho, P, v, B};
    };
    if (name == "1a") {
        c.tube.left = state(1.0, 20.0, {10, 0, 0}, {5 * s, 5 * s, 0});
        c.tube.right = state(1.0, 1.0, {-10, 0, 0}, {5 * s, 5 * s, 0});
        c.t_end = 0.08;
        c.waves = "fast shocks, slow shocks and a contact";
    } else if (name == "1b") {
        c.tube.left = state(1.0, 1.0, {0, 0, 0}, {3 * s, 5 * s, 0});
        c.tube.right = state(0.1, 10.0, {0, 0, 0}, {3 * s, 2 * s, 0});
        c.t_end = 0.03;
        c.waves = "fast and slow rarefactions and shocks, contact";
    } else if (name == "2a") {
        c.tube.left = state(1.08, 0.95, {1.2, 0.01, 0.5}, {2 * s, 3.6 * s, 2 * s});
        c.tube.right = state(1.0, 1.0, {0, 0, 0}, {2 * s, 4 * s, 2 * s});
        c.t_end = 0.2;
        c.waves = "seven waves: two fast shocks, two rotational discontinuities, two slow shocks, "
                  "a contact";
    } else if (name == "2b") {
        c.tube.left = state(1.0, 1.0, {0, 0, 0}, {2 * s, 6 * s, 0});
        c.tube.right = state(0.1, 10.0, {0, 2, 1}, {2 * s, 1 * s, 0});
        c.t_end = 0.035;
        c.waves = "fast and slow rarefactions, rotational discontinuities, slow shock, contact";
    } else {
        throw std::invalid_argument("--case: unknown case '" + name + "'; allowed: 1a, 1b, 2a, 2b");
    }
    return c;
}

} // namespace apps::ryu_jones
