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

  // the first segment again, weighted: the strike must explain the ball's first free run
  // before any later event may pull it (the physics after the first event is under test)
  const SampleSet* first = nullptr;
  double firstWeight = 3.0;
  VecX rFirst;

  void residuals(const VecX& x, const SampleSet& set, double until, VecX& r) {
    const Shot shot = simulateFor(x, until);
    positionResiduals(model, shot, set, offsetOf(x), r);
    if (!first || first->t.empty()) return;
    positionResiduals(model, shot, *first, offsetOf(x), rFirst);
    const Eigen::Index n = r.size();
    r.conservativeResize(n + rFirst.size());
    r.tail(rFirst.size()) = firstWeight * rFirst;
  }
  // plain RMSE over `set` (no weighting)
  double rmse(const VecX& x, const SampleSet& set, double until) {
    const SampleSet* keep = first;
    first = nullptr;
    VecX r;
    residuals(x, set, until, r);
    first = keep;
    return std::sqrt(r.squaredNorm() / double(std::max<size_t>(1, set.t.size())));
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
  const bool fitOffset = opt.fitTimeOffset && !opt.timeOffset;
  double t0 = opt.timeOffset ? *opt.timeOffset : st.t, aim0 = st.aimDeg, v0 = std::max(st.v.norm() + model.slideDecel() * 0.03, 0.05);
  if (opt.ball >= 0 && opt.ball != st.ball) {
    // a ball other than the first mover: use its own first motion
    const Track* tr = m.find(before.ids[size_t(opt.ball)]);
    Vec2 v;
    if (tr && trackVelocity(*tr, tr->t0(), tr->t0() + 0.1, v)) aim0 = std::atan2(v.y(), v.x()) * 57.29577951308232, v0 = v.norm();
  }
  Problem pb{model, before, out.ball, opt.fitElevation, opt.maxOffset, t0, fitOffset, 0, nullptr, 3.0, VecX()};
  const int n = opt.fitElevation ? 6 : 5;
  Box box{VecX(n), VecX(n)};
    // the strike lies between the last sample at rest and the first moving one (a little slack
  // for noise; more before when the tracking starts with the ball already moving)
  const double tLo = std::min(st.tRest, t0 - 0.02) - 0.01, tHi = std::max(st.tMove, t0) + 0.002;
  box.lo << std::max(0.02, 0.5 * v0), aim0 - 25.0, -opt.maxOffset, -opt.maxOffset, tLo;
  box.hi << std::min(opt.maxSpeed, 2.0 * v0 + 0.5), aim0 + 25.0, opt.maxOffset, opt.maxOffset, tHi;
  if (opt.fitElevation) box.lo[5] = 0.0, box.hi[5] = 60.0;
  if (!fitOffset) box.lo[4] = t0 - 1e-6, box.hi[4] = t0 + 1e-6;
  VecX x0(n);
  x0 << v0, aim0, 0.0, 0.0, t0;
  if (opt.fitElevation) x0[5] = 5.0;

  // stage 2: a short window around the first segment and the first events
  const std::vector<Event> evs = detectEvents(m, model, before.ids, noise.sigma);
  // the window through the cue ball's n-th measured event (+0.25 s), within [0.4, cap] s
  auto through = [&](int nth, double cap) {
    double t = t0 + 0.4;
    int seen = 0;
    for (const Event& e : evs)
      if (e.t > t0 && (e.ball == out.ball || (e.type == EventType::BallBall && e.other == out.ball)) && ++seen == nth) {
        t = std::max(t, e.t + 0.25);
        break;
      }
    if (seen < nth) t = t0 + cap;  // fewer events than that: as far as allowed
    return std::min({t, t0 + cap, m.t1()});
  };
  const double tShort = through(2, 2.5);
  // the first free run of the struck ball: up to just before its first measured event
  double tFirst = t0 + 0.5;
  for (const Event& e : evs)
    if (e.t > t0 + 0.01 && (e.ball == out.ball || (e.type == EventType::BallBall && e.other == out.ball))) {
      tFirst = std::min(tFirst, e.t - 0.01);
      break;
    }
  SampleSet firstSet;
  {
    const SampleSet all = flattenSamples(m, before.ids, tFirst);
    firstSet.begin.assign(before.ids.size() + 1, 0);
    for (size_t b = 0; b < before.ids.size(); ++b) {
      firstSet.begin[b] = firstSet.t.size();
      if (int(b) != out.ball) continue;
      for (size_t i = all.begin[b]; i < all.begin[b + 1]; ++i)
        if (all.t[i] > t0 - 0.05) firstSet.ball.push_back(all.ball[i]), firstSet.t.push_back(all.t[i]), firstSet.p.push_back(all.p[i]);
    }
    firstSet.begin[before.ids.size()] = firstSet.t.size();
  }
  if (opt.firstSegmentWeight > 0.0) {
    pb.first = &firstSet;
    pb.firstWeight = opt.firstSegmentWeight;
  }
  const SampleSet shortSet = flattenSamples(m, before.ids, tShort);
  const double tEnd = opt.window < 0.0 ? m.t1() : opt.window > 0.0 ? t0 + opt.window : through(opt.events, 5.0);
  const SampleSet fullSet = flattenSamples(m, before.ids, tEnd);
  VecX r;
  auto objective = [&](const SampleSet& set, double until) {
    return [&, until](const VecX& x) {
      pb.residuals(x, set, until - pb.offsetOf(x) + 0.05, r);
      return r.squaredNorm();
    };
  };
  {
    out.rmseGuess = pb.rmse(x0, fullSet, tEnd - pb.offsetOf(x0) + 0.05);
  }
  // the budget is shared out: a third for the short window, the rest for the whole shot
  const int budget = std::max(opt.maxEvals, 300);
  auto residualsFor = [&](const SampleSet& set, double until) {
    return Residuals([&, until](const VecX& x, VecX& rr) { pb.residuals(x, set, until - pb.offsetOf(x) + 0.05, rr); });
  };

  // stage 2: short window, nine starts over the tip offset; Nelder-Mead finds the basin,
  // Levenberg-Marquardt walks the curved valley of speed against follow (Nelder-Mead alone
  // stalls there)
  std::vector<std::pair<double, VecX>> results;
  {
    Objective f = objective(shortSet, tShort);
    const Residuals rs = residualsFor(shortSet, tShort);
    NelderMeadOptions nm;
    nm.initialStep = 0.08;
    nm.xTol = 1e-3;
    nm.maxRestarts = 0;
    nm.maxEvals = std::max(30, budget / 60);
    LevenbergMarquardtOptions lm;
    lm.maxIterations = 10;
    lm.maxEvals = std::max(30, budget / 40);
    for (double side : {-0.4, 0.0, 0.4})
      for (double height : {-0.4, 0.0, 0.4}) {
        VecX s0 = x0;
        s0[2] = side, s0[3] = height;
        OptimizeResult res = nelderMead(f, s0, box, nm);
        OptimizeResult ref = levenbergMarquardt(rs, res.x, box, lm);
        if (ref.f < res.f) res = ref;
        results.push_back({res.f, res.x});
      }
  }
  std::sort(results.begin(), results.end(), [](auto& a, auto& b) { return a.first < b.first; });

  // stage 3: the whole measurement from the best distinct candidates (Levenberg-Marquardt),
  // then Nelder-Mead to step over event jumps, then Levenberg-Marquardt again
  const Residuals rFull = residualsFor(fullSet, tEnd);
  Objective full = objective(fullSet, tEnd);
  LevenbergMarquardtOptions lm;
  lm.maxIterations = 20;
  lm.maxEvals = std::max(40, budget / 12);
  OptimizeResult best;
  best.f = INFINITY;
  std::vector<VecX> tried;
  for (const auto& [fv, x] : results) {
    if (tried.size() == 3) break;
    bool same = false;
    for (const VecX& y : tried) same = same || ((x - y).cwiseAbs().cwiseQuotient(box.range())).maxCoeff() < 0.02;
    if (same) continue;
    tried.push_back(x);
    OptimizeResult res = levenbergMarquardt(rFull, x, box, lm);
    if (res.f < best.f) best = res;
  }
  NelderMeadOptions nm;
  nm.initialStep = 0.02;
  nm.xTol = 1e-6;
  nm.maxRestarts = 2;
  nm.maxEvals = std::max(60, budget / 8);
  OptimizeResult res = nelderMead(full, best.x, box, nm);
  if (res.f < best.f) {
    best = res;
    OptimizeResult ref = levenbergMarquardt(rFull, best.x, box, lm);
    if (ref.f < best.f) best = ref;
  }

  out.ok = true;
  out.strike = pb.strikeOf(best.x);
  out.timeOffset = pb.offsetOf(best.x);
  out.state = before;
  applyStrike(model, out.strike, out.state, "fit");
  out.rmse = pb.rmse(best.x, fullSet, tEnd - pb.offsetOf(best.x) + 0.05);
  out.window = tEnd;
  out.evals = pb.evals;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace carom
