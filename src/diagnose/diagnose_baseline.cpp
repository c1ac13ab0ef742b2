// Stage 1 of diagnose(): the candidates, the noise floor, and the baseline — the strike fitted
// from scratch under the scene's physics, with the laws the scene itself turns on (the user's own
// additions) fitted along, as they are in every later rung.
#include <algorithm>
#include <cstdio>

#include "carom/core/error.h"
#include "carom/diagnose/noise.h"
#include "carom/physics/law.h"
#include "diagnose/diagnose_stages.h"

namespace carom::diagnosis {

std::vector<std::string> onlyCandidates(const std::vector<std::string>& names, const std::vector<std::string>& only,
                                        const std::string& of) {
  if (only.empty()) return names;
  std::vector<std::string> keep;
  for (const std::string& n : only) {
    if (std::find(names.begin(), names.end(), n) != names.end()) {
      if (std::find(keep.begin(), keep.end(), n) == keep.end()) keep.push_back(n);
      continue;
    }
    const std::string close = closestName(n, names);
    throw InputError(
        "--only",
        "\"" + n + "\" is not a candidate for " + of + (close.empty() ? "" : " (did you mean \"" + close + "\"?)"));
  }
  return keep;
}

void baseline(Context& c) {
  Diagnosis& d = c.d;
  d.noiseFloor = c.floor = estimateNoise(c.shot.measured).rms;
  c.names = candidateNames(c.shot.model, &d.notTested);
  // every name must be a candidate of this scene: a typo is an error, not an empty search
  c.names = onlyCandidates(c.names, c.opt.only, "this scene");

  for (const ActiveLaw& a : c.shot.model.laws)
    if (!a.info.empty()) c.own.push_back(a.label);
  std::vector<FitCase> base = {c.shot};
  const std::vector<FreeParam> ownParams = resolveFreeParams(base[0].model, c.own, "diagnose");
  InitialFitOptions io = c.opt.fit.initial;
  io.ball = c.shot.ball;
  c.fresh = fitInitialState(c.shot.model, c.shot.before, c.shot.measured, io);
  if (!c.fresh.ok) throw InputError(c.shot.name, "cannot fit the initial state: " + c.fresh.message);
  d.evals += c.fresh.evals;
  const std::vector<InitialFit> freshInit = {c.fresh};
  c.base = fitPhysics(base, ownParams, c.opt.fit, &freshInit);
  d.evals += c.base.evals;
  c.fits[""] = c.base;
  d.baselineRmse = c.base.rmse;
  d.baselineModel = c.modelAt({}, c.base);
  d.finalModel = d.baselineModel;
  Rung r;
  r.fit = c.base;
  describeRung(r, c.shot.model);
  r.status = c.base.status;  // the scene's own laws, as the fit found them
  d.ladder.push_back(r);
  if (c.opt.progress)
    std::fprintf(stderr, "diagnose: baseline RMSE %.2f mm, noise floor %.2f mm, %zu candidates\n", c.base.rmse * 1e3,
                 c.floor * 1e3, c.names.size());
}

}  // namespace carom::diagnosis
