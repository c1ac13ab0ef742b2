// The strike fit as a list of stages (fit_initial.h tells the approach): the first guess, the
// windows, the ring of aims, then from every guess the screening, the basin refinement, the
// first run's own fit, the fit window and the guard; the better branch stands. Each stage is a
// function below, in that order; `fitInitialState` at the end reads as the list.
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
#include "diagnose/strike_vector.h"

namespace carom {
namespace {
// The tuning of the strike fit, in one place.
struct StrikeFitTuning {
  // first guess: the first moving samples show the speed about this long after the strike, when
  // sliding friction has already taken some of it, s; and the speed guessed is at least this, m/s
  // (a ball creeping off its rest position still needs a strike that moves it)
  double guessLag = 0.03, guessMinSpeed = 0.05;
  // a ball other than the first mover: its direction and speed from its first this long, s
  double otherBallRun = 0.1;
  // box of the speed: from speedLow times the guess (at least speedFloor) to speedHigh times it
  // plus speedSlack, m/s (the first rows may be a frame after a cushion or a slow roll-off; the
  // slack lets a slow guess grow)
  double speedFloor = 0.02, speedLow = 0.5, speedHigh = 2.0, speedSlack = 0.5;
  // box and start of the cue elevation where it is fitted, deg: up to a steep masse, starting
  // from a level cue's few degrees
  double elevationMax = 60.0, elevationStart = 5.0;
  // a clock that is not fitted keeps this much room either side, s (a box needs lo < hi)
  double heldClock = 1e-6;
  // basin window: the struck ball's first free run, its first two events and this long after
  // the second (the outgoing directions show the side spin, which the free run cannot; one
  // event alone left shots in a shallow local minimum), s
  double basinTail = 0.3;
  // ... but at least this long after the strike (a short first run still shows the bend of
  // slide to roll) and at most this long, s
  double basinMin = 0.4, basinMax = 2.5;
  // the fit window through the struck ball's `events`-th measured impact (window 0): this long
  // after it, at least windowMin after the strike, at most windowCap, s (InitialFitOptions::window)
  double windowTail = 0.25, windowMin = 0.4, windowCap = 5.0;
  // the first free run ends this long before the first measured event (a detected contact
  // time is good to about a frame; the samples at it belong to neither line), s
  double firstRunGap = 0.01;
  // ... and is fitted by itself only with at least this many samples (fewer say nothing of the
  // bend of slide to roll)
  int firstRunMinSamples = 3;
  // tip offsets of the spin starts {-s, 0, s} per axis, R: Han's cue points lie at 0.5 R
  double spinStart = 0.45;
  // the spin escape (stage 5): a fit left above this many noise floors over its window tries
  // the tip offsets of this grid (per axis, R) once more over the whole window from its own
  // speed, aim and clock, and refines the best few: side spin shows only after the first
  // cushion, and the basin window's 3 x 3 starts can leave it in the wrong basin
  double escapeFloors = 3.0;
  std::array<double, 5> escapeSpins = {-0.4, -0.2, 0.0, 0.2, 0.4};
  int escapeStarts = 2;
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
  // (1.6: a ball that met a cushion straight on within the first frame leaves it at about 0.6-0.7
  // of its speed, e times the normal part and the tangential part slowed by the rail's friction)
  std::array<double, 4> ringSpeeds = {0.8, 1.0, 1.3, 1.6};
  // ... or, where an event lies between the rest position and the first moving row, these shares
  // of the time since the last rest row for the run to that row (that time taken as at least
  // ringMinRun, s: two rows at one time give no speed)
  std::array<double, 4> ringRunShares = {1.0, 0.5, 0.25, 0.125};
  double ringMinRun = 1e-3;
  // box: aim within -+ this of the guess, deg; the clock this far before the last sample at
  // rest and after the first moving one, s
  double aimRange = 25.0, clockBefore = 0.03, clockAfter = 0.002;
  // seconds simulated past the last sample a window uses (the sample times are shifted by the
  // clock offset being fitted)
  double simMargin = 0.05;
  // the simulation budget (InitialFitOptions::maxEvals) is at least this; each optimiser run
  // takes at least `floor` evaluations and otherwise budget / `divisor`: about a third of the
  // budget for the basin window (its few starts), the rest for the fit window, whose
  // simulations are the long ones
  int minBudget = 300;
  struct Share {
    int floor, divisor;
    int of(int budget) const { return std::max(floor, budget / divisor); }
  };
  Share basinSimplexEvals{30, 60}, basinValleyEvals{30, 40}, firstRunEvals{30, 40};
  Share windowValleyEvals{40, 12}, windowSimplexEvals{60, 8};
  // Levenberg-Marquardt iterations: few where it starts near a minimum it only refines (the
  // basin window, the first run), more over the fit window, whose valley is longer
  int basinIterations = 10, windowIterations = 20;
  // Nelder-Mead: first simplex edge and size tolerance (shares of each box range) and restarts.
  // Wide and coarse in the basin window (it only finds the basin; Levenberg-Marquardt refines),
  // narrow and fine over the fit window, with restarts there (it steps over the jumps of events
  // near a minimum and a collapsed simplex must not end it)
  double basinSimplexStep = 0.05, basinSimplexTol = 1e-3;
  int basinSimplexRestarts = 0;
  double windowSimplexStep = 0.02, windowSimplexTol = 1e-6;
  int windowSimplexRestarts = 2;
};
constexpr StrikeFitTuning kTune;

using enum StrikeVector::Index;

// One strike's simulation and residuals against a set of samples. The vector is a StrikeVector
// (speed, aim, side, height, clock offset, and the elevation where fitted).
struct Problem {
  Problem(const Model& model_, const State& before_, int ball_, bool fitElevation_, double maxOffset_)
      : model(model_), before(before_), ball(ball_), fitElevation(fitElevation_), maxOffset(maxOffset_) {}
  const Model& model;
  const State& before;
  int ball;
  bool fitElevation;
  double maxOffset;
  double fixedOffset = 0.0;  // the clock offset where it is not fitted (fitOffset false), s
  bool fitOffset = false;
  int evals = 0;

  Strike strikeOf(const StrikeVector& x) const {
    Strike s;
    s.ball = ball;
    s.speed = x.speed();
    s.aimDeg = x.aimDeg();
    s.side = x.side();
    s.height = x.height();
    // keep the tip on the ball: project onto the disc of radius maxOffset
    const double r = std::hypot(s.side, s.height);
    if (r > maxOffset) s.side *= maxOffset / r, s.height *= maxOffset / r;
    s.elevationDeg = fitElevation ? x.elevationDeg() : 0.0;
    return s;
  }
  double offsetOf(const StrikeVector& x) const { return fitOffset ? x.clock() : fixedOffset; }

  Simulation simulateFor(const StrikeVector& x, double until) {
    ++evals;
    State s = before;
    applyStrike(model, strikeOf(x), s, "fit");
    return simulateStruck(model, s, ball, until);
  }

  // the first free run again, weighted: the strike must explain the ball's first free run
  // before any later event may pull it (the physics after the first event is under test)
  const SampleSet* first = nullptr;
  double firstWeight = 0.0;  // set by the stages (unused while `first` is null)
  VecX rFirst;

  // residuals over `set` (measured times up to tEnd), the first run appended with its weight
  void residuals(const StrikeVector& x, const SampleSet& set, double tEnd, VecX& r) {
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
  double rmse(const StrikeVector& x, const SampleSet& set, double tEnd) {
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
std::vector<StrikeVector> bestDistinct(std::vector<std::pair<double, StrikeVector>> pts, const Box& box, int count) {
  std::stable_sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<StrikeVector> out;
  for (const auto& [f, x] : pts) {
    if (int(out.size()) == count) break;
    if (!std::isfinite(f)) continue;
    bool same = false;
    for (const StrikeVector& y : out) same = same || sameStart(x, y, box);
    if (!same) out.push_back(x);
  }
  return out;
}

// A start of the fit and the box it searches.
struct Guess {
  StrikeVector x0;
  Box box;
  bool recentred = false;  // the ring of aims moved it (InitialFit::aimRecentred)
};

// What the stages share: the data, the first guess, the three windows with their samples, the
// budget and the problem whose residuals every stage minimises.
struct StrikeFit {
  StrikeFit(const Model& model_, const State& before_, const Measurement& m_, const InitialFitOptions& opt_,
            const NoiseEstimate& noise_, const StrikeEstimate& st_, int ball_)
      : model(model_), before(before_), m(m_), opt(opt_), noise(noise_), st(st_), ball(ball_),
        pb(model_, before_, ball_, opt_.fitElevation, opt_.maxOffset) {}
  const Model& model;
  const State& before;
  const Measurement& m;
  const InitialFitOptions& opt;
  NoiseEstimate noise;
  StrikeEstimate st;
  int ball = -1;
  // first guess
  bool fitOffset = false;
  double t0 = 0.0, aim0 = 0.0, v0 = 0.0;
  Guess guess;
  // windows (measurement clock, s) and their samples
  double tFirst = 0.0, tBasin = 0.0, tEnd = 0.0;
  SampleSet firstSet, basinSet, fullSet;
  int budget = 0;
  double basinWeight = 0.0;  // the first free run's weight in the basin window
  Problem pb;
  VecX r;  // residuals of the objectives, reused
};

// the search box `box` with its speed and aim edges around speed v (m/s) and aim (deg): speed from
// half to twice the guess, aim within aimRange of it
Box centredBox(Box box, double v, double aim, const InitialFitOptions& opt) {
  box.lo[kSpeed] = std::max(kTune.speedFloor, kTune.speedLow * v);
  box.hi[kSpeed] = std::min(opt.maxSpeed, kTune.speedHigh * v + kTune.speedSlack);
  box.lo[kAim] = aim - kTune.aimRange;
  box.hi[kAim] = aim + kTune.aimRange;
  return box;
}

// Stage 1, the first guess: strike time, direction and speed from the first moving samples (the
// speed right after the strike is a little above what the first samples show: sliding friction
// has taken some), no spin; the box the stages search around it. A ball other than the first
// mover takes its own first motion.
void firstGuess(StrikeFit& f) {
  const InitialFitOptions& opt = f.opt;
  f.fitOffset = opt.fitTimeOffset && !opt.timeOffset;
  f.t0 = opt.timeOffset ? *opt.timeOffset : f.st.t;
  f.aim0 = f.st.aimDeg;
  f.v0 = std::max(f.st.v.norm() + f.model.slideDecel() * kTune.guessLag, kTune.guessMinSpeed);
  if (opt.ball >= 0 && opt.ball != f.st.ball) {
    const Track* tr = f.m.find(f.before.ids[size_t(opt.ball)]);
    Vec2 v;
    if (tr && trackVelocity(*tr, tr->t0(), tr->t0() + kTune.otherBallRun, v))
      f.aim0 = std::atan2(v.y(), v.x()) * 57.29577951308232, f.v0 = v.norm();
  }
  const int n = opt.fitElevation ? StrikeVector::kDimsWithElevation : StrikeVector::kDims;
  Box box{VecX(n), VecX(n)};
  // the strike lies between the last time the ball may have been at rest and its first moving
  // sample (a little slack for noise; tRest lies before the first row when the ball moves from it)
  const double tLo = std::min(f.st.tRest, f.t0) - kTune.clockBefore,
               tHi = std::max(f.st.tMove, f.t0) + kTune.clockAfter;
  box.lo.segment(kSide, 3) << -opt.maxOffset, -opt.maxOffset, tLo;
  box.hi.segment(kSide, 3) << opt.maxOffset, opt.maxOffset, tHi;
  box = centredBox(box, f.v0, f.aim0, opt);
  if (opt.fitElevation) box.lo[kElevation] = 0.0, box.hi[kElevation] = kTune.elevationMax;
  if (!f.fitOffset) box.lo[kClock] = f.t0 - kTune.heldClock, box.hi[kClock] = f.t0 + kTune.heldClock;
  StrikeVector x0(n);
  x0.head(StrikeVector::kDims) << f.v0, f.aim0, 0.0, 0.0, f.t0;
  if (opt.fitElevation) x0.elevationDeg() = kTune.elevationStart;
  f.guess = {x0, box, false};
}

// The windows: the struck ball's first free run (strike to just before its first measured
// event), the basin window (that run, its first two events and what follows: enough to show the
// side spin, short enough to simulate cheaply) and the fit window (InitialFitOptions::window),
// each with its samples; the first run's weight in the basin window and the budget.
void timeWindows(StrikeFit& f) {
  const InitialFitOptions& opt = f.opt;
  const double t0 = f.t0;
  const std::vector<Event> evs = detectEvents(f.m, f.model, f.before.ids, f.noise.sigma);
  const double tEvent1 = nthEventOf(evs, f.ball, t0 + kTune.firstRunGap, 1);
  const double tEvent2 = nthEventOf(evs, f.ball, t0 + kTune.firstRunGap, 2);
  f.tFirst = firstRunEnd(evs, f.ball, t0, kTune.basinMax, kTune.firstRunGap);
  f.tBasin = std::min({std::max((std::isfinite(tEvent2) ? tEvent2 : tEvent1) + kTune.basinTail, t0 + kTune.basinMin),
                       t0 + kTune.basinMax, f.m.t1()});
  auto through = [&](int nth, double cap) {
    const double te = nthEventOf(evs, f.ball, t0, nth);
    return std::min(
        {std::isfinite(te) ? std::max(te + kTune.windowTail, t0 + kTune.windowMin) : t0 + cap, t0 + cap, f.m.t1()});
  };
  f.tEnd = opt.window < 0.0  ? f.m.t1()
         : opt.window > 0.0 ? t0 + opt.window
                            : through(opt.events, kTune.windowCap);
  f.firstSet = ballSamples(f.m, f.before.ids, f.ball, t0 - kTune.simMargin, f.tFirst);
  if (opt.firstSegmentWeight > 0.0) {
    f.pb.first = &f.firstSet;
    f.pb.firstWeight = opt.firstSegmentWeight;
  }
  f.basinSet = flattenSamples(f.m, f.before.ids, f.tBasin);
  f.fullSet = flattenSamples(f.m, f.before.ids, f.tEnd);
  // the budget is shared out: a third for the basin window, the rest for the fit window
  f.budget = std::max(opt.maxEvals, kTune.minBudget);
  // the first free run counts basinFirstShare times as much as the basin window
  f.basinWeight = f.pb.first ? std::max(opt.firstSegmentWeight,
                                        std::sqrt(kTune.basinFirstShare * double(f.basinSet.t.size()) /
                                                  double(std::max<size_t>(1, f.firstSet.t.size()))))
                             : f.pb.firstWeight;
}

// the sum of squared residuals over `set` up to `until` (the current first-run weight)
Objective objective(StrikeFit& f, const SampleSet& set, double until) {
  return [&f, &set, until](const VecX& x) {
    f.pb.residuals(x, set, until, f.r);
    return f.r.squaredNorm();
  };
}
// ... and the residuals themselves, for Levenberg-Marquardt
Residuals residualsFor(StrikeFit& f, const SampleSet& set, double until) {
  return Residuals([&f, &set, until](const VecX& x, VecX& rr) { f.pb.residuals(x, set, until, rr); });
}

// Stage 2a0, the aim ring: aims all round the guess at four speeds (no spin), judged on the
// basin window. When its best lies outside the aim box of the guess (or moves the clock where
// speed and clock hang on each other), the guess's direction may be an outgoing one: the fit
// then runs from the ring's best as well, in a box around it, and the better fit of the whole
// window stands. Only the result decides: on real shots, whose physics the model only
// approximates, a wrong aim can fit the basin window better than the one the first rows show (3
// of 121 shots: 40-100 mm with the rows' aim, 260-400 mm with the ring's). Returns the guesses.
std::vector<Guess> aimRing(StrikeFit& f) {
  std::vector<Guess> guesses = {f.guess};
  if (!f.opt.aimRing) return guesses;
  const StrikeVector& x0 = f.guess.x0;
  const Box& box = f.guess.box;
  const Objective fBasin = objective(f, f.basinSet, f.tBasin);
  double bestF = INFINITY, bestAim = f.aim0, bestSpeed = f.v0, bestClock = x0.clock();
  const int nAim = int(std::lround(360.0 / kTune.ringStep));
  for (int k = 0; k < nAim; ++k)
    for (size_t j = 0; j < kTune.ringSpeeds.size(); ++j) {
      StrikeVector s0 = x0;
      s0.speed() = kTune.ringSpeeds[j] * f.v0, s0.aimDeg() = f.aim0 + kTune.ringStep * k;
      // where an event lies between the rest position and the first moving row, the rows say
      // nothing of the speed: the ball ran that chord in the time since its last rest row, or
      // in a half or a quarter of it, and was struck chord / speed before the row
      if (f.st.chord > 0.0 && f.fitOffset) {
        const double dt = kTune.ringRunShares[j] * std::max(f.st.tMove - f.st.tRest, kTune.ringMinRun);
        s0.speed() = std::clamp(f.st.chord / dt, box.lo[kSpeed], f.opt.maxSpeed);
        s0.clock() = std::clamp(f.st.tMove - dt, box.lo[kClock], box.hi[kClock]);
      }
      if (k > nAim / 2) s0.aimDeg() -= 360.0;
      const double v = fBasin(s0);
      if (v < bestF) bestF = v, bestAim = s0.aimDeg(), bestSpeed = s0.speed(), bestClock = s0.clock();
    }
  // the aim moves only out of its box (within it the screening below finds it); speed and
  // clock move with the ring's best where they hang on each other (st.chord)
  const bool moveAim = std::abs(bestAim - f.aim0) > kTune.aimRange;
  if (moveAim || bestClock != x0.clock()) {
    Guess g{x0, box, moveAim};
    const double aim = moveAim ? bestAim : f.aim0;
    g.x0.speed() = bestSpeed, g.x0.aimDeg() = aim, g.x0.clock() = bestClock;
    g.box = centredBox(box, bestSpeed, aim, f.opt);
    g.x0 = g.box.clamp(g.x0);
    guesses.push_back(g);
  }
  return guesses;
}

// Stage 2a, screening: every start over aim, speed, tip offset and clock around the guess, judged
// on the basin window (one short simulation each): the strike's landscape has many basins, and
// a cheap look at all of them picks where the optimisers start.
std::vector<std::pair<double, StrikeVector>> screen(StrikeFit& f, const Guess& g) {
  const Objective fBasin = objective(f, f.basinSet, f.tBasin);
  const double spacing = f.st.spacing;
  std::vector<std::pair<double, StrikeVector>> screened;
  for (double dAim : {0.0, -kTune.aimStep, kTune.aimStep})
    for (double fSpeed : {1.0, 1.0 - kTune.speedStep, 1.0 + kTune.speedStep})
      for (double dClock : {0.0, -kTune.clockStep * spacing})
        for (double side : {0.0, -kTune.spinStart, kTune.spinStart})
          for (double height : {0.0, -kTune.spinStart, kTune.spinStart}) {
            if (!f.fitOffset && dClock != 0.0) continue;
            StrikeVector s0 = g.x0;
            s0.speed() *= fSpeed, s0.aimDeg() += dAim, s0.side() = side, s0.height() = height, s0.clock() += dClock;
            s0 = g.box.clamp(s0);
            screened.push_back({fBasin(s0), s0});
          }
  return screened;
}

// Stage 2b, basin refinement: the best distinct screened starts refined in the basin window,
// Nelder-Mead to find the basin, Levenberg-Marquardt along the curved valley of speed against
// follow (Nelder-Mead alone stalls there). Returns the best distinct results (windowStarts).
std::vector<StrikeVector> refineBasins(StrikeFit& f, const Guess& g,
                                       const std::vector<std::pair<double, StrikeVector>>& screened) {
  const Objective fBasin = objective(f, f.basinSet, f.tBasin);
  const Residuals rs = residualsFor(f, f.basinSet, f.tBasin);
  NelderMeadOptions nm;
  nm.initialStep = kTune.basinSimplexStep;
  nm.xTol = kTune.basinSimplexTol;
  nm.maxRestarts = kTune.basinSimplexRestarts;
  nm.maxEvals = kTune.basinSimplexEvals.of(f.budget);
  LevenbergMarquardtOptions lm;
  lm.maxIterations = kTune.basinIterations;
  lm.maxEvals = kTune.basinValleyEvals.of(f.budget);
  std::vector<std::pair<double, StrikeVector>> basin;
  for (const StrikeVector& s0 : bestDistinct(screened, g.box, f.opt.basinStarts)) {
    OptimizeResult res = nelderMead(fBasin, s0, g.box, nm);
    OptimizeResult ref = levenbergMarquardt(rs, res.x, g.box, lm);
    if (ref.f < res.f) res = ref;
    basin.push_back({res.f, res.x});
  }
  return bestDistinct(basin, g.box, f.opt.windowStarts);
}

// Stage 2c, the first run: what the first free run alone demands, by Levenberg-Marquardt on it
// from the best basin result (side spin does not show there and stays as the basin fit put it).
// For the guard, from every distinct basin result: the run's own optimum is what the guard
// trusts, and one start can stall in the valley of speed against follow (elsewhere the run's fit
// is only one more start of the fit window, from the best basin result).
StrikeVector fitFirstRun(StrikeFit& f, const Guess& g, const std::vector<StrikeVector>& basinBest) {
  StrikeVector xRun = basinBest.front();
  if (f.firstSet.t.size() < size_t(kTune.firstRunMinSamples)) return xRun;
  const SampleSet* keep = f.pb.first;
  f.pb.first = nullptr;
  LevenbergMarquardtOptions lr;
  lr.maxIterations = kTune.basinIterations;
  lr.maxEvals = kTune.firstRunEvals.of(f.budget);
  const Residuals rRun = residualsFor(f, f.firstSet, f.tFirst);
  double bestRun = INFINITY;
  const std::vector<StrikeVector> runStarts =
      f.opt.holdFirstRun ? basinBest : std::vector<StrikeVector>{basinBest.front()};
  for (const StrikeVector& s0 : runStarts) {
    const OptimizeResult o = levenbergMarquardt(rRun, s0, g.box, lr);
    if (o.f < bestRun) bestRun = o.f, xRun = o.x;
  }
  f.pb.first = keep;
  return xRun;
}

// the Levenberg-Marquardt options of the fit window (stage 3 and the guard's refits)
LevenbergMarquardtOptions windowValley(const StrikeFit& f) {
  LevenbergMarquardtOptions lm;
  lm.maxIterations = kTune.windowIterations;
  lm.maxEvals = kTune.windowValleyEvals.of(f.budget);
  return lm;
}

// Stage 3, the fit window: Levenberg-Marquardt from the best distinct basin results and the first
// run's own fit, then Nelder-Mead to step over the jumps an appearing or vanishing event makes,
// then Levenberg-Marquardt again. Returns the best point.
StrikeVector fitWindow(StrikeFit& f, const Guess& g, const std::vector<StrikeVector>& basinBest,
                       const StrikeVector& xRun) {
  const Residuals rFull = residualsFor(f, f.fullSet, f.tEnd);
  const Objective full = objective(f, f.fullSet, f.tEnd);
  const LevenbergMarquardtOptions lm = windowValley(f);
  OptimizeResult best;
  best.f = INFINITY;
  std::vector<StrikeVector> starts = basinBest;
  if (!sameStart(xRun, basinBest.front(), g.box)) starts.push_back(xRun);
  for (const StrikeVector& x : starts) {
    OptimizeResult res = levenbergMarquardt(rFull, x, g.box, lm);
    if (res.f < best.f) best = res;
  }
  NelderMeadOptions nm;
  nm.initialStep = kTune.windowSimplexStep;
  nm.xTol = kTune.windowSimplexTol;
  nm.maxRestarts = kTune.windowSimplexRestarts;
  nm.maxEvals = kTune.windowSimplexEvals.of(f.budget);
  OptimizeResult res = nelderMead(full, best.x, g.box, nm);
  if (res.f < best.f) {
    best = res;
    OptimizeResult ref = levenbergMarquardt(rFull, best.x, g.box, lm);
    if (ref.f < best.f) best = ref;
  }
  return best.x;
}

// One guess's fit: the strike and its errors.
struct Branch {
  StrikeVector x;
  bool basinKept = false;
  double rmseFirstRun = 0.0, rmse = INFINITY;
};

// Stage 4, the guard (only with holdFirstRun, and only where the model explains the first free run
// by itself, within guardFloors: else there is no right strike to keep): a window fit that moves
// the strike away from what the run demands is trading an error of the physics under test for a
// wrong strike; the window is then fitted again with the run held (counted guardFirstShare times
// as much as the whole window), from the run's own fit and from the window fit; of those, the
// basin results and the run's own fit, the one that explains the run and the window best stands.
void guardFirstRun(StrikeFit& f, const Guess& g, const std::vector<StrikeVector>& basinBest,
                   const StrikeVector& xRun, Branch& br) {
  if (!f.opt.holdFirstRun || f.firstSet.t.empty()) return;
  Problem& pb = f.pb;
  const double floor = std::max(f.noise.rms, kTune.guardMinFloor);
  const double runOwn = pb.rmse(xRun, f.firstSet, f.tFirst);
  const double limit = std::max(runOwn + kTune.guardExcess * floor, kTune.guardFloors * floor);
  auto runOk = [&](const StrikeVector& x) { return pb.rmse(x, f.firstSet, f.tFirst) <= limit; };
  if (runOwn <= kTune.guardFloors * floor && !runOk(br.x)) {
    br.basinKept = true;
    const Residuals rFull = residualsFor(f, f.fullSet, f.tEnd);
    const LevenbergMarquardtOptions lm = windowValley(f);
    pb.firstWeight = std::max(f.opt.firstSegmentWeight,
                              std::sqrt(kTune.guardFirstShare * double(f.fullSet.t.size()) /
                                        double(std::max<size_t>(1, f.firstSet.t.size()))));
    std::vector<StrikeVector> held = {xRun};
    for (const StrikeVector& x : {xRun, br.x}) held.push_back(levenbergMarquardt(rFull, x, g.box, lm).x);
    held.insert(held.end(), basinBest.begin(), basinBest.end());
    pb.firstWeight = f.opt.firstSegmentWeight;
    double bestAll = INFINITY;
    StrikeVector chosen = xRun;
    for (const StrikeVector& x : held)
      if (runOk(x))
        if (const double e = pb.rmse(x, f.fullSet, f.tEnd); e < bestAll) bestAll = e, chosen = x;
    br.x = chosen;
  }
  br.rmseFirstRun = pb.rmse(br.x, f.firstSet, f.tFirst);
}

// Stage 5, the spin escape (kTune.escapeFloors): the chosen fit's tip offsets replaced by each
// point of a grid, judged over the whole window (one simulation each); the best few distinct
// points refined there by Levenberg-Marquardt. A result stands only where it lowers the window's
// error and, with holdFirstRun, still explains the first free run as the guard asks (a wrong
// model must not buy a smaller error later with a wrong strike).
void escapeSpin(StrikeFit& f, const Guess& g, Branch& br) {
  const double floor = std::max(f.noise.rms, kTune.guardMinFloor);
  if (!f.opt.spinEscape || !(br.rmse > kTune.escapeFloors * floor)) return;
  const Objective full = objective(f, f.fullSet, f.tEnd);
  std::vector<std::pair<double, StrikeVector>> grid;
  for (double side : kTune.escapeSpins)
    for (double height : kTune.escapeSpins) {
      StrikeVector s0 = br.x;
      s0.side() = side, s0.height() = height;
      s0 = g.box.clamp(s0);
      grid.push_back({full(s0), s0});
    }
  const Residuals rFull = residualsFor(f, f.fullSet, f.tEnd);
  const LevenbergMarquardtOptions lm = windowValley(f);
  const double runLimit = br.rmseFirstRun + kTune.guardExcess * floor;
  for (const StrikeVector& s0 : bestDistinct(grid, g.box, kTune.escapeStarts)) {
    const StrikeVector x = levenbergMarquardt(rFull, s0, g.box, lm).x;
    const double e = f.pb.rmse(x, f.fullSet, f.tEnd);
    if (!(e < br.rmse)) continue;
    const double run = f.firstSet.t.empty() ? 0.0 : f.pb.rmse(x, f.firstSet, f.tFirst);
    if (f.opt.holdFirstRun && !f.firstSet.t.empty() && run > std::max(runLimit, kTune.guardFloors * floor)) continue;
    br.x = x, br.rmse = e;
    if (f.opt.holdFirstRun && !f.firstSet.t.empty()) br.rmseFirstRun = run;
  }
}

// stages 2a to 4 from one guess in its box
Branch fitFrom(StrikeFit& f, const Guess& g) {
  f.pb.firstWeight = f.basinWeight;
  const std::vector<std::pair<double, StrikeVector>> screened = screen(f, g);
  const std::vector<StrikeVector> basinBest = refineBasins(f, g, screened);
  f.pb.firstWeight = f.opt.firstSegmentWeight;
  const StrikeVector xRun = fitFirstRun(f, g, basinBest);
  Branch br;
  br.x = fitWindow(f, g, basinBest, xRun);
  guardFirstRun(f, g, basinBest, xRun, br);
  br.rmse = f.pb.rmse(br.x, f.fullSet, f.tEnd);
  escapeSpin(f, g, br);
  return br;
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
  StrikeFit f(model, before, m, opt, noise, st, out.ball);
  firstGuess(f);
  f.pb.fixedOffset = f.t0, f.pb.fitOffset = f.fitOffset;
  timeWindows(f);
  out.rmseGuess = f.pb.rmse(f.guess.x0, f.fullSet, f.tEnd);
  f.pb.firstWeight = f.basinWeight;
  const std::vector<Guess> guesses = aimRing(f);

  // the first guess's fit stands unless the ring's is better (a non-finite error never wins)
  Branch chosen = fitFrom(f, guesses[0]);
  for (size_t g = 1; g < guesses.size(); ++g) {
    Branch b = fitFrom(f, guesses[g]);
    if (b.rmse < chosen.rmse) chosen = std::move(b), out.aimRecentred = guesses[g].recentred;
  }
  out.basinKept = chosen.basinKept;
  out.rmseFirstRun = chosen.rmseFirstRun;

  out.ok = true;
  out.strike = f.pb.strikeOf(chosen.x);
  out.timeOffset = f.pb.offsetOf(chosen.x);
  out.state = before;
  applyStrike(model, out.strike, out.state, "fit");
  out.rmse = chosen.rmse;
  out.window = f.tEnd;
  out.firstRunEnd = f.tFirst;
  out.evals = f.pb.evals;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace carom
