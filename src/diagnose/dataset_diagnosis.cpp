// diagnoseDataset(): the ladder over a dataset, cross-validated (dataset_diagnosis.h).
#include "carom/diagnose/dataset_diagnosis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "carom/core/error.h"
#include "carom/diagnose/tuning.h"
#include "carom/physics/law.h"
#include "diagnose/diagnose_stages.h"

namespace carom {

Quartiles quartilesOf(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  Quartiles q;
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  // linear interpolation between order statistics (type 7, the default of R and numpy)
  auto at = [&](double p) {
    const double h = p * double(v.size() - 1);
    const size_t lo = size_t(std::floor(h));
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - double(lo)) * (v[hi] - v[lo]);
  };
  q.q1 = at(0.25), q.median = at(0.5), q.q3 = at(0.75);
  return q;
}

namespace {

using Clock = std::chrono::steady_clock;

std::string joined(const std::vector<std::string>& set) {
  std::string s;
  for (const std::string& n : set) s += (s.empty() ? "" : "+") + n;
  return s.empty() ? "baseline" : s;
}

struct Run {
  Run(const std::vector<FitCase>& c, const DatasetDiagnoseOptions& o, DatasetDiagnosis& out)
      : cases(c), opt(o), d(out) {
    fo = opt.fit;
    fo.jobs = std::max(1, opt.jobs);
    fo.progress = false;
    fo.profileStrikes = FitOptions::ProfileStrikes::RefineOnMotion;
    // the screening subset: shots spread evenly over the name order
    const size_t n = cases.size(), m = std::min(n, size_t(std::max(1, kDiagnoseTuning.datasetScreenShots)));
    for (size_t k = 0; k < m; ++k) subset.push_back(k * n / m);
  }
  const std::vector<FitCase>& cases;  // as loaded: the scenes' physics
  const DatasetDiagnoseOptions& opt;
  DatasetDiagnosis& d;
  FitOptions fo;
  std::vector<size_t> subset;    // the shots the candidates are screened on
  std::vector<std::string> own;  // the scenes' own laws: fitted in every rung
  double floor = 0.0;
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
    FitResult r = fitPhysics(cs, params, o, &strikes);
    d.evals += r.evals;
    return r;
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
  bool reprofile(DatasetRung& r) {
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
                    joined(r.laws).c_str(), r.fit.rmse * 1e3, f.rmse * 1e3,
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

  double cueRmse(const CaseFit& cf, size_t shot) const {
    for (const auto& [id, e] : cf.ballRmse)
      if (id == d.cueBall[shot]) return e;
    return cf.rmse;
  }

  // in-sample scores of a fit over every shot
  void scoreInSample(DatasetRung& r) const {
    r.shots.assign(cases.size(), ShotScore{});
    for (size_t i = 0; i < cases.size(); ++i) {
      r.shots[i].cue = cueRmse(r.fit.cases[i], i);
      r.shots[i].all = r.fit.cases[i].rmse;
    }
  }

  // K-fold cross-validation of `set`, its in-sample fit `inSample` as the start of every fold
  void crossValidate(DatasetRung& r) {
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
      const FitResult trained = fit(train, r.laws, r.laws, r.fit);
      // `trained` holds the training shots only: its values are what the held-out shots get
      const FitResult held = heldOut(test, r.laws, trained);
      for (size_t j = 0; j < test.size(); ++j) {
        r.shots[test[j]].cueHeldOut = cueRmse(held.cases[j], test[j]);
        r.shots[test[j]].allHeldOut = held.cases[j].rmse;
      }
      progress("cross-validation of " + joined(r.laws) + ", fold " + std::to_string(k + 1) + "/" +
               std::to_string(d.folds));
    }
  }

  void summarize(DatasetRung& r, const DatasetRung* base) const {
    std::vector<double> cue, all, cueOut, allOut;
    for (const ShotScore& s : r.shots)
      cue.push_back(s.cue), all.push_back(s.all), cueOut.push_back(s.cueHeldOut), allOut.push_back(s.allHeldOut);
    r.cue = quartilesOf(cue), r.all = quartilesOf(all);
    r.cueHeldOut = quartilesOf(cueOut), r.allHeldOut = quartilesOf(allOut);
    r.improved = 0;
    if (base)
      for (size_t i = 0; i < r.shots.size(); ++i) r.improved += r.shots[i].cue < base->shots[i].cue ? 1 : 0;
  }

  bool decisive(const FitResult& f, const FitResult& ref) const {
    const DiagnoseTuning& T = kDiagnoseTuning;
    const double explained = std::sqrt(std::max(0.0, ref.rmse * ref.rmse - f.rmse * f.rmse));
    return deltaBicEffective(f, ref) < -T.decisiveEvidence && explained >= T.minExplainedFloors * floor;
  }

  static std::vector<std::pair<std::string, double>> valuesOf(const FitResult& f) {
    std::vector<std::pair<std::string, double>> v;
    for (size_t k = 0; k < f.params.size(); ++k) v.push_back({f.params[k].name, f.value[Eigen::Index(k)]});
    return v;
  }

  // a candidate's numbers from its fit over every shot, against the rung's fit `ref`
  void score(DatasetCandidate& dc, const FitResult& f, const FitResult& ref) const {
    dc.rmseAfter = f.rmse;
    dc.deltaBic = deltaBicEffective(f, ref);
    dc.failed = f.rmse > ref.rmse * (1.0 + kDiagnoseTuning.failedFitShare);
    dc.decisive = !dc.failed && decisive(f, ref);
    dc.fullFit = true;
    dc.params = valuesOf(f);
  }

  void progress(const std::string& what) {
    if (!opt.progress) return;
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    std::fprintf(stderr, "diagnose: %zu shots: %s (%.0f s)\n", cases.size(), what.c_str(), s);
  }
};

}  // namespace

DatasetDiagnosis diagnoseDataset(std::vector<FitCase>& cases, const DatasetDiagnoseOptions& opt) {
  const DiagnoseTuning& T = kDiagnoseTuning;
  if (cases.empty()) throw InputError("diagnose", "no shots");
  DatasetDiagnosis d;
  Run run(cases, opt, d);
  for (const FitCase& c : cases) d.shots.push_back(c.name);
  d.folds = std::clamp(opt.folds, 2, std::max(2, int(cases.size())));
  if (cases.size() < 2) throw InputError("--folds", "cross-validation needs at least 2 shots");
  for (size_t i = 0; i < cases.size(); ++i) d.fold.push_back(int(i % size_t(d.folds)));

  // candidates, as for one shot (the first scene's laws: every shot of a dataset shares them)
  d.candidates = candidateNames(cases[0].model, &d.notTested);
  d.candidates = diagnosis::onlyCandidates(d.candidates, opt.only, "these scenes");
  for (const ActiveLaw& a : cases[0].model.laws)
    if (!a.info.empty()) run.own.push_back(a.label);

  // 1. the baseline: every strike from scratch under the scenes' physics
  {
    std::vector<FreeParam> params;
    std::vector<FitCase> cs = run.casesAt(run.allShots(), {}, nullptr, {}, params);
    DatasetRung r;
    r.fit = fitPhysics(cs, params, run.fo, nullptr);
    d.evals += r.fit.evals;
    d.noiseFloor = run.floor = r.fit.noiseFloor;
    for (size_t i = 0; i < cases.size(); ++i) {
      const int b = r.fit.cases[i].initial.ball;
      d.cueBall.push_back(b >= 0 ? cases[i].before.ids[size_t(b)] : std::string());
    }
    run.scoreInSample(r);
    run.progress("baseline: RMSE " + std::to_string(r.fit.rmse * 1e3) + " mm");
    run.crossValidate(r);
    run.summarize(r, nullptr);
    d.ladder.push_back(std::move(r));
  }

  // 2-4. the rungs
  std::vector<std::string> set;
  for (int rung = 0; rung < opt.maxRungs; ++rung) {
    DatasetRung& cur = d.ladder.back();
    std::vector<DatasetCandidate> tried;
    std::vector<FitResult> fits;
    int n = 0, todo = 0;
    const Clock::time_point rungStart = Clock::now();  // for the estimate of the time left only
    for (const std::string& c : d.candidates)
      if (std::all_of(set.begin(), set.end(), [&](const std::string& s) { return diagnosis::compatible(s, c); }))
        ++todo;
    for (const std::string& c : d.candidates) {
      if (!std::all_of(set.begin(), set.end(), [&](const std::string& s) { return diagnosis::compatible(s, c); }))
        continue;
      std::vector<std::string> with = set;
      with.push_back(c);
      // screened by a full fit on the subset (all shots when the dataset is small)
      FitResult f = run.fit(run.subset, with, set, cur.fit);
      DatasetCandidate dc;
      dc.name = c;
      dc.set = with;
      ++n;
      // evidence on the subset, against the rung's fit on the same shots
      double refRss = 0.0;
      for (size_t i : run.subset) refRss += cur.fit.cases[i].rmse * cur.fit.cases[i].rmse * cur.fit.cases[i].samples;
      const double nEff = f.effectiveResiduals();
      const int added = int(f.params.size()) - int(cur.fit.params.size());
      dc.screenBic = nEff * std::log(std::max(f.rss, 1e-300) / std::max(refRss, 1e-300)) + added * std::log(nEff);
      const double refRmse = std::sqrt(refRss / std::max(1.0, double(f.residuals / 2)));
      dc.screenRmse = f.rmse;
      dc.screenRefRmse = refRmse;
      const double spent = std::chrono::duration<double>(Clock::now() - rungStart).count();
      char buf[220];
      std::snprintf(buf, sizeof buf,
                    "rung %d, screening %d/%d %s on %zu shots: RMSE %.2f -> %.2f mm, dBIC %+.1f; about %.0f s left in "
                    "the screening",
                    rung + 1, n, todo, c.c_str(), run.subset.size(), refRmse * 1e3, f.rmse * 1e3, dc.screenBic,
                    spent / n * (todo - n));
      run.progress(buf);
      // on every shot already (a small dataset): the screening is the full fit
      if (run.subset.size() == cases.size()) run.score(dc, f, cur.fit);
      else dc.rmseAfter = NAN, dc.params = Run::valuesOf(f);
      tried.push_back(std::move(dc));
      fits.push_back(std::move(f));
    }
    // the best screened candidates fitted fully over every shot, in order of evidence
    if (run.subset.size() < cases.size()) {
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
        fits[i] = run.fit(run.allShots(), tried[i].set, set, cur.fit);
        run.score(tried[i], fits[i], cur.fit);
        char buf[200];
        std::snprintf(buf, sizeof buf, "rung %d, full fit of %s: RMSE %.2f mm, dBIC %+.1f%s", rung + 1,
                      tried[i].name.c_str(), fits[i].rmse * 1e3, tried[i].deltaBic,
                      tried[i].decisive ? " (decisive)" : "");
        run.progress(buf);
      }
    }
    // best first
    std::vector<size_t> order(tried.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    // fully fitted first (by their evidence over all shots), then the rest by the screening's
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      if (tried[a].fullFit != tried[b].fullFit) return tried[a].fullFit;
      return tried[a].fullFit ? tried[a].deltaBic < tried[b].deltaBic : tried[a].screenBic < tried[b].screenBic;
    });
    // the best decisive ones, taken only when the held-out error falls too
    std::optional<DatasetRung> next;
    int checked = 0;
    for (size_t oi : order) {
      DatasetCandidate& dc = tried[oi];
      if (!dc.decisive || !dc.fullFit || checked >= T.forwardCandidates) continue;
      ++checked;
      DatasetRung r;
      r.laws = dc.set;
      r.added = dc.name;
      r.fit = fits[oi];
      r.evidence = dc.deltaBic;
      run.scoreInSample(r);
      run.crossValidate(r);
      run.summarize(r, &d.ladder.front());
      dc.heldOutChecked = true;
      dc.heldOutCueMedian = r.cueHeldOut.median;
      if (r.cueHeldOut.median < cur.cueHeldOut.median) {
        next = std::move(r);
        break;
      }
    }
    std::vector<DatasetCandidate> sorted;
    for (size_t oi : order) sorted.push_back(tried[oi]);
    cur.tried = std::move(sorted);
    if (!next) break;

    // backward step: an earlier member no longer decisive with the new one in is dropped
    for (size_t m = 0; next->laws.size() > 1 && m + 1 < next->laws.size();) {
      std::vector<std::string> without = next->laws;
      without.erase(without.begin() + long(m));
      FitResult f = run.fit(run.allShots(), without, next->laws, next->fit);
      run.progress("backward step: " + joined(without));
      if (run.decisive(next->fit, f)) {
        ++m;
        continue;
      }
      next->dropped.push_back(next->laws[m]);
      next->laws = without;
      next->fit = std::move(f);
      run.scoreInSample(*next);
      run.crossValidate(*next);
      run.summarize(*next, &d.ladder.front());
    }
    if (opt.reprofile && run.reprofile(*next)) {
      next->evidence = deltaBicEffective(next->fit, cur.fit);
      run.scoreInSample(*next);
      run.crossValidate(*next);
      run.summarize(*next, &d.ladder.front());
    }
    set = next->laws;
    d.ladder.push_back(std::move(*next));
  }
  d.set = set;

  // 5. the verdict
  const DatasetRung& base = d.ladder.front();
  const DatasetRung& last = d.ladder.back();
  const double floors = d.noiseFloor > 0.0 ? last.fit.rmse / d.noiseFloor : INFINITY;
  char buf[512];
  if (set.empty()) {
    if (base.fit.rmse <= T.floorFactor * d.noiseFloor) {
      d.verdict = "no missing effect";
      std::snprintf(buf, sizeof buf,
                    "The baseline is at the noise floor over the %zu shots (RMSE %.2f mm, floor %.2f mm) and no "
                    "candidate passes the evidence threshold.",
                    cases.size(), base.fit.rmse * 1e3, d.noiseFloor * 1e3);
    } else {
      std::snprintf(buf, sizeof buf, "no candidate explains the error (RMSE %.1f mm, %.0f noise floors)",
                    base.fit.rmse * 1e3, floors);
      d.verdict = buf;
      std::snprintf(buf, sizeof buf,
                    "No candidate is decisive and lowers the held-out error: the baseline leaves %.1f mm (%.0f noise "
                    "floors) over the %zu shots, median cue-ball RMSE %.1f cm.",
                    base.fit.rmse * 1e3, floors, cases.size(), base.cue.median * 100);
    }
  } else {
    d.verdict = "most likely missing: " + joined(set);
    std::snprintf(
        buf, sizeof buf,
        "%s over the %zu shots: median cue-ball RMSE %.1f -> %.1f cm in sample, %.1f -> %.1f cm held out "
        "(%d folds)%s.",
        joined(set).c_str(), cases.size(), base.cue.median * 100, last.cue.median * 100, base.cueHeldOut.median * 100,
        last.cueHeldOut.median * 100, d.folds,
        last.fit.rmse > T.floorFactor * d.noiseFloor
            ? (", it explains part: " + std::to_string(int(std::lround(floors))) + " noise floors remain").c_str()
            : "");
  }
  d.sentence = buf;
  // the cases get the final physics and strikes
  {
    std::vector<FreeParam> params;
    std::vector<FitCase> cs = run.casesAt(run.allShots(), set, &last.fit, set, params);
    for (size_t i = 0; i < cases.size(); ++i) cases[i].model = cs[i].model;
  }
  d.seconds = std::chrono::duration<double>(Clock::now() - run.start).count();
  return d;
}

}  // namespace carom
