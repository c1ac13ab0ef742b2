// Global search and local refinement of fitPhysics over growing windows of the data.
//
// Billiard trajectories are chaotic: a small error at an early event grows through every later
// one. So the strike and the physics are found together on the first part of each shot, and
// each later window starts from the last one's result (a continuation). On the first window a
// bounded Nelder-Mead searches the physics from several starts with the strikes held (it is
// derivative-free and steps over the jumps that events make); in every window
// Levenberg-Marquardt then refines physics and strikes jointly: directly for one shot, for
// several (each shot's strike eliminated from the joint step, fit_joint.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/core/parallel.h"

#include "carom/diagnose/tuning.h"
#include "diagnose/fit_problem.h"

namespace carom::fitting {
namespace {

void globalSearch(FitProblem& pb, double frac) {
  const int np = pb.np;
  VecX r;
  const Objective f = [&](const VecX& x) {
    pb.physicsResiduals(x, r);
    return r.allFinite() ? r.squaredNorm() : INFINITY;
  };
  std::vector<VecX> starts = {pb.searchBox.clamp(pb.p)};
  for (int s = 1; s < pb.opt.starts; ++s) {
    VecX q = pb.p;
    for (int k = 0; k < np; ++k) {
      // spread over the search box, alternately above and below the start
      const double fr = kFitTuning.startSpread * double((s + 1) / 2) * ((s + k) % 2 ? 1.0 : -1.0);
      q[k] = pb.p[k] + fr * (pb.searchBox.hi[k] - pb.searchBox.lo[k]);
    }
    starts.push_back(pb.searchBox.clamp(q));
  }
  NelderMeadOptions nm;
  nm.maxEvals = pb.opt.globalEvals;
  nm.initialStep = kFitTuning.globalStep;
  nm.xTol = kFitTuning.globalTol;
  nm.maxRestarts = kFitTuning.globalRestarts;
  const OptimizeResult g = nelderMeadMultiStart(f, starts, pb.searchBox, nm);
  pb.p = g.x;
  if (pb.opt.progress)
    std::fprintf(stderr, "fit: global search on the first %.0f%%: rmse %.2f mm (%d simulations)\n", frac * 100,
                 std::sqrt(g.f / double(pb.residualCount() / 2)) * 1e3, pb.evals.load());
}

void refine(FitProblem& pb, double frac) {
  const int np = pb.np, ns = pb.ns;
  if (pb.cs.size() == 1) {
    CaseData& d = pb.cs[0];
    const Box sbox = pb.freeBox(d);
    Box jb{VecX(np + ns), VecX(np + ns)};
    jb.lo << pb.pbox.lo, sbox.lo;
    jb.hi << pb.pbox.hi, sbox.hi;
    VecX x0(np + ns);
    x0 << pb.p, pb.freeStrike(d, d.x);
    LevenbergMarquardtOptions lo;
    lo.maxIterations = frac < 1.0 ? 8 : 20;
    lo.maxEvals = 25 * (np + ns);
    const OptimizeResult o = levenbergMarquardt([&](const VecX& x, VecX& r) { pb.jointResiduals(x, r); }, x0, jb, lo);
    pb.p = o.x.head(np);
    d.x = pb.fullStrike(d, o.x.tail(ns));
    return;
  }
  // several shots: the strikes follow the physics first, then physics and strikes move together
  // (fit_joint.cpp: refining them in turns stalls where a strike number trades with a parameter)
  const int rounds = frac < 1.0 ? 1 : pb.opt.rounds;
  for (int round = 0; round < rounds; ++round) {
    pb.refitStrikes(frac < 1.0 ? kFitTuning.strikeRefitIterations : kFitTuning.strikeRefitIterationsFull);
    jointRefine(pb, frac < 1.0 ? kFitTuning.jointIterations : kFitTuning.jointIterationsFull);
  }
}

}  // namespace

void searchWindows(FitProblem& pb, bool wholeOnly, bool global) {
  bool first = !wholeOnly && global;
  for (double frac : kFitTuning.windows) {
    if (wholeOnly && frac < 1.0) continue;
    pb.setWindow(frac);
    if (pb.residualCount() == 0) continue;
    if (pb.np == 0) {
      pb.refitStrikes(frac < 1.0 ? kFitTuning.strikeOnlyIterations : kFitTuning.strikeOnlyIterationsFull);
      continue;
    }
    if (first) globalSearch(pb, frac), first = false;
    if (pb.opt.refine) refine(pb, frac);
    pb.setPhysics(pb.p);
    if (pb.opt.progress) {
      VecX r;
      pb.physicsResiduals(pb.p, r);
      std::fprintf(stderr, "fit: first %.0f%% of the data: rmse %.2f mm (%d simulations)\n", frac * 100,
                   std::sqrt(r.squaredNorm() / double(r.size() / 2)) * 1e3, pb.evals.load());
    }
  }
}

namespace {
// shot d's strike fitted from scratch with `io` (ball set here) under the shot's current
// physics, kept where it lowers the shot's sum of squares `ss` (which it updates)
void refitFromScratch(FitProblem& pb, CaseData& d, InitialFitOptions io, double& ss) {
  io.ball = d.sb.ball;
  const InitialFit f = fitInitialState(d.c->model, d.c->before, d.c->measured, io);
  pb.evals += f.evals;
  if (!f.ok) return;
  CaseData trial = d;
  trial.sb = strikeBoxAround(f, pb.opt.initial);
  const StrikeVector x = strikeVector(f);
  VecX r;
  pb.caseResiduals(trial, x, r);
  if (r.allFinite() && r.squaredNorm() < ss) ss = r.squaredNorm(), d.x = x, d.sb = trial.sb;
}
}  // namespace

InitialFit initialOf(const CaseData& d) {
  InitialFit f;
  f.ok = true;
  f.ball = d.sb.ball;
  f.strike = strikeOf(d.sb, d.x);
  f.timeOffset = d.x.clock();
  f.state = d.c->before;
  applyStrike(d.c->model, f.strike, f.state, "fit");
  return f;
}

void subsetStarts(FitProblem& pb, std::vector<FitCase>& cases) {
  const FitTuning& T = kFitTuning;
  const size_t n = cases.size(), m = size_t(T.subsetShots);
  const size_t groups = std::min(size_t(T.subsetGroups), n / m);
  // candidates: the current physics and each subset's
  std::vector<VecX> cand = {pb.p};
  for (size_t g = 0; g < groups; ++g) {
    std::vector<FitCase> sub;
    std::vector<InitialFit> from;
    // shots g, g + G, g + 2G, ... (spread over the name order)
    for (size_t k = 0; k < m; ++k) {
      const size_t i = (g + k * groups) % n;
      sub.push_back(cases[i]);
      from.push_back(initialOf(pb.cs[i]));
    }
    FitOptions o = pb.opt;
    o.subsetStarts = false;
    o.polish = false;
    o.progress = false;
    const FitResult r = fitPhysics(sub, pb.params, o, &from);
    pb.evals += r.evals;
    cand.push_back(pb.pbox.clamp(r.value));
    if (pb.opt.progress)
      std::fprintf(stderr, "fit: physics of subset %zu/%zu (%zu shots): rmse %.2f mm (%d simulations)\n", g + 1, groups,
                   m, r.rmse * 1e3, pb.evals.load());
  }
  // each candidate over every shot, strikes refined from the current ones and fitted afresh
  pb.setWindow(1.0);
  const std::vector<VecX> x0 = [&] {
    std::vector<VecX> x;
    for (const CaseData& d : pb.cs) x.push_back(d.x);
    return x;
  }();
  const std::vector<StrikeBox> sb0 = [&] {
    std::vector<StrikeBox> b;
    for (const CaseData& d : pb.cs) b.push_back(d.sb);
    return b;
  }();
  double best = INFINITY;
  VecX bestP = pb.p;
  std::vector<VecX> bestX = x0;
  std::vector<StrikeBox> bestSb = sb0;
  for (size_t c = 0; c < cand.size(); ++c) {
    pb.setPhysics(cand[c]);
    for (size_t i = 0; i < pb.cs.size(); ++i) pb.cs[i].x = x0[i], pb.cs[i].sb = sb0[i];
    std::vector<double> ss(pb.cs.size(), INFINITY);
    parallelFor(pb.cs.size(), pb.opt.jobs, [&](size_t i) {
      CaseData& d = pb.cs[i];
      VecX r;
      pb.caseResiduals(d, d.x, r);
      ss[i] = r.allFinite() ? r.squaredNorm() : INFINITY;
      InitialFitOptions io = pb.opt.initial;
      io.maxEvals = T.subsetStrikeEvals;
      refitFromScratch(pb, d, io, ss[i]);
    });
    // judged by the median shot's RMS: under physics near the truth most strikes find their
    // basin on a short fit while some do not, and a few shots in wrong basins must not decide
    std::vector<double> per;
    for (size_t i = 0; i < pb.cs.size(); ++i)
      per.push_back(pb.cs[i].samples.t.empty() ? 0.0 : std::sqrt(ss[i] / double(pb.cs[i].samples.t.size())));
    std::nth_element(per.begin(), per.begin() + long(per.size() / 2), per.end());
    const double rmse = per[per.size() / 2];
    if (pb.opt.progress)
      std::fprintf(stderr, "fit: %s over every shot: median shot rmse %.2f mm (%d simulations)\n",
                   c == 0 ? "the start's physics" : ("subset " + std::to_string(c) + "'s physics").c_str(), rmse * 1e3,
                   pb.evals.load());
    if (rmse < best) {
      best = rmse, bestP = cand[c];
      bestX.clear(), bestSb.clear();
      for (const CaseData& d : pb.cs) bestX.push_back(d.x), bestSb.push_back(d.sb);
    }
  }
  pb.p = bestP;
  for (size_t i = 0; i < pb.cs.size(); ++i) pb.cs[i].x = bestX[i], pb.cs[i].sb = bestSb[i];
  pb.setPhysics(pb.p);
  // under the chosen physics every strike as thoroughly as a fit of the strikes alone
  polishStrikes(pb);
  if (pb.opt.progress) std::fprintf(stderr, "fit: strikes fitted under the chosen physics (%d simulations)\n", pb.evals.load());
}

void polishStrikes(FitProblem& pb) {
  const FitTuning& T = kFitTuning;
  pb.setWindow(1.0);
  parallelFor(pb.cs.size(), pb.opt.jobs, [&](size_t i) {
    CaseData& d = pb.cs[i];
    VecX r;
    pb.caseResiduals(d, d.x, r);
    double now = r.allFinite() ? r.squaredNorm() : INFINITY;
    InitialFitOptions io = pb.opt.initial;
    io.basinStarts = std::max(io.basinStarts, T.strikeOnlyBasinStarts);
    io.windowStarts = std::max(io.windowStarts, T.strikeOnlyWindowStarts);
    refitFromScratch(pb, d, io, now);
  });
}

}  // namespace carom::fitting
