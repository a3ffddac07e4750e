// Brio & Wu (1988) MHD shock tube (docs/references.md): gamma = 2, B_x = 0.75,
// left (rho, P, B_y) = (1, 1, 1), right (0.125, 0.1, -1), t = 0.1.
#pragma once

#include "apps/common/tube.hpp"
#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

namespace apps::brio_wu {

TubeConfig config();

// Reference plateau states at t = 0.1 read off published solutions
// (docs/references.md), and the x window where each is measured.
struct PlateauCheck {
    std::string name;
    engine::Field field;
    int component;
    double x0, x1, expected;
};
std::vector<PlateauCheck> plateau_checks();

// Measured plateau means and their relative errors, as JSON for summary.json.
nlohmann::json measure_plateaus(const engine::Particles<1>& p);

} // namespace apps::brio_wu
