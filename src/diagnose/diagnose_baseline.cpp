// Stage 1 of diagnose(): the candidates, the noise floor, and the baseline — the strike fitted
// from scratch under the scene's physics, with the laws the scene itself turns on (the user's own
// additions) fitted along, as they are in every later rung.
#include <algorithm>
#include <cstdio>

#include "carom/core/error.h"
#include "carom/diagnose/noise.h"
#include "carom/io/simulate_scene.h"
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

namespace {
// where the baseline's simulation has a ball rolling or at rest (its centre moving with constant
// acceleration, Han Eq. 7-8), kept kQuietMargin clear of the events that bound each piece: the
// quiet windows the correlated error is read on (noise.h)
constexpr double kQuietMargin = 0.1;  // s: the measured events may sit a few frames from the model's

std::vector<QuietWindow> quietWindows(const Model& model, const FitCase& shot, const InitialFit& f) {
  std::vector<QuietWindow> out;
  const double tEnd = shot.measured.t1() - f.timeOffset + 0.05;
  const Simulation sim = simulateStruck(model, f.state, f.ball, tEnd);
  for (size_t b = 0; b < sim.paths.size() && b < sim.ids.size(); ++b) {
    size_t track = shot.measured.tracks.size();
    for (size_t k = 0; k < shot.measured.tracks.size(); ++k)
      if (shot.measured.tracks[k].ball == sim.ids[b]) track = k;
    if (track == shot.measured.tracks.size()) continue;
    const std::vector<Segment>& segs = sim.paths[b];
    for (size_t k = 0; k < segs.size(); ++k) {
      if (segs[k].s.phase == Phase::Sliding) continue;
      const double t0 = segs[k].t0, t1 = k + 1 < segs.size() ? segs[k + 1].t0 : tEnd;
      // each piece alone: a ball that stops leaves its quadratic (the deceleration ends)
      const QuietWindow w{track, t0 + f.timeOffset + kQuietMargin, t1 + f.timeOffset - kQuietMargin};
      if (w.t1 > w.t0) out.push_back(w);
    }
  }
  return out;
}

// the tracker's correlated error on the baseline's quiet windows; when found, the floor takes its
// share and the evidence counts the residuals it correlates as fewer
void correlatedFloor(Context& c) {
  if (!c.opt.correlatedNoise) return;
  const CorrelatedError ce =
      estimateCorrelatedError(c.shot.measured, quietWindows(c.modelAt({}, c.base), c.shot, c.base.cases[0].initial));
  c.d.correlatedNoise = ce;
  if (!ce.found) return;
  c.d.noiseFloor = c.floor = ce.floorRms(estimateNoise(c.shot.measured));
  c.noiseCorrelation = ce.correlationSamples();
}
}  // namespace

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
  correlatedFloor(c);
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
