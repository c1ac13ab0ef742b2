// Shots to fit, read from disk: one scene with its measurement, or a dataset folder laid out as
// DIR/shots/NNN/{scene.json,measured.csv}; and the fit's result as JSON (fit.json) and back.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "carom/diagnose/fit.h"
#include "carom/io/scene_json.h"

namespace carom {

// Reads the scene and the measurement (any format readMeasurement detects), checks the tracks
// against the scene's balls. The case is named `name` (default: the scene's folder name).
FitCase loadFitCase(const std::string& scenePath, const std::string& measuredPath, std::string name = "");

// Every DIR/shots/NNN, in name order; `limit` > 0 keeps the first ones, `only` (if not empty)
// keeps the named shots. A shot folder without scene.json or measured.csv, or whose files fail
// to load, is an InputError naming it; with `skipped` it is left out and listed there instead
// ("NNN: why"). Throws InputError when no shot is left.
std::vector<FitCase> loadDataset(const std::string& dir, int limit = 0, const std::vector<std::string>& only = {},
                                 std::vector<std::string>* skipped = nullptr);

// fit.json: params (value, stderr, unit, bounds), correlations, rmse_m, and per shot rmse_m,
// balls.<id>.rmse_m and the fitted initial state.
nlohmann::json fitJson(const FitResult& r, const std::vector<FitCase>& cases);

// The fitted strike and clock offset of every case that an earlier fit.json holds (by shot
// name), so holding that fit's physics starts from the strikes it found and reproduces its
// error; a case the file does not hold gets ok = false. Call after the physics is set (the
// strike's state depends on the model). Throws InputError naming the file for a bad entry.
std::vector<InitialFit> readFitStrikes(const std::string& fitJsonPath, const std::vector<FitCase>& cases);

// The scene's own strike as an initial state a fit holds or starts from: the state right after
// it, its speed as the strike's strength, and the clock offset found in the case's measurement
// (estimateStrike; 0 when none is found). Throws InputError naming the scene when it has no strike,
// unless `givenState`: a scene without a strike whose balls are given velocities or spins then
// gives that state as it is (InitialFit::stateGiven; the first moving ball named as struck).
InitialFit sceneStrikeFit(const Scene& scene, const FitCase& c, bool givenState = false);

// Sets the parameter values of an earlier fit.json on a model (turning on the laws they belong
// to). Returns the names set. Throws InputError naming the file for a bad or unknown entry.
std::vector<std::string> applyFitPhysics(Model& model, const std::string& fitJsonPath);

}  // namespace carom
