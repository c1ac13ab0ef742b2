// Which physics is missing: every candidate (a registered law not yet on, or a baseline
// parameter set free) is fitted with the initial state and ranked by the drop of the error with
// a complexity penalty (BIC); then the ladder adds the best candidate, refits, and tries the
// rest again until nothing helps (docs/diagnosis.md).
//
// Verdict rules:
//  - no missing effect: the baseline (initial state fitted) is within `floorFactor` noise
//    floors, or no candidate lowers the BIC by more than `minDeltaBic` and the RMSE by more than
//    `minGain`;
//  - otherwise "most likely missing: A" (or "A+B" when the ladder needed more than one rung).
// Two candidates are reported as confounded when both lower the BIC by more than minDeltaBic
// and their RMSEs after the fit differ by less than `confoundedGap` (relative): the data cannot
// tell them apart (air drag against speed-dependent rolling resistance is the classic pair).
//
// Shot effects (cue squirt) are not candidates when the initial state is fitted: the fitted
// aim absorbs any deflection at the cue, so they cannot be told apart from the data; the report
// says so.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit.h"
#include "carom/measure/track.h"
#include "carom/physics/model.h"

namespace carom {

struct DiagnoseOptions {
  double floorFactor = 1.5;    // "at the noise floor": RMSE below this many noise floors
  double minDeltaBic = 10.0;   // a candidate must lower the BIC by more than this
  double minGain = 0.10;       // ... and the RMSE by more than this fraction
  double confoundedGap = 0.05;
  int maxRungs = 3;
  bool progress = false;
  std::vector<std::string> only;  // restrict candidates to these names (empty: all)
  FitOptions fit;
};

struct CandidateResult {
  std::string name;             // law name or baseline parameter
  bool isParameter = false;
  std::vector<std::string> paramNames;
  std::vector<double> values, stdErr;
  std::vector<std::string> units;
  double rmseBefore = 0.0, rmseAfter = 0.0;  // m
  double deltaBic = 0.0;        // BIC(candidate) - BIC(before); < 0 is better
  double seconds = 0.0;
};

struct Rung {
  std::vector<std::string> laws;  // candidates added so far (empty: the baseline)
  double rmse = 0.0;              // m
  double bic = 0.0;
  std::vector<std::pair<std::string, double>> params;  // fitted values of the added candidates
};

// Where the residual of the baseline leaves the noise floor, and its character.
struct Localized {
  std::string ball, from, to;   // segment between two events
  double t0 = 0.0, t1 = 0.0;    // measurement clock, s
  double rmse = 0.0;            // m
  double alongRms = 0.0, crossRms = 0.0;  // components along and across the measured motion, m
  std::string growth;           // "jump at the impact", "linear", "quadratic", "flat"
  double slidingShare = 0.0;    // share of the squared error while the ball slides (0..1)
  Vec2 centroid = Vec2::Zero(); // where on the table the error sits (error-weighted), m
  std::string character;        // one sentence
};

struct Diagnosis {
  double noiseFloor = 0.0;           // m (2-D RMS)
  double baselineRmse = 0.0;         // m, initial state fitted
  std::vector<CandidateResult> ranking;  // best first
  std::vector<Rung> ladder;          // baseline first
  std::vector<Localized> localization;
  std::optional<Divergence> firstDivergence;  // of the baseline
  std::vector<std::pair<std::string, std::string>> confounded;
  std::vector<std::string> notTested;          // candidates left out, with the reason
  std::string verdict;               // "most likely missing: A+B" or "no missing effect"
  std::string sentence;              // the verdict with numbers
  Model baselineModel;               // the scene's model, its own laws at their fitted values
  Model finalModel;                  // the model of the last rung
  std::vector<FitResult> rungFits;   // one per rung
  int evals = 0;
  double seconds = 0.0;
};

// The candidate names for a model: registered laws not on (and not replacing a rule another
// enabled law already replaces), then the baseline parameters mu_cloth, M_R, M_z, e_ball, eps.
std::vector<std::string> candidateNames(const Model& model, std::vector<std::string>* notTested = nullptr);

Diagnosis diagnose(const FitCase& shot, const DiagnoseOptions& opt = {});

}  // namespace carom
