// A scene's shot in one call: the strike applied, a `strike` event logged for the struck ball,
// and the evolver the model needs (physics/evolve.h: exact for the baseline, general otherwise).
#pragma once
#include "carom/io/scene_json.h"
#include "carom/physics/evolve.h"

namespace carom {

// The shot from `afterStrike` (the state right after a cue strike, or any start state) with a
// `strike` event logged for ball `strikeBall` (-1: none), run until every ball rests or until
// `maxTime` (s, simulated time; the EvolveOptions default otherwise). Other caps as EvolveOptions.
Simulation simulateStruck(const Model& model, const State& afterStrike, int strikeBall,
                          double maxTime = EvolveOptions{}.maxTime);

// The scene's shot: its strike applied (Scene::struck), the struck ball's `strike` event logged
// (none when the scene has no strike).
Simulation simulate(const Scene& scene);

// The same start, its strike applied under the scene's own model, run under `model` instead: the
// scene with hidden effects switched on, or with fitted physics.
Simulation simulate(const Scene& scene, const Model& model);

}  // namespace carom
