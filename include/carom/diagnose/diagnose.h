// Which physics is missing (docs/diagnosis.md). Stages, each in its own file:
//  1. baseline (diagnose_baseline.cpp): the strike fitted from scratch, the scene's own laws
//     fitted with it; the noise floor of the data;
//  2. localize (diagnose_localize.cpp): where the baseline leaves the data and how;
//  3. rank (diagnose_rank.cpp): every candidate — a registered law not on, or a parameter a
//     scene can set (mu_cloth, M_R, M_z, e_ball, eps, e_rail alone, mu_rail alone) — fitted with
//     the strike, scored by the fall of an effective BIC (deltaBicEffective in fit.h: the BIC
//     with the number of independent residuals, so smooth model-error residuals do not count as
//     thousands of independent measurements);
//  4. search (diagnose_search.cpp): a set of candidates chosen by evidence, not greedily:
//     singles, pairs of the best few (and of the best single with every candidate while it stays
//     above the floor), then the ladder's forward steps refitted jointly with the set and
//     backward steps that drop any member no longer needed (ladder.h, one shot's scorer);
//  5. verdict (diagnose_verdict.cpp).
//
// What the verdict means, and nothing else (docs/diagnosis.md):
//  - "most likely missing: A[+B]": the evidence for every member of the set passes a threshold
//    (DiagnoseTuning::decisiveEvidence, checked against shots with nothing hidden by the
//    validation battery); the numbers printed are the last rung's;
//  - "no missing effect": the baseline sits at the noise floor and no candidate passes it;
//  - "no candidate explains the error (RMSE X mm, N noise floors)": the baseline is above the
//    floor and no candidate passes it; with "; best partial set A+B explains S % of it" when a
//    set passed but its last rung still leaves more than DiagnoseTuning::partialFloors floors.
// The search's forward and backward steps are the ladder's (ladder.h), shared with a dataset.
// Two decisive candidates whose fits end about equally well are reported as confounded.
//
// Cue-strike effects (cue squirt) are not candidates when the initial state is fitted: the fitted
// aim absorbs any deflection at the cue, so they cannot be told apart from the data; the report
// says so.
#pragma once
#include "carom/io/scene_json.h"
#include <optional>
#include <string>
#include <vector>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit.h"
#include "carom/diagnose/ladder.h"
#include "carom/measure/track.h"
#include "carom/physics/model.h"

namespace carom {

// What the user chooses; the tuning constants are in tuning.h (DiagnoseTuning).
struct DiagnoseOptions {
  int maxRungs = 3;  // most candidates the verdict may name
  bool progress = false;
  std::vector<std::string> only;  // restrict candidates to these names (empty: all); an unknown
                                  // name is an InputError naming the closest candidate
  FitOptions fit;
  // the scene the shot was loaded from: when it gives the strike (or a moving ball), where the
  // baseline leaves the data is read from the scene's own state, as `carom compare` reads it;
  // otherwise from the baseline's refitted first run (Diagnosis::localizedOn says which)
  const Scene* scene = nullptr;
};

// Where the residual of the baseline leaves the noise floor, and its character.
struct Localized {
  std::string ball, from, to;             // segment between two events
  double t0 = 0.0, t1 = 0.0;              // measurement clock, s
  double rmse = 0.0;                      // m
  double alongRms = 0.0, crossRms = 0.0;  // components along and across the measured motion, m
  std::string growth;                     // "jump at the impact", "linear", "quadratic", "flat"
  double slidingShare = 0.0;              // share of the squared error while the ball slides (0..1)
  Vec2 centroid = Vec2::Zero();           // where on the table the error sits (error-weighted), m
  std::string character;                  // one sentence
};

struct Diagnosis {
  double noiseFloor = 0.0;               // m (2-D RMS)
  double baselineRmse = 0.0;             // m, initial state fitted
  std::vector<Candidate> ranking;        // every single against the baseline, best first
  std::vector<Rung> ladder;              // baseline first, each with its fit
  std::vector<Localized> localization;
  std::optional<Divergence> firstDivergence;  // of the baseline
  bool localizedOnScene = false;              // localization and firstDivergence come from the
                                              // scene's own state (else: the refitted strike)
  std::string localizedOn;                    // that, in words, for the report
  std::vector<std::pair<std::string, std::string>> confounded;
  std::vector<std::string> notTested;  // candidates left out, with the reason
  std::vector<Candidate> failed;       // candidates whose fit ended worse than the baseline
  // the verdict as data (ladder.h): its words are verdictLine and diagnosisSentence
  // (diagnose_report.h); the set it names is verdict.set
  Verdict verdict;
  Model baselineModel;  // the scene's model, its own laws at their fitted values
  Model finalModel;     // the model of the last rung
  int evals = 0;
  double seconds = 0.0;  // wall time (reported only)
};

// The candidate names for a model: registered laws not on (and not replacing a rule another
// enabled law already replaces), then the baseline parameters mu_cloth, M_R, M_z, e_ball, eps.
std::vector<std::string> candidateNames(const Model& model, std::vector<std::string>* notTested = nullptr);

Diagnosis diagnose(const FitCase& shot, const DiagnoseOptions& opt = {});

}  // namespace carom
