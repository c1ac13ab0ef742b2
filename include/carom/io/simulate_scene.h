// A scene's shot in one call: the strike applied, a `strike` event logged for the struck ball,
// and the evolver the model needs (physics/evolve.h simulateStruck: exact for the baseline,
// general otherwise). A shot from a state rather than a scene is physics/evolve.h's.
#pragma once
#include "carom/io/scene_json.h"
#include "carom/physics/evolve.h"

namespace carom {

// The scene's shot: its strike applied (Scene::struck), the struck ball's `strike` event logged
// (none when the scene has no strike).
Simulation simulate(const Scene& scene);

// The same start, its strike applied under the scene's own model, run under `model` instead: the
// scene with hidden effects switched on, or with fitted physics.
Simulation simulate(const Scene& scene, const Model& model);

}  // namespace carom
