// The scene's effects, in the order their terms run within a stage.
//
//   auto effects = engine::effects_of(scene);   // one declaration per effect
//
// This is the one place a new effect is listed: a push_back in effects_of
// (engine/scene_effects.cpp), with its option in the Scene.
#pragma once

#include "engine/scene.hpp"
#include "physics/effect.hpp"

#include <vector>

namespace engine {

// Throws std::invalid_argument for combinations no effect supports.
template <int Dim>
std::vector<physics::Effect<Dim>> effects_of(const Scene<Dim>& scene);

} // namespace engine
