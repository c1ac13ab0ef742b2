// The scores a fit is read against (docs/diagnosis.md, "What the scores mean"): the baseline
// (the scenes' physics as given, only the strikes fitted: a fit of new physics must beat it) and,
// over several shots, the prediction score beside the refit score. `carom fit` and the Python
// module's fit report the same numbers through these.
#pragma once
#include <nlohmann/json.hpp>

#include "carom/diagnose/dataset_diagnosis.h"
#include "carom/diagnose/fit.h"

namespace carom {

struct FitScoreOptions {
  bool predict = true;       // several shots: the prediction score
  double scoreWindow = 0.0;  // its fitted opening, s after the strike (0: through the cue ball's 3rd event)
  FitOptions fit;            // options of the baseline's strike fits (progress is turned off)
};

struct FitScores {
  double baselineRmse = NAN;  // all shots and balls under the physics as given, m (NaN: not run)
  bool predicted = false;
  Quartiles refitCue, predictCue, predictAll;  // over shots, m
  std::vector<double> predictCueShot, predictAllShot;  // per shot, m
  double scoreWindow = 0.0;
};

// `asGiven`: the cases before any law was turned on for the fit (empty: no baseline); `fitted`:
// the cases with the fitted physics (as fitPhysics left them); `held`: the held initial states
// the fit used (nullptr: none). The baseline runs only when `fit` freed parameters.
FitScores scoreFit(const std::vector<FitCase>& asGiven, const std::vector<FitCase>& fitted, const FitResult& fit,
                   const std::vector<InitialFit>* held, const FitScoreOptions& opt);

// Adds to a fit.json the parameters of the earlier fit.json at `physicsPath` that it does not
// fit itself, each marked "held": so fits can be chained (nothing when the path is empty).
void addHeldPhysics(nlohmann::json& j, const std::string& physicsPath);

// Adds the scores to a fit.json: baseline_rmse_m, worse_than_baseline, prediction.
void addFitScores(nlohmann::json& j, const FitScores& s, const FitResult& fit);

}  // namespace carom
