// Everything a run needs to continue bit for bit: the particle store (every
// allocated column, in its current order), the neighbour lists' reference
// positions and search radii, the clock, and any state an effect declares
// (physics::Effect::state, for example a random-number generator).
//
//   engine::EngineState s = sim.save_state();   // after any step
//   ...                                          // written to a checkpoint and read back
//   engine::Simulation<3> again(scene, ic);      // the same scene
//   again.restore_state(s);                      // continues as if never stopped
//
// It holds plain named arrays so that the engine never depends on io/.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace engine {

struct EngineState {
    using Named = std::vector<std::pair<std::string, std::vector<double>>>;

    double time = 0, dt = 0, dt_next = 0;
    std::uint64_t steps = 0;
    std::uint64_t rebuilds = 0, density_evaluations = 0, reruns = 0, bisections = 0;
    int velocity_components = 0;
    std::vector<std::uint64_t> ids;
    Named columns;             // "<field>.<component>", e.g. "velocity.1"
    Named neighbour_reference; // "x_build.<d>" and "search_radius"
    Named effects;             // "<effect>.<state>"
    Named diagnostics;         // the last step's diagnostic table, one value each
};

} // namespace engine
