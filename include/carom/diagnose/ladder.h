// The diagnosis ladder, one for a single shot and for a whole dataset (docs/diagnosis.md): its
// records (a rung, a candidate tried), the rules every decision uses, and the verdict as data.
//
// A ladder climbs over a set of cases (one shot is a set of one): from the baseline, each
// forward step screens the candidates not yet in the set, fits the best few fully with the set,
// and takes the best one whose evidence is decisive (LadderRules), that is not inert and that
// the cases' scorer accepts (a dataset's held-out gate; one shot accepts every decisive one); a
// backward step then drops any earlier member no longer decisive with the new one in. The climb
// is src/diagnose/ladder.cpp; diagnose() (diagnose.h) and diagnoseDataset()
// (dataset_diagnosis.h) each give it their scorer. The verdict's words are written by the
// reports only (beyond verdictLine, its one line).
#pragma once
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "carom/diagnose/fit.h"
#include "carom/physics/model.h"

namespace carom {

// Median and quartiles of a per-shot error, m.
struct Quartiles {
  double q1 = NAN, median = NAN, q3 = NAN;
};
Quartiles quartilesOf(std::vector<double> v);

// One shot's errors under a rung's physics.
struct ShotScore {
  double cue = NAN;         // cue-ball RMSE with the strike fitted under the rung's physics (in sample), m
  double all = NAN;         // all balls, in sample, m
  double cueHeldOut = NAN;  // cue-ball RMSE with the physics fitted without the shot's fold, m
  double allHeldOut = NAN;  // all balls, held out, m
};

// The paired gate of a rung against the one before, over shots scored held out in both: a shot
// counts as better (worse) when its cue-ball RMSE falls (rises) by more than `margin`; the
// one-sided sign test's p-value of that many better among the shots that changed.
struct PairedGate {
  int better = 0, worse = 0;
  double margin = 0.0;  // m
  double p = 1.0;
  bool paired = false;  // enough shots for the test (DiagnoseTuning::minGateShots); else the median rule
  bool passed = false;
};
PairedGate pairedGate(const std::vector<double>& before, const std::vector<double>& after, double margin);

// A candidate tried: fitted with the set of the rung it was tried at (one shot: alone, against
// the baseline, in the ranking).
struct Candidate {
  std::string name;              // law name or baseline parameter
  std::vector<std::string> set;  // the set it was fitted in (the rung's set plus this one)
  bool isParameter = false;
  std::vector<std::string> paramNames;  // its own parameters, with their fitted values
  std::vector<double> values, stdErr;
  std::vector<std::string> units;
  std::vector<ParamStatus> status;  // per parameter: free, on a bound, or unmoved
  double rmseBefore = 0.0;          // the rung's, m
  double rmseAfter = 0.0;           // in sample, all shots and balls, m (NaN when only screened)
  double deltaBic = 0.0;            // effective BIC against the rung (< 0 is better)
  double plainDeltaBic = 0.0;       // the same with every residual counted as independent
  bool decisive = false;            // LadderRules::decisive
  bool failed = false;              // the fit ended worse than the rung
  // a dataset's screening: fitted over every shot (else only on the screening subset), the
  // effective delta BIC on the subset (ranks the candidates), its RMSE and the rung's there, m
  bool fullFit = false;
  double screenBic = 0.0, screenRmse = NAN, screenRefRmse = NAN;
  // a dataset's held-out check: whether its cross-validation ran, the held-out median cue-ball
  // RMSE (m) and the paired gate against the rung
  bool heldOutChecked = false;
  double heldOutCueMedian = NAN;
  PairedGate gate;
  double seconds = 0.0;  // wall time (reported only)
};

// A rung of the ladder: a candidate set and its joint fit over every case.
struct Rung {
  std::vector<std::string> laws;     // the candidate set (empty: the baseline)
  std::string added;                 // the candidate this rung added ("" for the baseline)
  std::vector<std::string> dropped;  // dropped by the backward step at this rung
  // earlier members profiled again with this rung's set in whose profile lowered the RMSE, in
  // order, and the set's in-sample RMSE before that (NaN: nothing moved), m
  std::vector<std::string> reprofiled;
  double rmseBeforeReprofile = NAN;
  FitResult fit;          // in sample, every case (its rmse and bic() are the rung's)
  double evidence = 0.0;  // effective delta BIC against the rung before (< 0 better)
  // every free parameter of the rung (the scene's own laws and the set), with standard errors
  // (scaled for model error, see fit.h), status (ladderStatus) and units
  std::vector<std::pair<std::string, double>> params;
  std::vector<double> stdErr;
  std::vector<ParamStatus> status;
  std::vector<std::string> units;
  // a dataset's scores: per shot (case order), their quartiles (m), and the shots whose
  // in-sample cue-ball RMSE fell against the baseline
  std::vector<ShotScore> shots;
  Quartiles cue, all, cueHeldOut, allHeldOut;
  int improved = 0;
  std::vector<Candidate> tried;  // a dataset's candidates tried for the next rung, best first
};

// The rules every choice of a ladder uses, one shot or many.
struct LadderRules {
  double floor = 0.0;  // the noise floor of the cases, m
  // integrated autocorrelation time of the measurement error, samples (noise.h,
  // CorrelatedError::correlationSamples; 1: white noise): the evidence counts the residuals it
  // correlates as fewer
  double noiseCorrelation = 1.0;
  // effective delta BIC of `fit` against `ref` (< 0 favours `fit`; deltaBicEffective in fit.h)
  double evidence(const FitResult& fit, const FitResult& ref) const;
  // the evidence passes DiagnoseTuning::decisiveEvidence and the fall of the RMS error is visible
  // (at least DiagnoseTuning::minExplainedFloors noise floors explained)
  bool decisive(const FitResult& fit, const FitResult& ref) const;
  // whether anything a further effect could visibly explain is left: no fit goes below the
  // noise, so within the size floor of it no addition can be decisive
  bool roomLeft(const FitResult& fit) const;
  // at the noise floor (DiagnoseTuning::floorFactor floors)
  bool atFloor(double rmse) const;
  // the evidence of a fit on a subset of the cases against the rung's residual sum of squares on
  // the same cases (`refRss`), with `added` more parameters: for ranking screened candidates
  static double subsetEvidence(const FitResult& fit, double refRss, int added);
};

// A rung's parameter fields from its fit: every parameter's value, error, status, unit.
void describeRung(Rung& r, const Model& scene);

// The status of parameter k of a fit of a candidate set over cases with the scene model
// `scene`: a fit of a set starts from an earlier fit's values, so "did not move" is judged
// against the parameter's own default (the scene's value or the law's), not that chained start.
ParamStatus ladderStatus(const Model& scene, const FitResult& fit, size_t k);

// Whether `member` of a fitted set did nothing: each of its parameters did not move from its
// start, or lies within DiagnoseTuning::inertErrors standard errors of its null value (the value
// at which its effect vanishes, ParamSpec::nullValue: mu_ball 0, not the law's default 0.06; the
// default where the law states none). The fall of the error is then the strikes', not the member's.
bool inertMember(const Model& scene, const FitResult& fit, const std::string& member);

// The candidates that may join `set`: in `names`, not in the set, compatible with every member.
std::vector<std::string> openCandidates(const std::vector<std::string>& names, const std::vector<std::string>& set);

// "A+B" ("baseline" for none).
std::string joinedSet(const std::vector<std::string>& set);

// The verdict, as data; its words are verdictLine's and each report's sentence.
enum class VerdictKind {
  NoMissingEffect,  // the baseline sits at the noise floor and no candidate passes
  Missing,          // "most likely missing: A[+B]": every member of the set passed the rules
  Unexplained,      // the baseline is above the floor and no candidate passes
};
struct VerdictValue {
  std::string name, unit;
  double value = 0.0, stdErr = NAN;
  ParamStatus status = ParamStatus::Free;
};
struct Verdict {
  VerdictKind kind = VerdictKind::NoMissingEffect;
  std::vector<std::string> set;  // Missing: the set named
  double baselineRmse = 0.0, finalRmse = 0.0, floor = 0.0;  // m
  // the error the decision about a partial set reads, m: one shot's RMSE; a dataset's median
  // shot RMSE (a few shots whose strikes stay in a wrong basin must not hide a set that explains
  // the rest)
  double baselineError = 0.0, finalError = 0.0;
  size_t cases = 1;
  bool smallButDecisive = false;  // Missing although the baseline was within the floor
  bool partial = false;           // Missing, and the last rung stays above the floor
  // Unexplained although a set passed the rules: the last rung still leaves more than
  // DiagnoseTuning::partialFloors noise floors, so the set explains only part of the error
  // (docs/diagnosis.md, "Verdict"); the set, and its share of the error above the noise
  std::vector<std::string> partialSet;
  double explainedShare = NAN;  // (base^2 - last^2) / (base^2 - floor^2), 0..1
  double evidence = 0.0;          // the rungs' evidence summed
  std::vector<VerdictValue> values;  // the set's parameters as the last rung fitted them
  bool modelError = false;  // the last rung's error is model error: its standard errors were
  double seScale = 1.0;     // scaled by this factor (fit.h)
  // the noise floors the error left spans (the baseline's unless Missing)
  double floors() const;
};
// The verdict's line, the last line a diagnosis prints: "most likely missing: A+B", "no missing
// effect", or "no candidate explains the error (RMSE X mm, N noise floors)". The sentence that
// explains it is each report's (diagnosisSentence, datasetSentence).
std::string verdictLine(const Verdict& v);
// The verdict of a ladder (baseline first) over `cases` cases with the scene model `scene`;
// `errorOf` is the error a rung leaves for the partial-set rule (Verdict::baselineError).
Verdict verdictOf(const std::vector<Rung>& ladder, const LadderRules& rules, const Model& scene, size_t cases,
                  double (*errorOf)(const Rung&));

}  // namespace carom
