#include "diagnose/fit_problem.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/core/error.h"
#include "carom/core/parallel.h"
#include "carom/diagnose/tuning.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/evolve.h"
#include "carom/physics/rail_formula.h"

namespace carom::fitting {

StrikeVector strikeVector(const InitialFit& f) {
  StrikeVector x(StrikeVector::kDims);
  x << *f.strike.speed, f.strike.aimDeg, f.strike.side, f.strike.height, f.timeOffset;
  return x;
}

Strike strikeOf(const StrikeBox& sb, const StrikeVector& x) {
  Strike s;
  s.ball = sb.ball;
  s.speed = x.speed();
  s.aimDeg = x.aimDeg();
  s.side = x.side();
  s.height = x.height();
  const double r = std::hypot(s.side, s.height);
  if (r > sb.maxOffset) s.side *= sb.maxOffset / r, s.height *= sb.maxOffset / r;
  s.elevationDeg = sb.elevationDeg;
  return s;
}

StrikeBox strikeBoxAround(const InitialFit& f, const InitialFitOptions& o) {
  StrikeBox sb;
  sb.maxOffset = o.maxOffset;
  sb.ball = f.ball;
  sb.elevationDeg = f.strike.elevationDeg;
  const FitTuning& T = kFitTuning;
  const double v = *f.strike.speed;
  sb.box.lo = VecX(StrikeVector::kDims);
  sb.box.hi = VecX(StrikeVector::kDims);
  sb.box.lo << std::max(T.strikeBoxSpeedFloor, T.strikeBoxSpeedLow * v), f.strike.aimDeg - T.strikeBoxAim,
      -o.maxOffset, -o.maxOffset, f.timeOffset - T.strikeBoxClock;
  sb.box.hi << std::min(o.maxSpeed, T.strikeBoxSpeedHigh * v + T.strikeBoxSpeedSlack), f.strike.aimDeg + T.strikeBoxAim,
      o.maxOffset, o.maxOffset, f.timeOffset + T.strikeBoxClock;
  // a stored strike may sit outside the box it would get today: widen, never clamp it
  sb.box.lo = sb.box.lo.cwiseMin(strikeVector(f));
  sb.box.hi = sb.box.hi.cwiseMax(strikeVector(f));
  return sb;
}

FitProblem::FitProblem(std::vector<FitCase>& cases, const std::vector<FreeParam>& ps, const FitOptions& o,
                       const std::vector<InitialFit>* initial)
    : params(ps), opt(o) {
  const FitTuning& T = kFitTuning;
  np = int(params.size());
  ns = opt.holdStrike ? 1 : StrikeVector::kDims;
  // parameters whose default is an empirical law (NaN: e_rail, mu_rail) start from a constant
  // (their row's fitStart in baseline_param_list.inc)
  for (FitCase& c : cases)
    for (const FreeParam& fp : params)
      if (!std::isfinite(getParam(c.model, fp))) {
        const BaselineParam* b = fp.law.empty() ? findBaselineParam(fp.name) : nullptr;
        setParam(c.model, fp, b && std::isfinite(b->fitStart) ? b->fitStart : 0.5 * (fp.lo + fp.hi));
      }
  motion = !cases.empty() && cases[0].model.hasMotionEffects();

  // initial states under the starting physics (shots in parallel, each into its own slot)
  std::vector<InitialFit> fits(cases.size());
  parallelFor(cases.size(), opt.jobs, [&](size_t i) {
    FitCase& c = cases[i];
    if (initial && i < initial->size() && (*initial)[i].ok) {
      fits[i] = (*initial)[i];
    } else {
      InitialFitOptions io = opt.initial;
      io.ball = c.ball;
      if (np == 0) {
        io.basinStarts = std::max(io.basinStarts, T.strikeOnlyBasinStarts);
        io.windowStarts = std::max(io.windowStarts, T.strikeOnlyWindowStarts);
      }
      fits[i] = fitInitialState(c.model, c.before, c.measured, io);
      evals += fits[i].evals;
    }
  });
  for (size_t i = 0; i < cases.size(); ++i) {
    FitCase& c = cases[i];
    const InitialFit& f = fits[i];
    if (!f.ok) throw InputError(c.name, "cannot fit the initial state: " + f.message);
    CaseData d;
    d.c = &c;
    d.samples = flattenSamples(c.measured, c.before.ids);
    d.allSamples = d.samples.t.size();
    d.sb = strikeBoxAround(f, opt.initial);
    d.x = strikeVector(f);
    d.held = opt.holdStrike;
    if (d.held && f.stateGiven) d.given = f.state;
    d.tEnd = c.measured.t1();
    cs.push_back(std::move(d));
    if (opt.progress && !(initial && i < initial->size() && (*initial)[i].ok))
      std::fprintf(stderr, "fit: initial state of %s: rmse %.1f mm\n", c.name.c_str(), f.rmse * 1e3);
  }
  if (residualCount() == 0) throw InputError("fit", "no measured samples");

  pbox = Box{VecX(np), VecX(np)};
  for (int k = 0; k < np; ++k) pbox.lo[k] = params[size_t(k)].lo, pbox.hi[k] = params[size_t(k)].hi;
  p = VecX(np);
  for (int k = 0; k < np; ++k) p[k] = getParam(cases[0].model, params[size_t(k)]);
  p = np ? pbox.clamp(p) : p;
  // the search box: the plausible range around the start (the refinement uses the whole box)
  searchBox = pbox;
  for (int k = 0; k < np; ++k) {
    const double w = p[k] != 0.0 ? T.searchWidthFactor * std::abs(p[k]) : T.searchZeroShare * (pbox.hi[k] - pbox.lo[k]);
    searchBox.lo[k] = std::max(pbox.lo[k], p[k] - w);
    searchBox.hi[k] = std::min(pbox.hi[k], p[k] + w);
    if (!(searchBox.hi[k] > searchBox.lo[k])) searchBox.lo[k] = pbox.lo[k], searchBox.hi[k] = pbox.hi[k];
  }
  setPhysics(p);
}

VecX FitProblem::freeStrike(const CaseData& d, const VecX& x) const { return d.held ? VecX(x.tail(1)) : x; }

StrikeVector FitProblem::fullStrike(const CaseData& d, const VecX& f) const {
  if (!d.held) return f;
  StrikeVector x = d.x;
  x.clock() = f[0];
  return x;
}

Box FitProblem::freeBox(const CaseData& d) const {
  if (!d.held) return d.sb.box;
  return Box{d.sb.box.lo.tail(1), d.sb.box.hi.tail(1)};
}

void FitProblem::setPhysics(const VecX& x) {
  for (CaseData& d : cs)
    for (size_t k = 0; k < params.size(); ++k) setParam(d.c->model, params[k], x[int(k)]);
}

void FitProblem::caseResiduals(const CaseData& d, const StrikeVector& xs, VecX& r) {
  ++evals;
  State s = d.given ? *d.given : d.c->before;
  if (!d.given) applyStrike(d.c->model, strikeOf(d.sb, xs), s, "fit");
  Simulation shot;
  try {
    shot = simulateStruck(d.c->model, s, d.sb.ball, d.tEnd - xs.clock() + kFitTuning.simMargin);
  } catch (const FormulaRangeError& e) {  // a trial that gives a formula law an unphysical value
    infeasibleResiduals(d.c->model, Eigen::Index(2 * d.samples.t.size()), e.excess(), r);
    return;
  }
  positionResiduals(d.c->model, shot, d.samples, xs.clock(), r);
}

void FitProblem::physicsResiduals(const VecX& x, VecX& r) {
  setPhysics(x);
  r.resize(Eigen::Index(residualCount()));
  std::vector<Eigen::Index> at(cs.size() + 1, 0);
  for (size_t i = 0; i < cs.size(); ++i) at[i + 1] = at[i] + Eigen::Index(2 * cs[i].samples.t.size());
  parallelFor(cs.size(), opt.jobs, [&](size_t i) {
    VecX rc;
    caseResiduals(cs[i], cs[i].x, rc);
    r.segment(at[i], rc.size()) = rc;
  });
}

void FitProblem::jointResiduals(const VecX& x, VecX& r) {
  setPhysics(x.head(np));
  caseResiduals(cs[0], fullStrike(cs[0], x.tail(ns)), r);
}

void FitProblem::refitStrikes(int maxIterations) {
  parallelFor(cs.size(), opt.jobs, [&](size_t i) {
    CaseData& d = cs[i];
    LevenbergMarquardtOptions lo;
    lo.maxIterations = maxIterations;
    lo.maxEvals = kFitTuning.strikeRefitEvalsPerIteration * maxIterations;
    const OptimizeResult o = levenbergMarquardt(
        [&](const VecX& xs, VecX& r) { caseResiduals(d, fullStrike(d, xs), r); }, freeStrike(d, d.x), freeBox(d), lo);
    d.x = fullStrike(d, o.x);
  });
}

void FitProblem::setWindow(double frac) {
  for (CaseData& d : cs) {
    const double t0 = d.x.clock(), t1 = d.c->measured.t1();
    d.tEnd = frac >= 1.0 ? t1 : t0 + frac * (t1 - t0);
    d.samples = flattenSamples(d.c->measured, d.c->before.ids, frac >= 1.0 ? INFINITY : d.tEnd);
  }
}

size_t FitProblem::residualCount() const {
  size_t n = 0;
  for (const CaseData& d : cs) n += 2 * d.samples.t.size();
  return n;
}

Snapshot FitProblem::snapshot() {
  Snapshot b;
  b.p = p;
  for (const CaseData& d : cs) b.x.push_back(d.x), b.sb.push_back(d.sb);
  setWindow(1.0);
  VecX r;
  physicsResiduals(p, r);
  b.rmse = r.size() > 0 && r.allFinite() ? std::sqrt(r.squaredNorm() / double(r.size() / 2)) : INFINITY;
  return b;
}

void FitProblem::restore(const Snapshot& b) {
  p = b.p;
  for (size_t i = 0; i < cs.size(); ++i) cs[i].x = b.x[i], cs[i].sb = b.sb[i];
  setPhysics(p);
}

}  // namespace carom::fitting
