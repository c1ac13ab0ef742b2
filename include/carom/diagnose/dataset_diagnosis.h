// Which physics is missing over a whole dataset (docs/diagnosis.md, "A dataset"): the same
// candidates and rules as diagnose() for one shot, with the physics shared by every shot and
// each shot keeping its own strike.
//
//  1. baseline: every shot's strike fitted under the scene's physics (and its own laws);
//  2. each rung: every candidate compatible with the set so far, fitted jointly with the whole
//     set over all shots (every earlier member refitted too, nothing held), from the last rung's
//     physics and strikes: first screened by the same fit on a subset of shots spread over the
//     dataset (DiagnoseTuning::datasetScreenShots), then the best few by that screening over
//     every shot (DiagnoseTuning::forwardCandidates), where their evidence decides; the
//     evidence is the fall of the effective BIC of the joint fit (deltaBicEffective: the
//     residuals of all shots pooled, with their autocorrelation);
//  3. choice folds: the shots are split into K folds (DatasetDiagnoseOptions::foldBy); for each
//     fold the set is fitted on the other folds and the fold's shots are scored with that
//     physics held and their strikes fitted from scratch. A decisive candidate is taken only when
//     it also passes the paired gate on those scores (a sign test over shots, pairedGate; the
//     median rule on datasets too small for it); the best two decisive ones are checked;
//  4. a backward step drops a member that is no longer decisive once the new one is in;
//  5. the verdict, with the meanings of diagnose();
//  6. the nested validation (outerFolds): steps 1-4 again on each outer training fold, from the
//     scenes' physics, and that fold's shots scored (refit and prediction) under what they chose.
//     Only these scores are "held out" (docs/diagnosis.md); the choice folds' are validation.
//
// Shots are simulated and fitted on `jobs` threads; the result is the same for any number.
// No decision depends on elapsed time.
#pragma once
#include <string>
#include <vector>

#include "carom/diagnose/diagnose.h"
#include "carom/diagnose/fit.h"
#include "carom/diagnose/ladder.h"

namespace carom {

struct DatasetDiagnoseOptions {
  int folds = 2;                  // choice folds: the held-out gate's cross-validation inside the
                                  // shots the ladder climbs on (>= 2, at most the number of shots)
  // the nested validation (docs/diagnosis.md, "Held out"): the shots split into this many outer
  // folds; for each, the whole ladder (screening, evidence, gate, re-profiling, its own choice
  // folds) climbs on the other folds from the scenes' physics, and the fold's shots are scored
  // under the physics it ends with. No choice sees the scored shots. 0: no nested validation;
  // < 0 (default): 5, at most half the shots (each training fold keeps shots for its own choice
  // folds), none below 4 shots
  int outerFolds = -1;
  // how shots are put in folds: "contiguous" (blocks in name order: shots recorded together stay
  // together), "mod" (shot i in fold i mod K), or "field" (by foldKeys: shots sharing a key, a
  // session or a table, stay together; groups are dealt to the folds largest first)
  std::string foldBy = "contiguous";
  std::vector<std::string> foldKeys;  // per case, with foldBy "field"
  double scoreWindow = 0.0;  // prediction score: fitted opening, s after the strike (0: through the 3rd event)
  int maxRungs = 3;               // most candidates the verdict may name
  int jobs = 1;                   // threads
  bool progress = false;          // one line per fit on stderr, with an estimate of the time left
  std::vector<std::string> only;  // candidates to try (empty: all); unknown names are an InputError
  // at each rung, profile every earlier member again with the new one in (one member at a time,
  // strikes refitted at each point); false: earlier members move only by the joint refinement
  bool reprofile = true;
  FitOptions fit;  // options of every fit (jobs is set from `jobs`)
};

// The nested validation's result: scores of shots that no choice used.
struct NestedValidation {
  int folds = 0;  // 0: not run
  std::string foldBy;
  std::vector<int> fold;  // per shot: its outer fold
  struct Fold {
    std::vector<std::string> set;                        // what the ladder chose without this fold
    std::vector<std::pair<std::string, double>> params;  // its fitted values
    Verdict verdict;
  };
  std::vector<Fold> perFold;
  // per shot, held out: cue-ball RMSE under the physics of the ladder without its fold, the
  // strike fitted to the whole track (refit) or to the opening only (prediction); and the same
  // under that ladder's baseline (the scenes' physics, with their own laws fitted), m
  std::vector<double> refit, predict, refitBase, predictBase;
  Quartiles refitQ, predictQ, refitBaseQ, predictBaseQ;
  int refitBetter = 0, predictBetter = 0;  // shots whose held-out error is below the baseline's
  // the final set's parameters over the outer folds: each fold's value (NaN where its set lacks
  // the parameter), their mean and standard deviation, and the delete-a-fold jackknife error
  // sqrt((K - 1) / K sum (v_k - mean)^2) (NaN unless every fold fitted it)
  struct Spread {
    std::string name;
    std::vector<double> values;
    double mean = NAN, sd = NAN, jackknife = NAN;
  };
  std::vector<Spread> spread;
};

// Fold of every one of `n` shots for `k` folds (DatasetDiagnoseOptions::foldBy; `keys` per shot
// for "field"). Throws InputError for an unknown rule, keys of the wrong count, or fewer groups
// than folds.
std::vector<int> assignFolds(size_t n, int k, const std::string& by, const std::vector<std::string>& keys = {});

// The outer folds DatasetDiagnoseOptions::outerFolds < 0 stands for over `shots` shots: 5
// (DiagnoseTuning::outerFolds), at most half the shots, 0 (none) below 4.
int defaultOuterFolds(size_t shots);


struct DatasetDiagnosis {
  std::vector<std::string> shots;    // shot names, case order
  std::vector<std::string> cueBall;  // per shot: the ball that moves first (the fitted struck ball)
  std::vector<int> fold;             // per shot: its cross-validation fold
  int folds = 0;
  double noiseFloor = 0.0;  // sample-weighted over shots, m
  std::vector<std::string> candidates;
  std::vector<std::string> notTested;
  std::vector<Rung> ladder;       // the rungs taken, baseline first (ladder.h)
  std::vector<std::string> set;   // the final candidate set
  // the verdict as data: its words are verdictLine and datasetSentence (dataset_diagnosis_report.h)
  Verdict verdict;
  NestedValidation nested;  // the held-out scores (outer folds), when run
  int evals = 0;
  double seconds = 0.0;  // wall time (reported only)
};

// Diagnoses the cases (their models get the final physics, their strikes are in the last rung).
DatasetDiagnosis diagnoseDataset(std::vector<FitCase>& cases, const DatasetDiagnoseOptions& opt);

}  // namespace carom
