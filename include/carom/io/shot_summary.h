// The summary of a simulated shot as `carom simulate --json` writes it (docs/conventions.md §6):
// events, impacts, rest time, the cue ball's cushion sequence with diamonds, balls hit, the
// point, the rail-law range and the warnings.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "carom/io/scene_json.h"
#include "carom/physics/evolve.h"

namespace carom {

// `sceneName` is written as "scene" (the file the shot came from).
nlohmann::json shotSummaryJson(const std::string& sceneName, const Scene& sc, const Simulation& shot);

// Ball-ball and ball-cushion events of the shot.
int impactCount(const Simulation& shot);

}  // namespace carom
