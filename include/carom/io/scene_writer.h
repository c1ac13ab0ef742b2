// Writing a scene back: a scene as it was read, with a strike and the physics of a model put
// in (a fitted strike and fitted physics), so a measured shot can be simulated, drawn, rendered
// and compared again like any bundled scene.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "carom/physics/model.h"
#include "carom/physics/strike.h"

namespace carom {

// `sceneText` is the scene file as read (its table, balls, frames and description are kept).
// The result has
//  - "shot": the strike as ball id, speed (m/s), aim_deg, side, height (ball radii) and
//    elevation_deg, so the scene's state after the strike is the one the strike gives;
//  - "physics": the model's preset, every baseline parameter whose value differs from the
//    preset's, and every law of the model with its parameter values (formula effects keep their
//    expressions from the scene).
// Numbers are written so that they read back to the same doubles. `ids` are the scene's ball
// ids (strike.ball indexes them). Throws InputError (naming `source`) when the text is no scene.
nlohmann::json sceneWithStrike(const std::string& sceneText, const std::string& source, const Model& model,
                               const std::vector<std::string>& ids, const Strike& strike);

// Reads the scene file at `scenePath` and writes sceneWithStrike(...) to `outPath` (under a
// temporary name, renamed when complete).
void writeSceneWithStrike(const std::string& scenePath, const std::string& outPath, const Model& model,
                          const std::vector<std::string>& ids, const Strike& strike);

// The scene as read with only its "physics" replaced by the model's (as above): its balls, their
// velocities and spins and its "shot" kept, for a start that was held as given.
nlohmann::json sceneWithPhysics(const std::string& sceneText, const std::string& source, const Model& model);

// Reads the scene file at `scenePath` and writes sceneWithPhysics(...) to `outPath` (under a
// temporary name, renamed when complete).
void writeSceneWithPhysics(const std::string& scenePath, const std::string& outPath, const Model& model);

}  // namespace carom
