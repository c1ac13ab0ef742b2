// Stage 3 of diagnose(): every candidate fitted alone (with the scene's own laws) and ranked by
// its evidence against the baseline.
//
// Starts. A strike fitted over the whole shot under the wrong physics bends to hide the error,
// and is a worse start than one fitted under the candidate; so each candidate is fitted from a
// strike fitted from scratch under its starting values (the baseline's fresh strike when the
// candidate there leaves the shot unchanged, a law whose defaults do nothing), and — unless its
// fit ran the profile (which refits the strike at every point) or reached the floor — again from
// the baseline's fitted strike; the better fit is kept. The leaders that stay above the floor,
// with one or two parameters on the exact evolver, then get a profile of the strike: where the
// event sequence hangs on a parameter (eps, e_ball) the joint fit stops in a neighbouring basin
// a few per cent off.
//
// The baseline is then refitted from the best candidates' strikes; when it finds a better basin,
// every candidate not decisive against it is refitted from it. Decisive candidates that fit
// about as well as the leader are refitted from each other's strike, so the order among them does
// not hang on where each fit stopped.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/tuning.h"
#include "carom/physics/evolve.h"
#include "carom/physics/law.h"
#include "diagnose/diagnose_stages.h"

namespace carom::diagnosis {
namespace {

// one candidate fitted from `model` (its starting values) and strike `init`
FitResult fitFrom(Context& c, const std::string& name, const Model& model, const InitialFit& init,
                  const FitOptions& fo) {
  std::vector<FitCase> cs = {c.shot};
  cs[0].model = model;
  std::vector<std::string> names = c.own;
  names.push_back(name);
  const std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, names, "diagnose");
  const std::vector<InitialFit> inits = {init};
  FitResult f = fitPhysics(cs, ps, fo, &inits);
  c.d.evals += f.evals;
  return f;
}

// the candidate's own parameters of a fit, for the ranking
Candidate resultOf(const Context& c, const std::string& name, const FitResult& f) {
  Candidate r;
  r.name = name;
  r.isParameter = findLaw(name) == nullptr;
  Model m = c.shot.model;
  const std::vector<FreeParam> own = resolveFreeParams(m, {name}, "diagnose");
  for (const FreeParam& p : own)
    for (size_t k = 0; k < f.params.size(); ++k)
      if (f.params[k].law == p.law && f.params[k].index == p.index &&
          (p.law.empty() ? f.params[k].name == p.name : true)) {
        r.paramNames.push_back(p.name);
        r.values.push_back(f.value[Eigen::Index(k)]);
        r.stdErr.push_back(f.stdErr[Eigen::Index(k)]);
        r.units.push_back(p.unit);
        r.status.push_back(f.status[k]);
      }
  r.rmseBefore = c.base.rmse;
  r.rmseAfter = f.rmse;
  r.deltaBic = c.evidence(f, c.base);
  r.plainDeltaBic = f.bic() - c.base.bic();
  r.decisive = c.decisive(f, c.base);
  return r;
}

// the candidate fitted from both starts (module comment)
FitResult fitCandidate(Context& c, const std::string& name) {
  // the scene's own laws at the baseline's values, the candidate at its starting values
  Model start = c.modelAt({}, c.base);
  std::vector<std::string> names = c.own;
  names.push_back(name);
  resolveFreeParams(start, names, "diagnose");
  InitialFit first = c.fresh;
  const double same = rmseUnder(c.d.baselineModel, c.shot, c.fresh), now = rmseUnder(start, c.shot, c.fresh);
  if (!(std::abs(now - same) <= 1e-9 * std::max(same, 1e-12))) {
    InitialFitOptions io = c.opt.fit.initial;
    io.ball = c.shot.ball >= 0 ? c.shot.ball : c.fresh.ball;
    const InitialFit f0 = fitInitialState(start, c.shot.before, c.shot.measured, io);
    c.d.evals += f0.evals;
    if (f0.ok) first = f0;
  }
  FitResult f = fitFrom(c, name, start, first, c.opt.fit);
  if (!f.profiled && f.rmse > kDiagnoseTuning.floorFactor * c.floor) {
    FitResult f2 = fitFrom(c, name, start, c.base.cases[0].initial, c.opt.fit);
    if (f2.rss < f.rss) f = std::move(f2);
  }
  return f;
}

// two candidates' fits end about equally well: the data cannot tell them apart
bool closeFits(const Context& c, const Candidate& a, const Candidate& b) {
  return std::abs(a.rmseAfter - b.rmseAfter) <
      kDiagnoseTuning.confoundedGap * std::min(a.rmseAfter, b.rmseAfter) + 0.1 * c.floor;
}

// the strike refitted at nearby values of each parameter; the fit restarted from the best
void profileLeader(Context& c, const std::string& name, size_t candidateParams) {
  FitResult& fit = c.fits[Context::key({name})];
  const Model from = c.modelAt({name}, fit);
  if (from.hasMotionEffects() || candidateParams > 2) return;
  std::vector<std::string> with = c.own;
  with.push_back(name);
  Model probe = from;
  const std::vector<FreeParam> ps = resolveFreeParams(probe, with, "diagnose");
  InitialFitOptions io = c.opt.fit.initial;
  io.ball = c.shot.ball;
  double bestRmse = fit.rmse;
  Model bestModel = from;
  InitialFit bestInit;
  for (size_t j = ps.size() - candidateParams; j < ps.size(); ++j)
    for (double step : kDiagnoseTuning.profileSteps) {
      const double v = getParam(from, ps[j]);
      const double nv = std::clamp(v != 0.0 ? v * (1.0 + step) : step * (ps[j].hi - ps[j].lo), ps[j].lo, ps[j].hi);
      Model m = from;
      setParam(m, ps[j], nv);
      const InitialFit g = fitInitialState(m, c.shot.before, c.shot.measured, io);
      c.d.evals += g.evals;
      if (g.ok && g.rmse < bestRmse) bestRmse = g.rmse, bestModel = m, bestInit = g;
    }
  if (!bestInit.ok) return;
  FitResult f3 = fitFrom(c, name, bestModel, bestInit, c.opt.fit);
  if (c.opt.progress)
    std::fprintf(stderr, "diagnose: profile %-26s RMSE %.2f -> %.2f mm\n", name.c_str(), fit.rmse * 1e3, f3.rmse * 1e3);
  if (f3.rss < fit.rss) fit = std::move(f3);
}

}  // namespace

void rank(Context& c) {
  const DiagnoseTuning& T = kDiagnoseTuning;
  Diagnosis& d = c.d;
  std::vector<Candidate> all;
  for (size_t k = 0; k < c.names.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();  // reported only
    const std::string& name = c.names[k];
    c.fits[Context::key({name})] = fitCandidate(c, name);
    Candidate r = resultOf(c, name, c.fits[Context::key({name})]);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (c.opt.progress)
      std::fprintf(stderr, "diagnose: [%zu/%zu] %-26s RMSE %.2f -> %.2f mm, dBIC %+.1f (%.2f s)\n", k + 1,
                   c.names.size(), r.name.c_str(), r.rmseBefore * 1e3, r.rmseAfter * 1e3, r.deltaBic, r.seconds);
    all.push_back(r);
  }
  auto byEvidence = [](const Candidate& a, const Candidate& b) { return a.deltaBic < b.deltaBic; };
  std::stable_sort(all.begin(), all.end(), byEvidence);
  // the leaders above the floor: a profile of the strike
  for (size_t q = 0, done = 0; q < all.size() && done < size_t(T.profiledLeaders); ++q) {
    if (all[q].rmseAfter <= T.floorFactor * c.floor) continue;
    ++done;
    profileLeader(c, all[q].name, all[q].paramNames.size());
    const double secs = all[q].seconds;
    all[q] = resultOf(c, all[q].name, c.fits[Context::key({all[q].name})]);
    all[q].seconds = secs;
  }
  // The baseline must be the best the scene's own physics can do: a candidate's fit may have
  // found a strike basin the baseline's own strike fit missed (a cushion right after the
  // strike, a grazing contact). The baseline is refitted from the strikes of the candidates
  // that beat it most; when one of those fits is better, it becomes the baseline and every
  // candidate is scored against it (else the missed basin is credited to a candidate).
  {
    std::vector<std::pair<double, std::string>> best;
    for (const Candidate& r : all) best.push_back({r.rmseAfter, r.name});
    std::stable_sort(best.begin(), best.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    bool changed = false;
    for (size_t q = 0; q < best.size() && int(q) < T.baselineRestarts; ++q) {
      if (!(best[q].first < c.base.rmse)) break;
      std::vector<FitCase> base = {c.shot};
      base[0].model = c.shot.model;
      const std::vector<FreeParam> ownParams = resolveFreeParams(base[0].model, c.own, "diagnose");
      const std::vector<InitialFit> from = {c.fits.at(Context::key({best[q].second})).cases[0].initial};
      FitResult b = fitPhysics(base, ownParams, c.opt.fit, &from);
      d.evals += b.evals;
      if (b.rss < c.base.rss) {
        if (c.opt.progress)
          std::fprintf(stderr, "diagnose: baseline refitted from %s's strike: RMSE %.2f -> %.2f mm\n",
                       best[q].second.c_str(), c.base.rmse * 1e3, b.rmse * 1e3);
        c.base = std::move(b);
        changed = true;
      }
    }
    if (changed) {
      c.fits[""] = c.base;
      d.baselineRmse = c.base.rmse;
      d.baselineModel = d.finalModel = c.modelAt({}, c.base);
      Rung& r0 = d.ladder.front();
      r0.fit = c.base;
      describeRung(r0, c.shot.model);
      r0.status = c.base.status;  // the scene's own laws, as the fit found them
      // a candidate that does not beat the new baseline decisively was fitted in the basins the
      // baseline has now left: it is refitted from the new baseline (its strike, the candidate at
      // its starting values), so that no candidate loses to the baseline it nests only because it
      // started elsewhere (a decisive one found a basin of its own and keeps it)
      const Model start = c.modelAt({}, c.base);
      for (Candidate& r : all) {
        const double secs = r.seconds;
        FitResult& f = c.fits.at(Context::key({r.name}));
        if (!c.decisive(f, c.base)) {
          Model m = start;
          std::vector<std::string> names = c.own;
          names.push_back(r.name);
          resolveFreeParams(m, names, "diagnose");
          FitResult g = fitFrom(c, r.name, m, c.base.cases[0].initial, c.opt.fit);
          if (c.opt.progress)
            std::fprintf(stderr, "diagnose: %-26s refitted from the new baseline: RMSE %.2f -> %.2f mm\n",
                         r.name.c_str(), f.rmse * 1e3, g.rmse * 1e3);
          if (g.rss < f.rss) f = std::move(g);
        }
        r = resultOf(c, r.name, f);
        r.seconds = secs;
      }
    }
  }
  std::stable_sort(all.begin(), all.end(), byEvidence);
  // Decisive candidates that fit about equally well as the leader: which of them leads must not
  // hang on where each fit stopped (a strike a hair off changes the RSS by more than the noise
  // can, with thousands of residuals). Each is refitted from the other's strike, its own values
  // kept; the better fit of each is kept and the ranking redone.
  if (!all.empty() && all[0].decisive) {
    bool moved = false;
    for (size_t k = 1; k < all.size(); ++k) {
      if (!all[k].decisive || !closeFits(c, all[0], all[k])) continue;
      for (const auto& [who, from] : {std::pair{all[0].name, all[k].name}, std::pair{all[k].name, all[0].name}}) {
        FitResult& f = c.fits.at(Context::key({who}));
        const InitialFit init = c.fits.at(Context::key({from})).cases[0].initial;
        FitResult g = fitFrom(c, who, c.modelAt({who}, f), init, c.opt.fit);
        if (c.opt.progress)
          std::fprintf(stderr, "diagnose: %-26s refitted from %s's strike: RMSE %.3f -> %.3f mm\n", who.c_str(),
                       from.c_str(), f.rmse * 1e3, g.rmse * 1e3);
        if (g.rss < f.rss) f = std::move(g), moved = true;
      }
    }
    if (moved) {
      for (Candidate& r : all) {
        const double secs = r.seconds;
        r = resultOf(c, r.name, c.fits.at(Context::key({r.name})));
        r.seconds = secs;
      }
      std::stable_sort(all.begin(), all.end(), byEvidence);
    }
  }
  // a fit that ends worse than the baseline failed (its start was worse and it did not recover)
  for (const Candidate& r : all)
    (r.rmseAfter > c.base.rmse * (1.0 + T.failedFitShare) ? d.failed : d.ranking).push_back(r);
  // decisive candidates that fit about equally well as the best: the data cannot tell them apart
  if (d.ranking.size() >= 2 && d.ranking[0].decisive)
    for (size_t k = 1; k < d.ranking.size(); ++k)
      if (d.ranking[k].decisive && closeFits(c, d.ranking[0], d.ranking[k]))
        d.confounded.push_back({d.ranking[0].name, d.ranking[k].name});
}

}  // namespace carom::diagnosis
