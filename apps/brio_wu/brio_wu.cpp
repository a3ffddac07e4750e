#include "apps/brio_wu/brio_wu.hpp"

#include <cmath>

namespace apps::brio_wu {

using engine::Field;

TubeConfig config() {
    TubeConfig cfg;
    cfg.gamma = 2.0;
    cfg.left = {1.0, 1.0, {0, 0, 0}, {0.75, 1.0, 0.0}};
    cfg.right = {0.125, 0.1, {0, 0, 0}, {0.75, -1.0, 0.0}};
    return cfg;
}

std::vector<PlateauCheck> plateau_checks() {
    // Windows sit inside each plateau, a few smoothing lengths from its edges
    // (docs/references.md: fast rarefaction -0.18..-0.08, compound wave ~-0.03,
    // contact 0.06, slow shock 0.147, right fast rarefaction beyond ~0.28).
    return {
        {"rho after fast rarefaction", Field::density, 0, -0.075, -0.045, 0.676},
        {"P after fast rarefaction", Field::pressure, 0, -0.075, -0.045, 0.447},
        {"vx after fast rarefaction", Field::velocity, 0, -0.075, -0.045, 0.637},
        {"rho left of contact", Field::density, 0, 0.00, 0.045, 0.696},
        {"P around contact", Field::pressure, 0, 0.00, 0.13, 0.516},
        {"vx around contact", Field::velocity, 0, 0.00, 0.13, 0.600},
        {"vy around contact", Field::velocity, 1, 0.00, 0.13, -1.584},
        {"rho right of contact", Field::density, 0, 0.075, 0.13, 0.235},
        {"rho after slow shock", Field::density, 0, 0.17, 0.24, 0.117},
        {"P after slow shock", Field::pressure, 0, 0.17, 0.24, 0.0876},
    };
}

nlohmann::json measure_plateaus(const engine::Particles<1>& p) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& c : plateau_checks()) {
        const auto m = plateau_mean(p, c.field, c.component, c.x0, c.x1);
        out.push_back({{"name", c.name},
                       {"x0", c.x0},
                       {"x1", c.x1},
                       {"measured", m.mean},
                       {"reference", c.expected},
                       {"relative_error", std::fabs(m.mean - c.expected) / std::fabs(c.expected)},
                       {"particles", m.count}});
    }
    return out;
}

} // namespace apps::brio_wu
