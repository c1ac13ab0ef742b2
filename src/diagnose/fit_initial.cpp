#include "carom/diagnose/fit_initial.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "carom/diagnose/align.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/detect_events.h"
#include "carom/diagnose/noise.h"
#include "carom/diagnose/optimize.h"
#include "carom/physics/evolve.h"

namespace carom {
namespace {
// x = [speed, aimDeg, side, height, offset, (elevationDeg)]
struct Problem {
  const Model& model;
  const State& before;
  int ball;
  bool fitElevation;
  double maxOffset;
  double fixedOffset;
  bool fitOffset;
  int evals = 0;

  Strike strikeOf(const VecX& x) const {
    Strike s;
    s.ball = ball;
    s.speed = x[0];
    s.aimDeg = x[1];
    s.side = x[2];
    s.height = x[3];
    // keep the tip on the ball: project onto the disc of radius maxOffset
    const double r = std::hypot(s.side, s.height);
    if (r > maxOffset) s.side *= maxOffset / r, s.height *= maxOffset / r;
    s.elevationDeg = fitElevation ? x[5] : 0.0;
    return s;
  }
  double offsetOf(const VecX& x) const { return fitOffset ? x[4] : fixedOffset; }

  Shot simulateFor(const VecX& x, double until) {
    ++evals;
    State s = before;
    applyStrike(model, strikeOf(x), s, "fit");
    EvolveOptions eo;
    eo.strikeBall = ball;
    eo.maxTime = until;
    return simulate(model, s, eo);
  }

  void residuals(const VecX& x, const SampleSet& set, double until, VecX& r) {
    const Shot shot = simulateFor(x, until);
    positionResiduals(model, shot, set, offsetOf(x), r);
  }
};
}  // namespace

InitialFit fitInitialState(const Model& model, const State& before, const Measurement& m, const InitialFitOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  InitialFit out;
  const NoiseEstimate noise = estimateNoise(m);
  const StrikeEstimate st = estimateStrike(m, before.ids, noise.sigma);
  out.ball = opt.ball >= 0 ? opt.ball : st.ball;
  if (!st.found || out.ball < 0) {
    out.message = "no ball moves in the measurement: nothing to fit";
    out.state = before;
    return out;
  }
  // first guess: strike time, direction and speed from the first moving samples; the speed
  // right after the strike is a little above what the first samples show (sliding friction)
  double t0 = st.t, aim0 = st.aimDeg, v0 = std::max(st.v.norm() + model.slideDecel() * 0.03, 0.05);
  if (opt.ball >= 0 && opt.ball != st.ball) {
    // a ball other than the first mover: use its own first motion
    const Track* tr = m.find(before.ids[size_t(opt.ball)]);
    Vec2 v;
    if (tr && trackVelocity(*tr, tr->t0(), tr->t0() + 0.1, v)) aim0 = std::atan2(v.y(), v.x()) * 57.29577951308232, v0 = v.norm();
  }
  Problem pb{model, before, out.ball, opt.fitElevation, opt.maxOffset, t0, opt.fitTimeOffset};
  const int n = opt.fitElevation ? 6 : 5;
  Box box{VecX(n), VecX(n)};
  box.lo << std::max(0.02, 0.5 * v0), aim0 - 25.0, -opt.maxOffset, -opt.maxOffset, t0 - 0.06;
  box.hi << std::min(opt.maxSpeed, 2.0 * v0 + 0.5), aim0 + 25.0, opt.maxOffset, opt.maxOffset, t0 + 0.04;
  if (opt.fitElevation) box.lo[5] = 0.0, box.hi[5] = 60.0;
  if (!opt.fitTimeOffset) box.lo[4] = t0 - 1e-6, box.hi[4] = t0 + 1e-6;
  VecX x0(n);
  x0 << v0, aim0, 0.0, 0.0, t0;
  if (opt.fitElevation) x0[5] = 5.0;

  // stage 2: a short window around the first segment and the first events
  const std::vector<Event> evs = detectEvents(m, model, before.ids, noise.sigma);
  double tShort = t0 + 0.4;
  int seen = 0;
  for (const Event& e : evs)
    if (e.t > t0 && (e.ball == out.ball || (e.type == EventType::BallBall && e.other == out.ball)) && ++seen == 2) {
      tShort = std::max(tShort, e.t + 0.25);
      break;
    }
  tShort = std::min(tShort, t0 + 2.5);
  const SampleSet shortSet = flattenSamples(m, before.ids, tShort);
  const double tEnd = opt.fullWindow > 0.0 ? t0 + opt.fullWindow : m.t1();
  const SampleSet fullSet = flattenSamples(m, before.ids, tEnd);
  VecX r;
  auto objective = [&](const SampleSet& set, double until) {
    return [&, until](const VecX& x) {
      pb.residuals(x, set, until - pb.offsetOf(x) + 0.05, r);
      return r.squaredNorm();
    };
  };
  {
    Objective f = objective(fullSet, tEnd);
    out.rmseGuess = std::sqrt(f(x0) / std::max<size_t>(1, fullSet.t.size()));
  }
  const int budget = std::max(opt.maxEvals, 200);
  NelderMeadOptions nm;
  nm.initialStep = 0.08;
  nm.xTol = 1e-4;
  nm.maxRestarts = 1;
  nm.maxEvals = std::max(40, budget / 25);
  std::vector<std::pair<double, VecX>> results;
  {
    Objective f = objective(shortSet, tShort);
    for (double side : {-0.4, 0.0, 0.4})
      for (double height : {-0.4, 0.0, 0.4}) {
        VecX s = x0;
        s[2] = side, s[3] = height;
        OptimizeResult res = nelderMead(f, s, box, nm);
        results.push_back({res.f, res.x});
      }
  }
  std::sort(results.begin(), results.end(), [](auto& a, auto& b) { return a.first < b.first; });

  // stage 3: the whole measurement from the best few, then Levenberg-Marquardt
  Objective full = objective(fullSet, tEnd);
  nm.maxEvals = std::max(60, (budget - pb.evals) / 4);
  nm.initialStep = 0.03;
  nm.xTol = 1e-6;
  nm.maxRestarts = 2;
  OptimizeResult best;
  best.f = INFINITY;
  for (size_t k = 0; k < std::min<size_t>(3, results.size()); ++k) {
    OptimizeResult res = nelderMead(full, results[k].second, box, nm);
    if (res.f < best.f) best = res;
  }
  LevenbergMarquardtOptions lm;
  lm.maxEvals = std::max(20, budget - pb.evals);
  lm.maxIterations = 15;
  Residuals resid = [&](const VecX& x, VecX& rr) { pb.residuals(x, fullSet, tEnd - pb.offsetOf(x) + 0.05, rr); };
  OptimizeResult ref = levenbergMarquardt(resid, best.x, box, lm);
  if (ref.f < best.f) best = ref;

  out.ok = true;
  out.strike = pb.strikeOf(best.x);
  out.timeOffset = pb.offsetOf(best.x);
  out.state = before;
  applyStrike(model, out.strike, out.state, "fit");
  out.rmse = std::sqrt(best.f / std::max<size_t>(1, fullSet.t.size()));
  out.evals = pb.evals;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace carom
