// The stages of diagnose() (diagnose.h) and what they share: the shot, the candidate names, the
// baseline, and every fit of a candidate set made so far (a set is fitted once, whoever asks).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "carom/diagnose/candidate_seeds.h"
#include "carom/diagnose/diagnose.h"

namespace carom::diagnosis {

struct Context {
  Context(const FitCase& s, const DiagnoseOptions& o, Diagnosis& out) : shot(s), opt(o), d(out) {}
  const FitCase& shot;
  const DiagnoseOptions& opt;
  Diagnosis& d;

  std::vector<std::string> names;  // candidates, in registry order
  std::vector<std::string> own;    // the scene's own laws: fitted in every rung
  InitialFit fresh;                // strike fitted from scratch under the scene's physics
  FitResult base;                  // the baseline fit
  double floor = 0.0;              // noise floor, m
  double noiseCorrelation = 1.0;   // integrated autocorrelation time of the measurement error, samples

  // where the data point a local candidate to (candidate_seeds.h), read once when first asked
  CandidateHints hints;
  bool hintsRead = false;

  // fits of candidate sets (key: the sorted names joined by '+'; "" is the baseline)
  std::map<std::string, FitResult> fits;
  static std::string key(std::vector<std::string> set);
  static std::vector<std::string> members(const std::string& key);  // the set a key names
  // The set (with the scene's own laws) fitted jointly, from each of `starts` (fits of subsets
  // already made: their values and strike, the new members at their starting values); the
  // best is kept and returned. Memoised.
  const FitResult& fitSet(const std::vector<std::string>& set, const std::vector<std::string>& startKeys,
                          const FitOptions* options = nullptr);
  // one fit of the set from one start (not memoised): the cheap screening of forward steps
  FitResult fitOnce(const std::vector<std::string>& set, const std::string& startKey, const FitOptions& options);
  // one fit of the set from `model` (its values, the new members' as set there) and strike
  // `init` (not memoised; fitSet keeps it when it is better: keep())
  FitResult fitFromModel(const std::vector<std::string>& set, const Model& model, const InitialFit& init,
                         const FitOptions& options);
  // stores `f` as the fit of `set` when it is better than the one held (or none is)
  const FitResult& keep(const std::vector<std::string>& set, FitResult f);
  // the scene's model with `set` (and the scene's own laws) at the values of `fit`
  Model modelAt(const std::vector<std::string>& set, const FitResult& fit) const;

  // the ladder's rules (ladder.h) at this shot's noise floor, and their answers
  LadderRules rules() const { return LadderRules{floor, noiseCorrelation}; }
  ParamStatus statusOf(const FitResult& fit, size_t k) const;  // ladderStatus
  double evidence(const FitResult& fit, const FitResult& ref) const;
  bool decisive(const FitResult& fit, const FitResult& ref) const;
  bool roomLeft(const FitResult& fit) const { return rules().roomLeft(fit); }
  // whether `member` of a fitted set did nothing (inertMember, ladder.h)
  bool inert(const FitResult& fit, const std::string& member) const { return inertMember(shot.model, fit, member); }
};

// RMSE of a fitted initial state under `model` over the whole measurement, m
double rmseUnder(const Model& model, const FitCase& c, const InitialFit& f);

// the candidates restricted to `only` (all when empty), in the order given; a name that is not a
// candidate is an InputError on --only naming the closest one ("... is not a candidate for `of`")
std::vector<std::string> onlyCandidates(const std::vector<std::string>& names, const std::vector<std::string>& only,
                                        const std::string& of);

// one rule per impact kind: candidates that replace the same impact rule cannot be combined
bool compatible(const std::string& a, const std::string& b);

// seeded candidates (candidate_seeds.h; diagnose_seeded.cpp): the candidate fitted from each of
// its starts in the data as well, the best of those and `best` (its fit from `start`) returned
FitResult seededFit(Context& c, const std::string& name, const Model& start, FitResult best);
// a seeded candidate that joins a set starts at the values of its own fit alone, not its defaults
void startSeededMembers(const Context& c, const std::vector<std::string>& set, const std::string& startKey, Model& m);

void baseline(Context& c);
void localize(Context& c);
void rank(Context& c);
void search(Context& c);
void verdict(Context& c);

}  // namespace carom::diagnosis
