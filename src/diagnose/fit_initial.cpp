#include "carom/diagnose/fit_initial.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "carom/diagnose/align.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/detect_events.h"
#include "carom/diagnose/noise.h"
#include "carom/diagnose/optimize.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/evolve.h"
#include "carom/physics/rail_formula.h"

namespace carom {
namespace {
// The tuning of the strike fit, in one place.
struct StrikeFitTuning {
  // basin window: the struck ball's first free run, its first two events and this long after
  // the second (the outgoing directions show the side spin, which the free run cannot; one
  // event alone left shots in a shallow local minimum), s
  double basinTail = 0.3;
  // ... but at least this long after the strike (a short first run still shows the bend of
  // slide to roll) and at most this long, s
  double basinMin = 0.4, basinMax = 2.5;
  // the first free run ends this long before the first measured event (a detected contact
  // time is good to about a frame; the samples at it belong to neither line), s
  double firstRunGap = 0.01;
  // tip offsets of the spin starts {-s, 0, s} per axis, R: Han's cue points lie at 0.5 R
  double spinStart = 0.45;
  // speed starts v0 (1 -+ s): the valley of speed against follow runs a few percent either way
  double speedStep = 0.1;
  // aim starts aim0 -+ this, deg: the first samples give the direction to about a degree
  double aimStep = 1.0;
  // clock starts: the first guess and this fraction of a sample spacing earlier (the strike lies
  // between two samples; the line run back tends to put it late)
  double clockStep = 0.5;
  // in the basin window the first free run counts this many times as much as the whole window:
  // the run fixes speed, aim, follow and the clock, and the event after it may only decide what
  // the run cannot see (side spin), however wrong the physics at that event is
  double basinFirstShare = 4.0;
  // two starts or results are one when no coordinate differs by more than this fraction of
  // its box range
  double sameFraction = 0.02;
  // the fit over the whole window is kept only while it explains the struck ball's first free
  // run about as well as the run's own fit does: its first-run RMSE may exceed that by this many
  // noise floors, or reach this many floors in all (a model that is wrong after the first event
  // must not move the strike to buy a smaller error later; one that matches leaves a run error
  // within two floors even from a shallow local minimum of the window, and a run explained
  // within two floors keeps the running error under the divergence threshold of three)
  double guardExcess = 1.0, guardFloors = 2.0;
  // weight of the first free run in that refit, as a share of the whole window
  double guardFirstShare = 25.0;
  // ... where the noise floor is taken as at least this, m: rows on a 1 mm grid leave 0.41 mm
  // even when the estimate from the data (noise.h) comes out near zero
  double guardMinFloor = 0.0005;
  // ring of aims tried around the guess, deg apart, at these speed factors: a ball that meets a
  // cushion or a ball within a frame or two shows its outgoing direction and speed in the first
  // samples, not the aim (at 50 Hz a 4 m/s ball runs 8 cm between rows). Fifteen degrees keep
  // the true aim within a quarter of the aim box of a ring point
  double ringStep = 15.0;
  std::array<double, 3> ringSpeeds = {0.8, 1.0, 1.3};
  // ... or, where an event lies between the rest position and the first moving row, these shares
  // of the time since the last rest row for the run to that row
  std::array<double, 3> ringRunShares = {1.0, 0.5, 0.25};
  // box: aim within -+ this of the guess, deg; the clock this far before the last sample at
  // rest and after the first moving one, s
  double aimRange = 25.0, clockBefore = 0.03, clockAfter = 0.002;
  // seconds simulated past the last sample a window uses (the sample times are shifted by the
  // clock offset being fitted)
  double simMargin = 0.05;
};
constexpr StrikeFitTuning kTune;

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

  Simulation simulateFor(const VecX& x, double until) {
    ++evals;
    State s = before;
    applyStrike(model, strikeOf(x), s, "fit");
    return simulateStruck(model, s, ball, until);
  }

  // the first free run again, weighted: the strike must explain the ball's first free run
  // before any later event may pull it (the physics after the first event is under test)
  const SampleSet* first = nullptr;
  double firstWeight = 3.0;
  VecX rFirst;

  // residuals over `set` (measured times up to tEnd), the first run appended with its weight
  void residuals(const VecX& x, const SampleSet& set, double tEnd, VecX& r) {
    Simulation shot;
    try {
      shot = simulateFor(x, tEnd - offsetOf(x) + kTune.simMargin);
    } catch (const FormulaRangeError& e) {  // a strike whose impacts no formula value allows
      const size_t n = set.t.size() + (first ? first->t.size() : 0);
      infeasibleResiduals(model, Eigen::Index(2 * n), e.excess(), r);
      return;
    }
    positionResiduals(model, shot, set, offsetOf(x), r);
    if (!first || first->t.empty()) return;
    positionResiduals(model, shot, *first, offsetOf(x), rFirst);
    const Eigen::Index n = r.size();
    r.conservativeResize(n + rFirst.size());
    r.tail(rFirst.size()) = firstWeight * rFirst;
  }
  // plain RMSE over `set` (no weighting)
  double rmse(const VecX& x, const SampleSet& set, double tEnd) {
    const SampleSet* keep = first;
    first = nullptr;
    VecX r;
    residuals(x, set, tEnd, r);
    first = keep;
    return std::sqrt(r.squaredNorm() / double(std::max<size_t>(1, set.t.size())));
  }
};

// the samples of `ball` in [t0, t1] (measurement clock) as a set over all scene balls
SampleSet ballSamples(const Measurement& m, const std::vector<std::string>& ids, int ball, double t0, double t1) {
  const SampleSet all = flattenSamples(m, ids, t1);
  SampleSet s;
  s.begin.assign(ids.size() + 1, 0);
  for (size_t b = 0; b < ids.size(); ++b) {
    s.begin[b] = s.t.size();
    if (int(b) != ball) continue;
    for (size_t i = all.begin[b]; i < all.begin[b + 1]; ++i)
      if (all.t[i] >= t0) s.ball.push_back(all.ball[i]), s.t.push_back(all.t[i]), s.p.push_back(all.p[i]);
  }
  s.begin[ids.size()] = s.t.size();
  return s;
}

// the time of the `nth` measured event of `ball` after t (INFINITY when it has fewer)
double nthEventOf(const std::vector<Event>& evs, int ball, double t, int nth) {
  int seen = 0;
  for (const Event& e : evs)
    if (e.t > t && (e.ball == ball || (e.type == EventType::BallBall && e.other == ball)) && ++seen == nth) return e.t;
  return INFINITY;
}

bool sameStart(const VecX& a, const VecX& b, const Box& box) {
  return ((a - b).cwiseAbs().cwiseQuotient(box.range())).maxCoeff() < kTune.sameFraction;
}

// the best `count` distinct points of (f, x) pairs, best first
std::vector<VecX> bestDistinct(std::vector<std::pair<double, VecX>> pts, const Box& box, int count) {
  std::stable_sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<VecX> out;
  for (const auto& [f, x] : pts) {
    if (int(out.size()) == count) break;
    if (!std::isfinite(f)) continue;
    bool same = false;
    for (const VecX& y : out) same = same || sameStart(x, y, box);
    if (!same) out.push_back(x);
  }
  return out;
}
}  // namespace

InitialFit fitInitialState(const Model& model, const State& before, const Measurement& m,
                           const InitialFitOptions& opt) {
  if (opt.hold) return holdInitialState(model, before, m, *opt.hold, opt);
  const auto start = std::chrono::steady_clock::now();
  InitialFit out;
  const NoiseEstimate noise = estimateNoise(m);
  const StrikeEstimate st = estimateStrike(m, before.ids, noise.sigma, &before);
  out.ball = opt.ball >= 0 ? opt.ball : st.ball;
  if (!st.found || out.ball < 0) {
    out.message = "no ball moves in the measurement: nothing to fit";
    out.state = before;
    return out;
  }
  // stage 1, first guess: strike time, direction and speed from the first moving samples; the
  // speed right after the strike is a little above what the first samples show (sliding friction)
  const bool fitOffset = opt.fitTimeOffset && !opt.timeOffset;
  double t0 = opt.timeOffset ? *opt.timeOffset : st.t, aim0 = st.aimDeg,
         v0 = std::max(st.v.norm() + model.slideDecel() * 0.03, 0.05);
  const double spacing = st.spacing;
  if (opt.ball >= 0 && opt.ball != st.ball) {
    // a ball other than the first mover: use its own first motion
    const Track* tr = m.find(before.ids[size_t(opt.ball)]);
    Vec2 v;
    if (tr && trackVelocity(*tr, tr->t0(), tr->t0() + 0.1, v))
      aim0 = std::atan2(v.y(), v.x()) * 57.29577951308232, v0 = v.norm();
  }
  Problem pb{model, before, out.ball, opt.fitElevation, opt.maxOffset, t0, fitOffset, 0, nullptr, 3.0, VecX()};
  const int n = opt.fitElevation ? 6 : 5;
  Box box{VecX(n), VecX(n)};
  // the strike lies between the last time the ball may have been at rest and its first moving
  // sample (a little slack for noise; tRest lies before the first row when the ball moves from it)
  const double tLo = std::min(st.tRest, t0) - kTune.clockBefore, tHi = std::max(st.tMove, t0) + kTune.clockAfter;
  // speed from half to twice the guess, aim within aimRange of it
  auto centreBox = [&](double v, double aim) {
    box.lo[0] = std::max(0.02, 0.5 * v), box.hi[0] = std::min(opt.maxSpeed, 2.0 * v + 0.5);
    box.lo[1] = aim - kTune.aimRange, box.hi[1] = aim + kTune.aimRange;
  };
  box.lo.segment(2, 3) << -opt.maxOffset, -opt.maxOffset, tLo;
  box.hi.segment(2, 3) << opt.maxOffset, opt.maxOffset, tHi;
  centreBox(v0, aim0);
  if (opt.fitElevation) box.lo[5] = 0.0, box.hi[5] = 60.0;
  if (!fitOffset) box.lo[4] = t0 - 1e-6, box.hi[4] = t0 + 1e-6;
  VecX x0(n);
  x0 << v0, aim0, 0.0, 0.0, t0;
  if (opt.fitElevation) x0[5] = 5.0;

  // the windows: the struck ball's first free run (strike to just before its first measured
  // event), the basin window (that run, its first two events and what follows) and the fit window
  const std::vector<Event> evs = detectEvents(m, model, before.ids, noise.sigma);
  const double tEvent1 = nthEventOf(evs, out.ball, t0 + kTune.firstRunGap, 1);
  const double tEvent2 = nthEventOf(evs, out.ball, t0 + kTune.firstRunGap, 2);
  const double tFirst = firstRunEnd(evs, out.ball, t0, kTune.basinMax, kTune.firstRunGap);
  const double tBasin =
      std::min({std::max((std::isfinite(tEvent2) ? tEvent2 : tEvent1) + kTune.basinTail, t0 + kTune.basinMin),
                t0 + kTune.basinMax, m.t1()});
  auto through = [&](int nth, double cap) {
    const double te = nthEventOf(evs, out.ball, t0, nth);
    return std::min({std::isfinite(te) ? std::max(te + 0.25, t0 + 0.4) : t0 + cap, t0 + cap, m.t1()});
  };
  const double tEnd = opt.window < 0.0 ? m.t1() : opt.window > 0.0 ? t0 + opt.window : through(opt.events, 5.0);
  const SampleSet firstSet = ballSamples(m, before.ids, out.ball, t0 - kTune.simMargin, tFirst);
  if (opt.firstSegmentWeight > 0.0) {
    pb.first = &firstSet;
    pb.firstWeight = opt.firstSegmentWeight;
  }
  const SampleSet basinSet = flattenSamples(m, before.ids, tBasin);
  const SampleSet fullSet = flattenSamples(m, before.ids, tEnd);
  VecX r;
  auto objective = [&](const SampleSet& set, double until) {
    return [&, until](const VecX& x) {
      pb.residuals(x, set, until, r);
      return r.squaredNorm();
    };
  };
  auto residualsFor = [&](const SampleSet& set, double until) {
    return Residuals([&, until](const VecX& x, VecX& rr) { pb.residuals(x, set, until, rr); });
  };
  out.rmseGuess = pb.rmse(x0, fullSet, tEnd);
  // the budget is shared out: a third for the basin window, the rest for the fit window
  const int budget = std::max(opt.maxEvals, 300);

  // the first free run's weight in the basin window (the ring and each branch's basin stages)
  const double basinWeight = pb.first ? std::max(opt.firstSegmentWeight,
                                                 std::sqrt(kTune.basinFirstShare * double(basinSet.t.size()) /
                                                           double(std::max<size_t>(1, firstSet.t.size()))))
                                      : pb.firstWeight;
  pb.firstWeight = basinWeight;

  const Objective fBasin = objective(basinSet, tBasin);
  // stage 2a0, the direction: a ring of aims (no spin) judged on the basin window. When its best
  // lies outside the aim box of the guess (or moves the clock where speed and clock hang on each
  // other), the guess's direction may be an outgoing one: the fit below then runs from the ring's
  // best as well, in a box around it, and the better fit of the whole window stands. Only the
  // result decides: on real shots, whose physics the model only approximates, a wrong aim can
  // fit the basin window better than the one the first rows show (3 of 121 shots: 40-100 mm
  // with the rows' aim, 260-400 mm with the ring's).
  struct Guess {
    VecX x0;
    Box box;
    bool recentred = false;
  };
  std::vector<Guess> guesses = {{x0, box, false}};
  if (opt.aimRing) {
    double bestF = INFINITY, bestAim = aim0, bestSpeed = v0, bestClock = x0[4];
    const int nAim = int(std::lround(360.0 / kTune.ringStep));
    for (int k = 0; k < nAim; ++k)
      for (size_t j = 0; j < kTune.ringSpeeds.size(); ++j) {
        VecX s0 = x0;
        s0[0] = kTune.ringSpeeds[j] * v0, s0[1] = aim0 + kTune.ringStep * k;
        // where an event lies between the rest position and the first moving row, the rows say
        // nothing of the speed: the ball ran that chord in the time since its last rest row, or
        // in a half or a quarter of it, and was struck chord / speed before the row
        if (st.chord > 0.0 && fitOffset) {
          const double dt = kTune.ringRunShares[j] * std::max(st.tMove - st.tRest, 1e-3);
          s0[0] = std::clamp(st.chord / dt, box.lo[0], opt.maxSpeed);
          s0[4] = std::clamp(st.tMove - dt, box.lo[4], box.hi[4]);
        }
        if (k > nAim / 2) s0[1] -= 360.0;
        const double f = fBasin(s0);
        if (f < bestF) bestF = f, bestAim = s0[1], bestSpeed = s0[0], bestClock = s0[4];
      }
    // the aim moves only out of its box (within it the screening below finds it); speed and
    // clock move with the ring's best where they hang on each other (st.chord)
    const bool moveAim = std::abs(bestAim - aim0) > kTune.aimRange;
    if (moveAim || bestClock != x0[4]) {
      Guess g{x0, box, moveAim};
      const double aim = moveAim ? bestAim : aim0;
      g.x0[0] = bestSpeed, g.x0[1] = aim, g.x0[4] = bestClock;
      centreBox(bestSpeed, aim);
      g.box = box;
      g.x0 = box.clamp(g.x0);
      guesses.push_back(g);
    }
  }

  // stages 2a to 4 from one guess in its box
  struct Branch {
    VecX x;
    bool basinKept = false;
    double rmseFirstRun = 0.0, rmse = INFINITY;
  };
  auto fitFrom = [&](const VecX& gx0, const Box& gbox) {
    Branch br;
    pb.firstWeight = basinWeight;
    // stage 2a, screening: every start over aim, speed, tip offset and clock, judged on the basin
    // window (one short simulation each)
    std::vector<std::pair<double, VecX>> screened;
    for (double dAim : {0.0, -kTune.aimStep, kTune.aimStep})
      for (double fSpeed : {1.0, 1.0 - kTune.speedStep, 1.0 + kTune.speedStep})
        for (double dClock : {0.0, -kTune.clockStep * spacing})
          for (double side : {0.0, -kTune.spinStart, kTune.spinStart})
            for (double height : {0.0, -kTune.spinStart, kTune.spinStart}) {
              if (!fitOffset && dClock != 0.0) continue;
              VecX s0 = gx0;
              s0[0] *= fSpeed, s0[1] += dAim, s0[2] = side, s0[3] = height, s0[4] += dClock;
              s0 = gbox.clamp(s0);
              screened.push_back({fBasin(s0), s0});
            }

    // stage 2b, the best distinct starts refined in the basin window: Nelder-Mead for the basin,
    // Levenberg-Marquardt along the curved valley of speed against follow (Nelder-Mead alone
    // stalls there)
    std::vector<std::pair<double, VecX>> basin;
    {
      const Residuals rs = residualsFor(basinSet, tBasin);
      NelderMeadOptions nm;
      nm.initialStep = 0.05;
      nm.xTol = 1e-3;
      nm.maxRestarts = 0;
      nm.maxEvals = std::max(30, budget / 60);
      LevenbergMarquardtOptions lm;
      lm.maxIterations = 10;
      lm.maxEvals = std::max(30, budget / 40);
      for (const VecX& s0 : bestDistinct(screened, gbox, opt.basinStarts)) {
        OptimizeResult res = nelderMead(fBasin, s0, gbox, nm);
        OptimizeResult ref = levenbergMarquardt(rs, res.x, gbox, lm);
        if (ref.f < res.f) res = ref;
        basin.push_back({res.f, res.x});
      }
    }
    const std::vector<VecX> basinBest = bestDistinct(basin, gbox, opt.windowStarts);
    pb.firstWeight = opt.firstSegmentWeight;

    // stage 2c, what the first free run alone demands: Levenberg-Marquardt on it from the best
    // basin result (side spin does not show there and stays as the basin fit put it)
    VecX xRun = basinBest.front();
    if (firstSet.t.size() >= 3) {
      const SampleSet* keep = pb.first;
      pb.first = nullptr;
      LevenbergMarquardtOptions lr;
      lr.maxIterations = 10;
      lr.maxEvals = std::max(30, budget / 40);
      // for the guard, from every distinct basin result: the run's own optimum is what the guard
      // trusts, and one start can stall in the valley of speed against follow (elsewhere the run's
      // fit is only one more start of stage 3, from the best basin result)
      const Residuals rRun = residualsFor(firstSet, tFirst);
      double bestRun = INFINITY;
      const std::vector<VecX> runStarts = opt.holdFirstRun ? basinBest : std::vector<VecX>{basinBest.front()};
      for (const VecX& s0 : runStarts) {
        const OptimizeResult o = levenbergMarquardt(rRun, s0, gbox, lr);
        if (o.f < bestRun) bestRun = o.f, xRun = o.x;
      }
      pb.first = keep;
    }

    // stage 3, the fit window from the best distinct basin results and the first run's own fit
    // (Levenberg-Marquardt), then
    // Nelder-Mead to step over event jumps, then Levenberg-Marquardt again
    const Residuals rFull = residualsFor(fullSet, tEnd);
    const Objective full = objective(fullSet, tEnd);
    LevenbergMarquardtOptions lm;
    lm.maxIterations = 20;
    lm.maxEvals = std::max(40, budget / 12);
    OptimizeResult best;
    best.f = INFINITY;
    std::vector<VecX> starts = basinBest;
    if (!sameStart(xRun, basinBest.front(), gbox)) starts.push_back(xRun);
    for (const VecX& x : starts) {
      OptimizeResult res = levenbergMarquardt(rFull, x, gbox, lm);
      if (res.f < best.f) best = res;
    }
    NelderMeadOptions nm;
    nm.initialStep = 0.02;
    nm.xTol = 1e-6;
    nm.maxRestarts = 2;
    nm.maxEvals = std::max(60, budget / 8);
    OptimizeResult res = nelderMead(full, best.x, gbox, nm);
    if (res.f < best.f) {
      best = res;
      OptimizeResult ref = levenbergMarquardt(rFull, best.x, gbox, lm);
      if (ref.f < best.f) best = ref;
    }

    // the guard (only where the model explains the first free run by itself, within guardFloors:
    // else there is no right strike to keep): a fit that moves the strike away from what the run
    // demands is trading
    // an error of the physics under test for a wrong strike; the window is then fitted again with
    // the run held (counted guardFirstShare times as much as the whole window), from the run's own
    // fit and from the fit; of those, the basin results and the run's own fit, the one that
    // explains the run and the window best stands
    if (opt.holdFirstRun && !firstSet.t.empty()) {
      const double floor = std::max(noise.rms, kTune.guardMinFloor);
      const double runOwn = pb.rmse(xRun, firstSet, tFirst);
      const double limit = std::max(runOwn + kTune.guardExcess * floor, kTune.guardFloors * floor);
      auto runOk = [&](const VecX& x) { return pb.rmse(x, firstSet, tFirst) <= limit; };
      if (runOwn <= kTune.guardFloors * floor && !runOk(best.x)) {
        br.basinKept = true;
        pb.firstWeight = std::max(opt.firstSegmentWeight,
                                  std::sqrt(kTune.guardFirstShare * double(fullSet.t.size()) /
                                            double(std::max<size_t>(1, firstSet.t.size()))));
        std::vector<VecX> held = {xRun};
        for (const VecX& x : {xRun, best.x}) held.push_back(levenbergMarquardt(rFull, x, gbox, lm).x);
        held.insert(held.end(), basinBest.begin(), basinBest.end());
        pb.firstWeight = opt.firstSegmentWeight;
        double bestAll = INFINITY;
        best.x = xRun;
        for (const VecX& x : held)
          if (runOk(x))
            if (const double e = pb.rmse(x, fullSet, tEnd); e < bestAll) bestAll = e, best.x = x;
      }
      br.rmseFirstRun = pb.rmse(best.x, firstSet, tFirst);
    }
    br.x = best.x;
    br.rmse = pb.rmse(best.x, fullSet, tEnd);
    return br;
  };
  // the first guess's fit stands unless the ring's is better (a non-finite error never wins)
  Branch chosen = fitFrom(guesses[0].x0, guesses[0].box);
  for (size_t g = 1; g < guesses.size(); ++g) {
    Branch b = fitFrom(guesses[g].x0, guesses[g].box);
    if (b.rmse < chosen.rmse) chosen = std::move(b), out.aimRecentred = guesses[g].recentred;
  }
  out.basinKept = chosen.basinKept;
  out.rmseFirstRun = chosen.rmseFirstRun;

  out.ok = true;
  out.strike = pb.strikeOf(chosen.x);
  out.timeOffset = pb.offsetOf(chosen.x);
  out.state = before;
  applyStrike(model, out.strike, out.state, "fit");
  out.rmse = chosen.rmse;
  out.window = tEnd;
  out.firstRunEnd = tFirst;
  out.evals = pb.evals;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace carom
