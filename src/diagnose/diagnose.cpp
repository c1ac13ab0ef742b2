#include "carom/diagnose/diagnose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>

#include "carom/core/error.h"
#include "carom/diagnose/noise.h"
#include "carom/physics/evolve.h"
#include "carom/physics/law.h"

namespace carom {
namespace {
constexpr const char* kParamCandidates[] = {"mu_cloth", "M_R", "M_z", "e_ball", "eps"};

bool lawIsOn(const Model& m, const Law* l) {
  for (const ActiveLaw& a : m.laws)
    if (a.law == l) return true;
  return false;
}
bool kindReplaced(const Model& m, LawKind k) {
  for (const ActiveLaw& a : m.laws)
    if (a.law && a.law->kind == k) return true;
  return false;
}

// the shot of a fitted initial state under `model`
Shot simulateFit(const Model& model, const InitialFit& f) {
  EvolveOptions eo;
  eo.strikeBall = f.ball;
  return simulate(model, f.state, eo);
}

// RMSE of a fitted initial state under `model` over the whole measurement
double rmseUnder(const Model& model, const FitCase& c, const InitialFit& f) {
  const SampleSet ss = flattenSamples(c.measured, c.before.ids);
  if (ss.t.empty()) return INFINITY;
  EvolveOptions eo;
  eo.strikeBall = f.ball;
  eo.maxTime = c.measured.t1() - f.timeOffset + 0.05;
  Eigen::VectorXd r;
  positionResiduals(model, simulate(model, f.state, eo), ss, f.timeOffset, r);
  return r.allFinite() ? std::sqrt(r.squaredNorm() / double(ss.t.size())) : INFINITY;
}

// `model` with the named candidates (turned on where needed) at a fit's values, in its order
Model withFitted(Model model, const std::vector<std::string>& names, const FitResult& f) {
  const std::vector<FreeParam> ps = resolveFreeParams(model, names, "diagnose");
  for (size_t k = 0; k < ps.size() && k < size_t(f.value.size()); ++k) setParam(model, ps[k], f.value[Eigen::Index(k)]);
  return model;
}

// indices of the candidates, best (lowest delta BIC) first
std::vector<size_t> bicOrder(const std::vector<CandidateResult>& rs) {
  std::vector<size_t> order(rs.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rs[a].deltaBic < rs[b].deltaBic; });
  return order;
}

std::string fmtValue(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// along/cross split, growth and place of the error in each segment that leaves the floor
std::vector<Localized> localize(const Model& model, const Shot& shot, const Comparison& c,
                                const Measurement& m, double threshold) {
  std::vector<Localized> out;
  for (const SegmentErrors& sg : c.segments) {
    if (sg.samples < 4 || sg.rmse <= threshold) continue;
    const BallErrors* be = nullptr;
    for (const BallErrors& b : c.balls)
      if (b.ball == c.ids[size_t(sg.ball)]) be = &b;
    const Track* tr = be ? m.find(be->ball) : nullptr;
    if (!be || !tr) continue;
    Localized L;
    L.ball = be->ball;
    L.from = sg.from;
    L.to = sg.to;
    L.t0 = sg.t0;
    L.t1 = sg.t1;
    L.rmse = sg.rmse;
    double sa = 0, sc = 0, ss = 0, sAll = 0, wsum = 0;
    Vec2 cen = Vec2::Zero();
    std::vector<double> tau, err;
    for (size_t k = 0; k < be->t.size(); ++k) {
      const double t = be->t[k];
      if (t < sg.t0 || t > sg.t1) continue;
      const BallState s = shot.stateAt(model, sg.ball, t - c.timeOffset);
      const Vec2 e = be->sim[k] - tr->positionAt(t);  // simulated minus measured
      const Vec2 dir = s.v.norm() > 1e-6 ? Vec2(s.v.normalized()) : Vec2(1.0, 0.0);
      const double along = e.dot(dir), cross = dir.x() * e.y() - dir.y() * e.x();
      sa += along * along;
      sc += cross * cross;
      sAll += e.squaredNorm();
      if (s.phase == Phase::Sliding) ss += e.squaredNorm();
      cen += e.norm() * be->sim[k];
      wsum += e.norm();
      tau.push_back(t - sg.t0);
      err.push_back(e.norm());
    }
    const int n = int(tau.size());
    if (n < 4) continue;
    L.alongRms = std::sqrt(sa / n);
    L.crossRms = std::sqrt(sc / n);
    L.slidingShare = sAll > 0 ? ss / sAll : 0.0;
    L.centroid = wsum > 0 ? Vec2(cen / wsum) : Vec2::Zero();
    // growth: the error at the start against its rise; linear against quadratic least squares
    Eigen::MatrixXd A1(n, 2), A2(n, 3);
    Eigen::VectorXd y(n);
    for (int k = 0; k < n; ++k) {
      const double tk = tau[size_t(k)];
      A1(k, 0) = 1, A1(k, 1) = tk;
      A2(k, 0) = 1, A2(k, 1) = tk, A2(k, 2) = tk * tk;
      y[k] = err[size_t(k)];
    }
    const Eigen::VectorXd c1 = A1.colPivHouseholderQr().solve(y), c2 = A2.colPivHouseholderQr().solve(y);
    const double r1 = (A1 * c1 - y).squaredNorm(), r2 = (A2 * c2 - y).squaredNorm();
    const double rise = std::abs(c1[1]) * (tau.back() - tau.front());
    if (c1[0] > 2.0 * threshold && rise < 0.5 * c1[0]) L.growth = "jump at the impact";
    else if (rise < threshold) L.growth = "flat";
    else if (r2 < 0.7 * r1 && c2[2] > 0) L.growth = "quadratic";
    else L.growth = "linear";
    char b[500];
    std::snprintf(b, sizeof b,
                  "%s, %s -> %s (t = %.2f-%.2f s): RMSE %.1f mm (%s: along %.1f, across %.1f mm), %s%s, "
                  "centred near (%.2f, %.2f) m",
                  L.ball.c_str(), L.from.c_str(), L.to.c_str(), L.t0, L.t1, L.rmse * 1e3,
                  L.alongRms > 2.0 * L.crossRms ? "along-track" : L.crossRms > 2.0 * L.alongRms ? "cross-track" : "mixed",
                  L.alongRms * 1e3, L.crossRms * 1e3, L.growth.c_str(),
                  L.slidingShare > 0.8 ? ", only while sliding" : "", L.centroid.x(), L.centroid.y());
    L.character = b;
    out.push_back(L);
  }
  return out;
}

// Fits one candidate (with the candidates already chosen) from its starting values.
// The first strike: `init` when given; else a strike fitted from scratch under the candidate's
// starting values, as `carom fit` does: `fresh` (fitted under the physics before the
// candidate) when the candidate at its starting values leaves that strike's shot unchanged (a
// law whose defaults do nothing), else one fitted anew. A strike fitted over the whole shot
// under the wrong physics bends to hide the error, and is a worse start than one fitted to the
// first runs of the shot.
CandidateResult runCandidate(const FitCase& base, const std::vector<std::string>& chosen,
                             const std::string& name, const InitialFit* init, const InitialFit& fresh,
                             const FitResult& before, const FitOptions& fo, FitResult* fitOut) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<FitCase> cs = {base};
  std::vector<std::string> names = chosen;
  names.push_back(name);
  const std::vector<FreeParam> all = resolveFreeParams(cs[0].model, names, "diagnose");
  std::vector<InitialFit> inits = {init ? *init : fresh};
  if (!init) {
    const double same = rmseUnder(base.model, cs[0], fresh), now = rmseUnder(cs[0].model, cs[0], fresh);
    if (!(std::abs(now - same) <= 1e-9 * std::max(same, 1e-12))) {
      InitialFitOptions io = fo.initial;
      io.ball = base.ball >= 0 ? base.ball : fresh.ball;
      const InitialFit f0 = fitInitialState(cs[0].model, cs[0].before, cs[0].measured, io);
      if (f0.ok) inits[0] = f0;
    }
  }
  FitResult f = fitPhysics(cs, all, fo, &inits);
  CandidateResult r;
  r.name = name;
  r.isParameter = findLaw(name) == nullptr;
  // report the candidate's own parameters
  std::vector<FreeParam> own = resolveFreeParams(cs[0].model, {name}, "diagnose");
  for (const FreeParam& p : own)
    for (size_t k = 0; k < f.params.size(); ++k)
      if (f.params[k].law == p.law && f.params[k].index == p.index && (p.law.empty() ? f.params[k].name == p.name : true)) {
        r.paramNames.push_back(p.name);
        r.values.push_back(f.value[Eigen::Index(k)]);
        r.stdErr.push_back(f.stdErr[Eigen::Index(k)]);
        r.units.push_back(p.unit);
      }
  r.rmseBefore = before.rmse;
  r.rmseAfter = f.rmse;
  r.deltaBic = f.bic() - before.bic();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (fitOut) *fitOut = std::move(f);
  return r;
}
}  // namespace

std::vector<std::string> candidateNames(const Model& model, std::vector<std::string>* notTested) {
  std::vector<std::string> out;
  for (const Law* l : registeredLaws()) {
    if (lawIsOn(model, l)) continue;
    if (l->params.empty()) continue;  // formula effects are the user's own
    if (l->kind == LawKind::Shot) {
      if (notTested)
        notTested->push_back(std::string(l->name) + ": a deflection at the cue is absorbed by the fitted aim");
      continue;
    }
    if ((l->kind == LawKind::CushionImpact || l->kind == LawKind::BallImpact) && kindReplaced(model, l->kind)) {
      if (notTested) notTested->push_back(std::string(l->name) + ": another law already replaces that impact rule");
      continue;
    }
    out.push_back(l->name);
  }
  for (const char* p : kParamCandidates) out.push_back(p);
  return out;
}

Diagnosis diagnose(const FitCase& shot, const DiagnoseOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  Diagnosis d;
  d.noiseFloor = estimateNoise(shot.measured).rms;
  std::vector<std::string> names = candidateNames(shot.model, &d.notTested);
  if (!opt.only.empty()) {
    std::vector<std::string> keep;
    for (const std::string& n : names)
      if (std::find(opt.only.begin(), opt.only.end(), n) != opt.only.end()) keep.push_back(n);
    names = keep;
  }

  // the baseline: initial state only
  std::vector<FitCase> base = {shot};
  // the laws the scene itself turns on (the user's own additions) are fitted in every rung
  std::vector<std::string> own;
  for (const ActiveLaw& a : shot.model.laws)
    if (!a.info.empty()) own.push_back(a.label);
  std::vector<FreeParam> ownParams = resolveFreeParams(base[0].model, own, "diagnose");
  InitialFitOptions io = opt.fit.initial;
  io.ball = shot.ball;
  const InitialFit fresh = fitInitialState(shot.model, shot.before, shot.measured, io);
  if (!fresh.ok) throw InputError(shot.name, "cannot fit the initial state: " + fresh.message);
  const std::vector<InitialFit> freshInit = {fresh};
  FitResult b0 = fitPhysics(base, ownParams, opt.fit, &freshInit);
  d.evals += fresh.evals;
  d.evals += b0.evals;
  d.baselineRmse = b0.rmse;
  d.ladder.push_back({{}, b0.rmse, b0.bic(), {}});
  d.rungFits.push_back(b0);
  // the baseline's model: the scene's own laws at their fitted values
  d.baselineModel = withFitted(shot.model, own, b0);
  d.finalModel = d.baselineModel;
  if (opt.progress)
    std::fprintf(stderr, "diagnose: baseline RMSE %.2f mm, noise floor %.2f mm, %zu candidates\n",
                 b0.rmse * 1e3, d.noiseFloor * 1e3, names.size());

  // where the baseline leaves the data
  {
    const InitialFit& f = b0.cases[0].initial;
    const Shot s = simulateFit(d.baselineModel, f);
    CompareOptions co;
    co.timeOffset = f.timeOffset;
    const Comparison c = compareShot(d.baselineModel, s, shot.measured, co);
    d.firstDivergence = c.firstDivergence;
    d.localization =
        localize(d.baselineModel, s, c, shot.measured, std::max(c.threshold, opt.floorFactor * d.noiseFloor));
  }

  // rank every candidate against the baseline
  const double floor = opt.floorFactor * d.noiseFloor;
  std::vector<FitResult> fits(names.size());
  for (size_t k = 0; k < names.size(); ++k) {
    // from a strike fitted from scratch, then (unless done) from the baseline's: the lower wins
    CandidateResult r = runCandidate(shot, own, names[k], nullptr, fresh, b0, opt.fit, &fits[k]);
    // a profile refits the strike at every point (the start is moot); a fit at the floor is done
    if (!fits[k].profiled && r.rmseAfter > floor) {
      FitResult f2;
      CandidateResult r2 = runCandidate(shot, own, names[k], &b0.cases[0].initial, fresh, b0, opt.fit, &f2);
      r2.seconds += r.seconds;
      r.seconds = r2.seconds;
      if (r2.deltaBic < r.deltaBic) r = r2, fits[k] = std::move(f2);
    }
    if (opt.progress)
      std::fprintf(stderr, "diagnose: [%zu/%zu] %-26s RMSE %.2f -> %.2f mm, dBIC %+.1f (%.2f s)\n", k + 1,
                   names.size(), r.name.c_str(), r.rmseBefore * 1e3, r.rmseAfter * 1e3, r.deltaBic, r.seconds);
    d.ranking.push_back(r);
  }
  // A second pass for the leaders that stay above the floor.
  {
    const std::vector<size_t> order = bicOrder(d.ranking);
    for (size_t q = 0; q < order.size() && q < 3; ++q) {
      const size_t k = order[q];
      if (d.ranking[k].rmseAfter <= floor || fits[k].cases.empty()) continue;
      // A profile for cheap candidates of one or two parameters (impact laws and parameters,
      // which run on the exact evolver): the strike fitted from scratch at nearby values of each
      // parameter. Where the event sequence hangs on a parameter (eps, e_ball) the joint fit
      // stops in a neighbouring basin a few per cent off.
      FitCase from = shot;
      std::vector<std::string> with = own;
      with.push_back(names[k]);
      from.model = withFitted(shot.model, with, fits[k]);
      if (from.model.hasMotionEffects() || d.ranking[k].paramNames.size() > 2) continue;
      const std::vector<FreeParam> ps = resolveFreeParams(from.model, with, "diagnose");
      double bestRmse = fits[k].rmse;
      Model bestModel = from.model;
      InitialFit bestInit;
      for (size_t j = ps.size() - d.ranking[k].paramNames.size(); j < ps.size(); ++j)
        for (double step : {-0.05, -0.02, 0.02, 0.05}) {
          const double v = getParam(from.model, ps[j]);
          const double nv = std::clamp(v != 0.0 ? v * (1.0 + step) : step * (ps[j].hi - ps[j].lo), ps[j].lo, ps[j].hi);
          Model m = from.model;
          setParam(m, ps[j], nv);
          const InitialFit g = fitInitialState(m, shot.before, shot.measured, io);
          d.evals += g.evals;
          if (g.ok && g.rmse < bestRmse) bestRmse = g.rmse, bestModel = m, bestInit = g;
        }
      if (!bestInit.ok) continue;
      from.model = bestModel;
      FitResult f3;
      CandidateResult r3 = runCandidate(from, own, names[k], &bestInit, fresh, b0, opt.fit, &f3);
      r3.seconds += d.ranking[k].seconds;
      if (opt.progress)
        std::fprintf(stderr, "diagnose: profile %-26s RMSE %.2f -> %.2f mm (%.2f s)\n", names[k].c_str(),
                     d.ranking[k].rmseAfter * 1e3, r3.rmseAfter * 1e3, r3.seconds);
      if (r3.deltaBic < d.ranking[k].deltaBic) d.ranking[k] = r3, fits[k] = std::move(f3);
    }
  }
  {
    const std::vector<size_t> order = bicOrder(d.ranking);
    std::vector<CandidateResult> rs;
    std::vector<FitResult> fs;
    for (size_t k : order) rs.push_back(d.ranking[k]), fs.push_back(std::move(fits[k]));
    d.ranking = std::move(rs);
    fits = std::move(fs);
  }
  auto helps = [&](const CandidateResult& r, double rmseNow) {
    return r.deltaBic < -opt.minDeltaBic && r.rmseAfter < (1.0 - opt.minGain) * rmseNow;
  };
  // confounded with the best
  if (d.ranking.size() >= 2 && helps(d.ranking[0], b0.rmse))
    for (size_t k = 1; k < d.ranking.size(); ++k)
      if (helps(d.ranking[k], b0.rmse) &&
          std::abs(d.ranking[k].rmseAfter - d.ranking[0].rmseAfter) <
              opt.confoundedGap * std::min(d.ranking[k].rmseAfter, d.ranking[0].rmseAfter) + 0.1 * d.noiseFloor)
        d.confounded.push_back({d.ranking[0].name, d.ranking[k].name});

  // the ladder
  std::vector<std::string> chosen;  // candidates added by the ladder
  FitResult current = b0;
  if (b0.rmse > floor) {
    std::vector<CandidateResult> round = d.ranking;
    for (int rung = 0; rung < opt.maxRungs && !round.empty(); ++rung) {
      const CandidateResult& best = round.front();
      if (!helps(best, current.rmse)) break;
      // the fit with the chosen set (the first rung has it from the ranking)
      FitResult f;
      std::vector<std::string> with = own;
      with.insert(with.end(), chosen.begin(), chosen.end());
      if (rung == 0) f = fits[0];
      else runCandidate(shot, with, best.name, &current.cases[0].initial, fresh, current, opt.fit, &f);
      chosen.push_back(best.name);
      if (f.rmse > floor) {
        // before a second candidate is asked for, make sure this rung is not just a local
        // minimum: refit it once more from its result with more effort
        FitOptions thorough = opt.fit;
        thorough.starts = opt.fit.starts + 2;
        thorough.globalEvals = 3 * opt.fit.globalEvals;
        FitCase from = shot;  // starting at this rung's fitted values
        std::vector<std::string> all = with;
        all.push_back(best.name);
        from.model = withFitted(shot.model, all, f);
        FitResult f2;
        runCandidate(from, with, best.name, &f.cases[0].initial, fresh, current, thorough, &f2);
        if (f2.rmse < f.rmse) f = std::move(f2);
      }
      Rung r;
      r.laws = chosen;
      r.rmse = f.rmse;
      r.bic = f.bic();
      for (size_t k = 0; k < f.params.size(); ++k) r.params.push_back({f.params[k].name, f.value[Eigen::Index(k)]});
      d.ladder.push_back(r);
      current = f;
      d.rungFits.push_back(f);
      if (opt.progress) std::fprintf(stderr, "diagnose: rung %d: + %s, RMSE %.2f mm\n", rung + 1, best.name.c_str(), f.rmse * 1e3);
      if (f.rmse <= floor) break;
      // the next rung: the next best few of the first ranking, each with the chosen set
      std::vector<CandidateResult> next;
      int tried = 0;
      for (const CandidateResult& c : d.ranking) {
        if (std::find(chosen.begin(), chosen.end(), c.name) != chosen.end()) continue;
        // one rule per impact kind
        const Law* l = findLaw(c.name);
        bool clash = false;
        for (const std::string& ch : chosen) {
          const Law* lc = findLaw(ch);
          if (l && lc && l->kind == lc->kind && l->kind != LawKind::Motion) clash = true;
        }
        if (clash || tried >= 4) continue;
        ++tried;
        std::vector<std::string> withChosen = own;
        withChosen.insert(withChosen.end(), chosen.begin(), chosen.end());
        next.push_back(runCandidate(shot, withChosen, c.name, &current.cases[0].initial, fresh, current, opt.fit, nullptr));
      }
      std::stable_sort(next.begin(), next.end(),
                       [](const CandidateResult& a, const CandidateResult& b) { return a.deltaBic < b.deltaBic; });
      round = next;
    }
  }
  // the final model: the shot's model with the chosen candidates at their fitted values
  {
    std::vector<std::string> with = own;
    with.insert(with.end(), chosen.begin(), chosen.end());
    d.finalModel = withFitted(shot.model, with, current);
  }
  if (chosen.empty()) {
    d.verdict = "no missing effect";
    char b[300];
    if (b0.rmse <= floor)
      std::snprintf(b, sizeof b, "no missing effect: the error is at the noise floor (RMSE %.1f mm, floor %.1f mm)",
                    b0.rmse * 1e3, d.noiseFloor * 1e3);
    else
      std::snprintf(b, sizeof b, "no missing effect among the candidates: none lowers the error enough "
                    "(RMSE %.1f mm, floor %.1f mm)", b0.rmse * 1e3, d.noiseFloor * 1e3);
    d.sentence = b;
  } else {
    std::string joined;
    for (const std::string& c : chosen) joined += (joined.empty() ? "" : "+") + c;
    d.verdict = "most likely missing: " + joined;
    // "table_slope (slope_y = 6.1e-4 rad, error 23.4 -> 1.1 mm)"
    std::string detail;
    for (const CandidateResult& r : d.ranking)
      if (r.name == chosen.front()) {
        for (size_t k = 0; k < r.paramNames.size(); ++k)
          detail += (k ? ", " : "") + r.paramNames[k] + " = " + fmtValue(r.values[k]) + " " + r.units[k];
      }
    char b[600];
    std::snprintf(b, sizeof b, "most likely missing: %s (%s, error %.1f -> %.1f mm)", joined.c_str(), detail.c_str(),
                  b0.rmse * 1e3, d.ladder.back().rmse * 1e3);
    d.sentence = b;
  }
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return d;
}

}  // namespace carom
