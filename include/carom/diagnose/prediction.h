// The prediction score (docs/diagnosis.md, "What the scores mean"): under physics held fixed,
// each shot's strike is fitted to its opening only (through the struck ball's third measured
// event, or a stated number of seconds after the strike), and the rest of the shot is predicted.
// The strike then cannot absorb an error of the physics later in the shot, so this is the test
// of the physics; the refit score (the strike fitted to the whole track) is the other.
#pragma once
#include <vector>

#include "carom/diagnose/fit.h"

namespace carom {

struct PredictionOptions {
  // the fitted opening: 0 (default): through the struck ball's `events`-th measured event
  // (InitialFitOptions::window); > 0: that many seconds after the strike
  double window = 0.0;
  int events = 3;
  int jobs = 1;  // shots on this many threads (the result is the same for any)
};

// One shot's prediction.
struct ShotPrediction {
  bool ok = false;
  double cue = NAN;        // RMSE of the struck ball over the whole measurement, m
  double all = NAN;        // all balls, whole measurement, m
  double windowEnd = NAN;  // end of the fitted opening, measurement time, s
  int ball = -1;           // the struck ball (scene index)
  int evals = 0;
};

// Every case under its own model (the physics to score). The strike fit is as thorough as a fit
// of the strikes alone (FitTuning::strikeOnlyBasinStarts/WindowStarts).
std::vector<ShotPrediction> predictShots(const std::vector<FitCase>& cases, const PredictionOptions& opt);

}  // namespace carom
