// What the scene's declarations make the engine do, and dead work: a field
// that some stage writes and nothing reads (no stage, the integrator, a
// diagnostic, a timestep limit or a snapshot), or a stage whose writes nobody
// reads; and declarations a body does not live up to: a declared read, halo
// read or write its view never handed out (recorded as the bodies run, so
// known once the simulation has taken a step).
//
//   std::cout << engine::describe(sim);          // stage / participant / fields table
//   for (auto& w : engine::dead_work(sim)) ...   // empty for a lean scene
#pragma once

#include "engine/simulation.hpp"

#include <string>
#include <vector>

namespace engine {

template <int Dim>
std::vector<std::string> dead_work(const Simulation<Dim>& sim);

// The over-declarations alone (part of dead_work).
template <int Dim>
std::vector<std::string> over_declarations(const Simulation<Dim>& sim);

// A Markdown table: stage, participant, own reads, halo reads, writes.
template <int Dim>
std::string describe(const Simulation<Dim>& sim);

} // namespace engine
