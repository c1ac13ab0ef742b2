// diagnoseDataset(): the ladder over a dataset, cross-validated (dataset_diagnosis.h).
#include "carom/diagnose/dataset_diagnosis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "carom/core/error.h"
#include "carom/diagnose/candidate_seeds.h"
#include "carom/diagnose/prediction.h"
#include "carom/diagnose/tuning.h"
#include "carom/physics/law.h"
#include "diagnose/diagnose_stages.h"
#include "diagnose/ladder_climb.h"

namespace carom {

std::vector<int> assignFolds(size_t n, int k, const std::string& by, const std::vector<std::string>& keys) {
  if (k < 2) throw InputError("--folds", "expected at least 2 folds");
  if (size_t(k) > n)
    throw InputError("--folds", std::to_string(k) + " folds for " + std::to_string(n) + " shots");
  std::vector<int> f(n, 0);
  if (by == "mod") {
    for (size_t i = 0; i < n; ++i) f[i] = int(i % size_t(k));
  } else if (by == "contiguous") {
    for (size_t i = 0; i < n; ++i) f[i] = int(i * size_t(k) / n);
  } else if (by == "field") {
    if (keys.size() != n) throw InputError("--fold-by", "expected one key per shot");
    // groups of equal keys, largest first (ties by key), each dealt to the smallest fold so far
    std::vector<std::string> distinct = keys;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    if (distinct.size() < size_t(k))
      throw InputError("--fold-by", std::to_string(distinct.size()) + " distinct values for " + std::to_string(k) +
                                        " folds (each fold needs a group of its own)");
    std::vector<std::pair<size_t, std::string>> groups;
    for (const std::string& v : distinct) groups.push_back({size_t(std::count(keys.begin(), keys.end(), v)), v});
    std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<size_t> size(size_t(k), 0);
    for (const auto& [count, v] : groups) {
      const int to = int(std::min_element(size.begin(), size.end()) - size.begin());
      size[size_t(to)] += count;
      for (size_t i = 0; i < n; ++i)
        if (keys[i] == v) f[i] = to;
    }
  } else {
    throw InputError("--fold-by", "unknown rule \"" + by + "\" (contiguous, mod, or a field of shots.csv)");
  }
  return f;
}

int defaultOuterFolds(size_t shots) {
  const int k = std::min(kDiagnoseTuning.outerFolds, int(shots / 2));
  return k < 2 ? 0 : k;
}

namespace {

using Clock = std::chrono::steady_clock;

// a case fit's RMSE of ball `id` (all balls when it has none)
double cueOf(const CaseFit& cf, const std::string& id) {
  for (const auto& [b, e] : cf.ballRmse)
    if (b == id) return e;
  return cf.rmse;
}

size_t distinctCount(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return size_t(std::unique(v.begin(), v.end()) - v.begin());
}


// The dataset's scorer for the ladder (ladder_climb.h): joint fits over every shot, screening on
// a subset, and the choice folds' held-out gate.
struct Run final : ladder::Scorer {
  Run(const std::vector<FitCase>& c, const DatasetDiagnoseOptions& o, DatasetDiagnosis& out)
      : cases(c), opt(o), d(out) {
    fo = opt.fit;
    fo.jobs = std::max(1, opt.jobs);
    fo.progress = false;
    fo.profileStrikes = FitOptions::ProfileStrikes::RefineOnMotion;
    // screening fits and the choice folds' fits start from a fitted rung and only rank or
    // choose: no subset starts, no final polish of the strikes (the rungs' own fits have both)
    quick = fo;
    quick.polish = false;
    quick.subsetStarts = false;
    // the screening subset: shots spread evenly over the name order
    const size_t n = cases.size(), m = std::min(n, size_t(std::max(1, kDiagnoseTuning.datasetScreenShots)));
    for (size_t k = 0; k < m; ++k) subset.push_back(k * n / m);
  }
  const std::vector<FitCase>& cases;  // as loaded: the scenes' physics
  const DatasetDiagnoseOptions& opt;
  DatasetDiagnosis& d;
  FitOptions fo, quick;
  std::vector<size_t> subset;    // the shots the candidates are screened on
  std::vector<std::string> own;  // the scenes' own laws: fitted in every rung
  LadderRules ladderRules;       // its floor: the baseline's noise floor
  std::string tag;                         // progress lines: which ladder ("outer fold 2/5: ")
  Clock::time_point start = Clock::now();  // progress and the reported seconds only

  std::vector<std::string> withOwn(const std::vector<std::string>& set) const {
    std::vector<std::string> all = own;
    all.insert(all.end(), set.begin(), set.end());
    return all;
  }

  // copies of the cases `idx` with the physics of `from` (over the set `fromSet`), the free
  // parameters of `set` resolved on them (a law not on is turned on at its defaults)
  std::vector<FitCase> casesAt(const std::vector<size_t>& idx, const std::vector<std::string>& fromSet,
                               const FitResult* from, const std::vector<std::string>& set,
                               std::vector<FreeParam>& params) const {
    std::vector<FitCase> out;
    out.reserve(idx.size());
    for (size_t i : idx) {
      FitCase c = cases[i];
      if (from) {
        for (const FreeParam& p : resolveFreeParams(c.model, withOwn(fromSet), "diagnose"))
          for (size_t k = 0; k < from->params.size(); ++k)
            if (from->params[k].law == p.law && from->params[k].index == p.index &&
                (p.law.empty() ? from->params[k].name == p.name : true))
              setParam(c.model, p, from->value[Eigen::Index(k)]);
      }
      params = resolveFreeParams(c.model, withOwn(set), "diagnose");
      out.push_back(std::move(c));
    }
    return out;
  }

  // the strikes of `from` (a fit over every case, in case order) for the cases `idx`
  static std::vector<InitialFit> strikesOf(const FitResult& from, const std::vector<size_t>& idx) {
    std::vector<InitialFit> s;
    for (size_t i : idx) s.push_back(from.cases.at(i).initial);
    return s;
  }

  // the indices in `params` of the parameters in `some` (the same law, index and name)
  static std::vector<int> indicesIn(const std::vector<FreeParam>& params, const std::vector<FreeParam>& some) {
    std::vector<int> out;
    for (size_t k = 0; k < params.size(); ++k)
      for (const FreeParam& b : some)
        if (b.law == params[k].law && b.index == params[k].index && b.name == params[k].name) {
          out.push_back(int(k));
          break;
        }
    return out;
  }

  std::vector<size_t> allShots() const {
    std::vector<size_t> idx(cases.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    return idx;
  }

  // `set` fitted jointly over the shots `idx`, from the physics and strikes of `from` (over all
  // shots); the cases' models of the result are returned through `fitted` when asked
  FitResult fit(const std::vector<size_t>& idx, const std::vector<std::string>& set,
                const std::vector<std::string>& fromSet, const FitResult& from, const FitOptions* options = nullptr) {
    // the start: `from`'s values of the members kept (a member dropped by the backward step
    // goes back to the scenes' physics, it is not held on at its fitted value)
    std::vector<std::string> kept;
    for (const std::string& m : fromSet)
      if (std::find(set.begin(), set.end(), m) != set.end()) kept.push_back(m);
    std::vector<FreeParam> params;
    std::vector<FitCase> cs = casesAt(idx, kept, &from, set, params);
    const std::vector<InitialFit> strikes = strikesOf(from, idx);
    FitOptions o = options ? *options : fo;
    // the new members' parameters (after those of the set fitted before) are profiled
    std::vector<FreeParam> before;
    if (!cs.empty()) {
      Model m = cs[0].model;
      before = resolveFreeParams(m, withOwn(kept), "diagnose");
    }
    o.profileOnly.clear();
    if (params.size() > 2 && before.size() < params.size()) {
      const std::vector<int> old = indicesIn(params, before);
      for (int k = 0; k < int(params.size()); ++k)
        if (std::find(old.begin(), old.end(), k) == old.end()) o.profileOnly.push_back(k);
    }
    const std::vector<FitCase> unfitted = seeded(set, kept) ? cs : std::vector<FitCase>{};
    FitResult r = fitPhysics(cs, params, o, &strikes);
    d.evals += r.evals;
    // a local candidate the set adds starts where the data point to it as well (candidate_seeds.h)
    for (const std::string& m : set)
      if (seededCandidate(m) && std::find(kept.begin(), kept.end(), m) == kept.end()) {
        std::vector<FitCase> starts = unfitted;
        r = fitFromStarts(starts, params, o, strikes, m, hintsOf(), std::move(r), d.evals);
      }
    return r;
  }

  // the data's hints for local candidates (candidate_seeds.h): the hotspots of these shots and
  // where the baseline leaves them, read once
  CandidateHints hints;
  bool hintsRead = false;
  const CandidateHints& hintsOf() {
    if (!hintsRead && !d.ladder.empty()) {
      std::vector<InitialFit> base;
      for (const CaseFit& cf : d.ladder.front().fit.cases) base.push_back(cf.initial);
      hints = hintsFromData(cases, &base, ladderRules.floor);
      hintsRead = true;
    }
    return hints;
  }
  static bool seeded(const std::vector<std::string>& set, const std::vector<std::string>& kept) {
    for (const std::string& m : set)
      if (seededCandidate(m) && std::find(kept.begin(), kept.end(), m) == kept.end()) return true;
    return false;
  }

  // The earlier members of a rung's set profiled again with the rest of the set in, one member
  // at a time (its parameters on the profile grid with every shot's strike refitted at each
  // point, the others held, then the whole set refined together). The joint refinement holds
  // strikes while it moves the physics and so leaves a member on the profile point its own rung
  // found with the others at their old values (on the real shots rail_constant stayed at e =
  // 0.850, mu = 0.234 once cloth and ball friction came in; profiled again with them it moves
  // to e = 0.863, mu = 0.289 and the RMSE falls from 183.7 to 173.2 mm). A result is kept when
  // its in-sample RMSE is lower (the same model, the same count of parameters); the caller
  // scores and cross-validates the rung again when anything moved.
  bool reprofile(Rung& r) {
    bool moved = false;
    const double before = r.fit.rmse;
    for (size_t m = 0; m + 1 < r.laws.size(); ++m) {
      std::vector<FreeParam> params;
      std::vector<FitCase> cs = casesAt(allShots(), r.laws, &r.fit, r.laws, params);
      if (cs.empty()) return moved;
      Model probe = cs[0].model;
      const std::vector<FreeParam> member = resolveFreeParams(probe, {r.laws[m]}, "diagnose");
      FitOptions o = fo;
      o.profileOnly = indicesIn(params, member);
      if (o.profileOnly.empty() || o.profileOnly.size() > 2) continue;
      const std::vector<InitialFit> strikes = strikesOf(r.fit, allShots());
      FitResult f = fitPhysics(cs, params, o, &strikes);
      d.evals += f.evals;
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s profiled again with %s: RMSE %.2f -> %.2f mm%s", r.laws[m].c_str(),
                    joinedSet(r.laws).c_str(), r.fit.rmse * 1e3, f.rmse * 1e3,
                    f.rmse < r.fit.rmse ? "" : " (not lower: the set's fit kept)");
      progress(buf);
      if (f.rmse < r.fit.rmse) r.fit = std::move(f), moved = true, r.reprofiled.push_back(r.laws[m]);
    }
    if (moved) r.rmseBeforeReprofile = before;
    return moved;
  }

  // scores of the shots `idx` held out: physics of `trained` (over `set`) held, strikes fitted
  // from scratch, as for shots never seen
  FitResult heldOut(const std::vector<size_t>& idx, const std::vector<std::string>& set, const FitResult& trained) {
    std::vector<FreeParam> unused;
    std::vector<FitCase> cs = casesAt(idx, set, &trained, {}, unused);
    FitResult r = fitPhysics(cs, {}, fo, nullptr);
    d.evals += r.evals;
    return r;
  }

  double cueRmse(const CaseFit& cf, size_t shot) const { return cueOf(cf, d.cueBall[shot]); }

  // in-sample scores of a fit over every shot
  void scoreInSample(Rung& r) const {
    r.shots.assign(cases.size(), ShotScore{});
    for (size_t i = 0; i < cases.size(); ++i) {
      r.shots[i].cue = cueRmse(r.fit.cases[i], i);
      r.shots[i].all = r.fit.cases[i].rmse;
    }
  }

  // K-fold cross-validation of `set`, its in-sample fit `inSample` as the start of every fold
  void crossValidate(Rung& r) {
    const bool nothingFree = r.fit.params.empty();
    for (int k = 0; k < d.folds; ++k) {
      std::vector<size_t> train, test;
      for (size_t i = 0; i < cases.size(); ++i) (d.fold[i] == k ? test : train).push_back(i);
      if (test.empty()) continue;
      if (nothingFree) {
        // no shared physics to train: the held-out strikes are the in-sample ones
        for (size_t i : test) r.shots[i].cueHeldOut = r.shots[i].cue, r.shots[i].allHeldOut = r.shots[i].all;
        continue;
      }
      const FitResult trained = fit(train, r.laws, r.laws, r.fit, &quick);
      // `trained` holds the training shots only: its values are what the held-out shots get
      const FitResult held = heldOut(test, r.laws, trained);
      for (size_t j = 0; j < test.size(); ++j) {
        r.shots[test[j]].cueHeldOut = cueRmse(held.cases[j], test[j]);
        r.shots[test[j]].allHeldOut = held.cases[j].rmse;
      }
      progress("cross-validation of " + joinedSet(r.laws) + ", fold " + std::to_string(k + 1) + "/" +
               std::to_string(d.folds));
    }
  }

  void summarize(Rung& r, const Rung* base) const {
    std::vector<double> cue, all, cueOut, allOut;
    for (const ShotScore& s : r.shots)
      cue.push_back(s.cue), all.push_back(s.all), cueOut.push_back(s.cueHeldOut), allOut.push_back(s.allHeldOut);
    r.cue = quartilesOf(cue), r.all = quartilesOf(all);
    r.cueHeldOut = quartilesOf(cueOut), r.allHeldOut = quartilesOf(allOut);
    r.improved = 0;
    if (base)
      for (size_t i = 0; i < r.shots.size(); ++i) r.improved += r.shots[i].cue < base->shots[i].cue ? 1 : 0;
  }

  // a candidate's numbers from its fit over every shot, against the rung's fit `ref`
  void score(Candidate& dc, const FitResult& f, const FitResult& ref) const {
    dc.rmseAfter = f.rmse;
    dc.deltaBic = deltaBicEffective(f, ref);
    dc.failed = f.rmse > ref.rmse * (1.0 + kDiagnoseTuning.failedFitShare);
    dc.decisive = !dc.failed && ladderRules.decisive(f, ref);
    dc.fullFit = true;
    valuesOf(dc, f);
  }

  static void valuesOf(Candidate& dc, const FitResult& f) {
    dc.paramNames.clear(), dc.values.clear();
    for (size_t k = 0; k < f.params.size(); ++k)
      dc.paramNames.push_back(f.params[k].name), dc.values.push_back(f.value[Eigen::Index(k)]);
  }

  // ---- the scorer (ladder_climb.h) ----
  const LadderRules& rules() const override { return ladderRules; }
  bool worthStep(const Rung&) const override { return true; }
  bool inert(const FitResult& f, const std::string& member) const override {
    return inertMember(cases[0].model, f, member);
  }
  std::vector<ladder::Option> forward(Rung& cur, const std::vector<std::string>& open) override;
  // each full fit is a joint fit over every shot: the screening's ranking decides what is fitted
  std::vector<ladder::Option> forwardRest(Rung&) override { return {}; }
  Rung rungOf(const ladder::Option& o, const Rung&) override {
    Rung r;
    r.laws = o.set;
    r.added = o.name;
    r.fit = o.fit;
    scoreInSample(r);
    crossValidate(r);
    summarize(r, &d.ladder.front());
    return r;
  }
  bool accept(const Rung& next, Rung& cur, const std::string& name) override {
    std::vector<double> before, after;
    for (size_t i = 0; i < cases.size(); ++i)
      before.push_back(cur.shots[i].cueHeldOut), after.push_back(next.shots[i].cueHeldOut);
    const PairedGate gate = pairedGate(before, after, kDiagnoseTuning.gateMarginFloors * ladderRules.floor);
    for (Candidate& dc : cur.tried)
      if (dc.name == name) dc.heldOutChecked = true, dc.heldOutCueMedian = next.cueHeldOut.median, dc.gate = gate;
    return gate.passed;
  }
  FitResult without(const Rung& next, const std::vector<std::string>& less) override {
    return fit(allShots(), less, next.laws, next.fit);
  }
  void finish(Rung& next, const Rung& cur, bool changed) override {
    const bool moved = opt.reprofile && reprofile(next);
    if (changed || moved) {
      scoreInSample(next);
      crossValidate(next);
      summarize(next, &d.ladder.front());
    }
    next.evidence = deltaBicEffective(next.fit, cur.fit);
    describeRung(next, cases[0].model);
  }
  void progress(const std::string& line) override { say(line); }

  void say(const std::string& what) {
    if (!opt.progress) return;
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    std::fprintf(stderr, "diagnose: %s%zu shots: %s (%.0f s)\n", tag.c_str(), cases.size(), what.c_str(), s);
  }
};

}  // namespace

namespace {
// a forward step of the ladder from `cur`: every open candidate screened by a joint fit on the
// subset (all shots when the dataset is small), the best few by that screening fitted over every
// shot, where their evidence decides
std::vector<ladder::Option> Run::forward(Rung& cur, const std::vector<std::string>& open) {
  const DiagnoseTuning& T = kDiagnoseTuning;
  const int rung = int(d.ladder.size());
  const std::vector<std::string>& set = cur.laws;
  std::vector<Candidate> tried;
  std::vector<FitResult> fits;
  int n = 0;
  const int todo = int(open.size());
  const Clock::time_point rungStart = Clock::now();  // for the estimate of the time left only
  for (const std::string& c : open) {
    std::vector<std::string> with = set;
    with.push_back(c);
    FitResult f = fit(subset, with, set, cur.fit, subset.size() < cases.size() ? &quick : nullptr);
    Candidate dc;
    dc.name = c;
    dc.set = with;
    ++n;
    // evidence on the subset, against the rung's fit on the same shots
    double refRss = 0.0;
    for (size_t i : subset) refRss += cur.fit.cases[i].rmse * cur.fit.cases[i].rmse * cur.fit.cases[i].samples;
    dc.screenBic = LadderRules::subsetEvidence(f, refRss, int(f.params.size()) - int(cur.fit.params.size()));
    dc.screenRmse = f.rmse;
    dc.screenRefRmse = std::sqrt(refRss / std::max(1.0, double(f.residuals / 2)));
    const double spent = std::chrono::duration<double>(Clock::now() - rungStart).count();
    char buf[220];
    std::snprintf(buf, sizeof buf,
                  "rung %d, screening %d/%d %s on %zu shots: RMSE %.2f -> %.2f mm, dBIC %+.1f; about %.0f s left in "
                  "the screening",
                  rung, n, todo, c.c_str(), subset.size(), dc.screenRefRmse * 1e3, f.rmse * 1e3, dc.screenBic,
                  spent / n * (todo - n));
    say(buf);
    // on every shot already (a small dataset): the screening is the full fit
    if (subset.size() == cases.size()) score(dc, f, cur.fit);
    else dc.rmseAfter = NAN, valuesOf(dc, f);
    tried.push_back(std::move(dc));
    fits.push_back(std::move(f));
  }
  // the best screened candidates fitted fully over every shot, in order of evidence
  if (subset.size() < cases.size()) {
    std::vector<size_t> screened(tried.size());
    for (size_t i = 0; i < screened.size(); ++i) screened[i] = i;
    std::stable_sort(screened.begin(), screened.end(),
                     [&](size_t a, size_t b) { return tried[a].screenBic < tried[b].screenBic; });
    int full = 0;
    for (size_t i : screened) {
      // ranked by the screening, judged on every shot: 16 shots hold far fewer independent
      // residuals than the dataset, so the screening's evidence ranks but does not decide
      if (!(tried[i].screenRmse < tried[i].screenRefRmse) || full >= T.forwardCandidates) continue;
      ++full;
      fits[i] = fit(allShots(), tried[i].set, set, cur.fit);
      score(tried[i], fits[i], cur.fit);
      char buf[200];
      std::snprintf(buf, sizeof buf, "rung %d, full fit of %s: RMSE %.2f mm, dBIC %+.1f%s", rung,
                    tried[i].name.c_str(), fits[i].rmse * 1e3, tried[i].deltaBic,
                    tried[i].decisive ? " (decisive)" : "");
      say(buf);
    }
  }
  // the options: the fully fitted ones, in candidate order
  std::vector<ladder::Option> options;
  for (size_t i = 0; i < tried.size(); ++i)
    if (tried[i].fullFit) options.push_back({tried[i].name, tried[i].set, fits[i]});
  // the record, best first: fully fitted first (by their evidence over all shots), then the rest
  // by the screening's
  std::vector<size_t> order(tried.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (tried[a].fullFit != tried[b].fullFit) return tried[a].fullFit;
    return tried[a].fullFit ? tried[a].deltaBic < tried[b].deltaBic : tried[a].screenBic < tried[b].screenBic;
  });
  cur.tried.clear();
  for (size_t oi : order) cur.tried.push_back(std::move(tried[oi]));
  return options;
}

// the ladder (steps 1-5) on `cases` with the choice folds `fold`
DatasetDiagnosis climb(std::vector<FitCase>& cases, const DatasetDiagnoseOptions& opt, const std::vector<int>& fold,
                       const std::string& tag) {
  DatasetDiagnosis d;
  Run run(cases, opt, d);
  run.tag = tag;
  for (const FitCase& c : cases) d.shots.push_back(c.name);
  d.fold = fold;
  d.folds = fold.empty() ? 0 : *std::max_element(fold.begin(), fold.end()) + 1;

  // candidates, as for one shot (the first scene's laws: every shot of a dataset shares them)
  d.candidates = candidateNames(cases[0].model, &d.notTested);
  d.candidates = diagnosis::onlyCandidates(d.candidates, opt.only, "these scenes");
  for (const ActiveLaw& a : cases[0].model.laws)
    if (!a.info.empty()) run.own.push_back(a.label);

  // 1. the baseline: every strike from scratch under the scenes' physics
  {
    std::vector<FreeParam> params;
    std::vector<FitCase> cs = run.casesAt(run.allShots(), {}, nullptr, {}, params);
    Rung r;
    r.fit = fitPhysics(cs, params, run.fo, nullptr);
    d.evals += r.fit.evals;
    d.noiseFloor = run.ladderRules.floor = r.fit.noiseFloor;
    for (size_t i = 0; i < cases.size(); ++i) {
      const int b = r.fit.cases[i].initial.ball;
      d.cueBall.push_back(b >= 0 ? cases[i].before.ids[size_t(b)] : std::string());
    }
    run.scoreInSample(r);
    run.say("baseline: RMSE " + std::to_string(r.fit.rmse * 1e3) + " mm");
    run.crossValidate(r);
    run.summarize(r, nullptr);
    describeRung(r, cases[0].model);
    d.ladder.push_back(std::move(r));
  }

  // 2-4. the rungs: forward steps, each with its held-out gate and backward step
  ladder::climb(run, d.ladder, d.candidates, opt.maxRungs);
  d.set = d.ladder.back().laws;

  // 5. the verdict
  d.verdict = verdictOf(d.ladder, run.ladderRules, cases[0].model, cases.size(),
                        [](const Rung& r) { return std::isfinite(r.all.median) ? r.all.median : r.fit.rmse; });
  // the cases get the final physics and strikes
  {
    std::vector<FreeParam> params;
    std::vector<FitCase> cs = run.casesAt(run.allShots(), d.set, &d.ladder.back().fit, d.set, params);
    for (size_t i = 0; i < cases.size(); ++i) cases[i].model = cs[i].model;
  }
  if (!cases.empty()) d.local = localEffects(cases[0].model, d.set, &d.ladder.back().fit);
  d.seconds = std::chrono::duration<double>(Clock::now() - run.start).count();
  return d;
}

// copies of the cases `idx`, with the physics a ladder ended with (its cases' models: the set's
// laws on, the fitted values set)
std::vector<FitCase> withPhysicsOf(const std::vector<FitCase>& cases, const std::vector<size_t>& idx, const Model& from) {
  std::vector<FitCase> out;
  for (size_t i : idx) {
    FitCase c = cases[i];
    c.model.params = from.params;
    c.model.laws = from.laws;
    out.push_back(std::move(c));
  }
  return out;
}

// step 6: every outer fold's ladder on the other folds, its shots scored under what it chose
void nestedValidation(std::vector<FitCase>& cases, const DatasetDiagnoseOptions& opt, DatasetDiagnosis& d) {
  NestedValidation& nv = d.nested;
  const size_t n = cases.size();
  nv.folds = opt.outerFolds;
  nv.foldBy = opt.foldBy;
  nv.fold = assignFolds(n, opt.outerFolds, opt.foldBy, opt.foldKeys);
  nv.refit.assign(n, NAN), nv.predict.assign(n, NAN), nv.refitBase.assign(n, NAN), nv.predictBase.assign(n, NAN);
  FitOptions fo = opt.fit;
  fo.jobs = std::max(1, opt.jobs);
  fo.progress = false;
  PredictionOptions po;
  po.window = opt.scoreWindow;
  po.jobs = fo.jobs;
  for (int k = 0; k < nv.folds; ++k) {
    std::vector<size_t> train, test;
    for (size_t i = 0; i < n; ++i) (nv.fold[i] == k ? test : train).push_back(i);
    std::vector<FitCase> tc;
    std::vector<std::string> keys;
    for (size_t i : train) {
      tc.push_back(cases[i]);
      if (!opt.foldKeys.empty()) keys.push_back(opt.foldKeys[i]);
    }
    const std::string tag = "outer fold " + std::to_string(k + 1) + "/" + std::to_string(nv.folds) + ": ";
    const int inner = std::min(opt.folds, int(tc.size()));
    const std::vector<int> innerFold =
        assignFolds(tc.size(), inner, opt.foldBy == "field" && distinctCount(keys) < size_t(inner) ? "contiguous" : opt.foldBy,
                    keys);
    // the ladder's baseline physics: the scenes' own laws fitted on the training shots
    const Model sceneModel = tc[0].model;  // the climb leaves tc with the physics it fitted
    DatasetDiagnosis sub = climb(tc, opt, innerFold, tag);
    d.evals += sub.evals;
    NestedValidation::Fold f;
    f.set = sub.set;
    f.verdict = sub.verdict;
    const FitResult& last = sub.ladder.back().fit;
    for (size_t j = 0; j < last.params.size(); ++j) f.params.push_back({last.params[j].name, last.value[Eigen::Index(j)]});
    nv.perFold.push_back(f);
    // the fold's shots under the chosen physics, and under the baseline rung's
    for (int which = 0; which < 2; ++which) {
      const Model& m = which == 0 ? tc[0].model : sceneModel;
      std::vector<FitCase> held = withPhysicsOf(cases, test, m);
      if (which == 1) {
        // the baseline rung's own-law values (the scenes' physics when no law is on)
        const FitResult& b = sub.ladder.front().fit;
        for (FitCase& c : held)
          for (size_t j = 0; j < b.params.size(); ++j) setParam(c.model, b.params[j], b.value[Eigen::Index(j)]);
      }
      FitResult r = fitPhysics(held, {}, fo, nullptr);
      d.evals += r.evals;
      const std::vector<ShotPrediction> pr = predictShots(held, po);
      for (size_t j = 0; j < test.size(); ++j) {
        const size_t i = test[j];
        const int b = r.cases[j].initial.ball;
        const std::string id = b >= 0 ? cases[i].before.ids[size_t(b)] : std::string();
        (which == 0 ? nv.refit : nv.refitBase)[i] = cueOf(r.cases[j], id);
        (which == 0 ? nv.predict : nv.predictBase)[i] = pr[j].cue;
        d.evals += pr[j].evals;
      }
    }
    if (opt.progress)
      std::fprintf(stderr, "diagnose: %s%s; %zu held-out shots scored\n", tag.c_str(), verdictLine(sub.verdict).c_str(), test.size());
  }
  nv.refitQ = quartilesOf(nv.refit), nv.predictQ = quartilesOf(nv.predict);
  nv.refitBaseQ = quartilesOf(nv.refitBase), nv.predictBaseQ = quartilesOf(nv.predictBase);
  for (size_t i = 0; i < n; ++i) {
    nv.refitBetter += nv.refit[i] < nv.refitBase[i] ? 1 : 0;
    nv.predictBetter += nv.predict[i] < nv.predictBase[i] ? 1 : 0;
  }
  // the spread of the final set's parameters over the folds
  const FitResult& fin = d.ladder.back().fit;
  for (size_t j = 0; j < fin.params.size(); ++j) {
    NestedValidation::Spread sp;
    sp.name = fin.params[j].name;
    std::vector<double> have;
    for (const NestedValidation::Fold& f : nv.perFold) {
      double v = NAN;
      for (const auto& [name, value] : f.params)
        if (name == sp.name) v = value;
      sp.values.push_back(v);
      if (std::isfinite(v)) have.push_back(v);
    }
    if (!have.empty()) {
      double m = 0.0, ss = 0.0;
      for (double v : have) m += v;
      m /= double(have.size());
      for (double v : have) ss += (v - m) * (v - m);
      sp.mean = m;
      sp.sd = have.size() > 1 ? std::sqrt(ss / double(have.size() - 1)) : NAN;
      if (have.size() == nv.perFold.size() && have.size() > 1)
        sp.jackknife = std::sqrt(double(have.size() - 1) / double(have.size()) * ss);
    }
    nv.spread.push_back(sp);
  }
}
}  // namespace

DatasetDiagnosis diagnoseDataset(std::vector<FitCase>& cases, const DatasetDiagnoseOptions& given) {
  if (cases.size() < 2) throw InputError("--folds", "cross-validation needs at least 2 shots");
  DatasetDiagnoseOptions opt = given;
  if (opt.outerFolds < 0) opt.outerFolds = defaultOuterFolds(cases.size());
  // every outer training fold needs shots for its own choice folds
  if (opt.outerFolds >= 2 && int(cases.size()) < 2 * opt.outerFolds)
    throw InputError("--folds", std::to_string(opt.outerFolds) + " outer folds need at least " +
                                    std::to_string(2 * opt.outerFolds) + " shots (found " +
                                    std::to_string(cases.size()) + "); --folds 0 skips the held-out score");
  const int inner = std::clamp(opt.folds, 2, int(cases.size()));
  // the scenes' physics, as every outer fold's ladder starts from it (the climb below leaves the
  // cases with the physics it fitted on all shots)
  const std::vector<FitCase> asLoaded = opt.outerFolds >= 2 ? cases : std::vector<FitCase>{};
  DatasetDiagnosis d = climb(cases, opt, assignFolds(cases.size(), inner, opt.foldBy, opt.foldKeys), "");
  if (opt.outerFolds >= 2) {
    const Clock::time_point start = Clock::now();  // reported only
    std::vector<FitCase> copy = asLoaded;
    nestedValidation(copy, opt, d);
    d.seconds += std::chrono::duration<double>(Clock::now() - start).count();
  }
  return d;
}

}  // namespace carom
