// Global search and local refinement of fitPhysics over growing windows of the data.
//
// Billiard trajectories are chaotic: a small error at an early event grows through every later
// one. So the strike and the physics are found together on the first part of each shot, and
// each later window starts from the last one's result (a continuation). On the first window a
// bounded Nelder-Mead searches the physics from several starts with the strikes held (it is
// derivative-free and steps over the jumps that events make); in every window
// Levenberg-Marquardt then refines physics and strikes: jointly for one shot, alternately for
// several (strikes with the physics held, then the physics with the strikes held).
#include <cmath>
#include <cstdio>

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
  nm.initialStep = 0.1;
  nm.xTol = 1e-4;
  nm.maxRestarts = 1;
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
  const int rounds = frac < 1.0 ? 1 : pb.opt.rounds;
  for (int round = 0; round < rounds; ++round) {
    pb.refitStrikes(frac < 1.0 ? 5 : 8);
    LevenbergMarquardtOptions lo;
    lo.maxIterations = 10;
    lo.maxEvals = 20 * (np + 1);
    pb.p = levenbergMarquardt([&](const VecX& x, VecX& r) { pb.physicsResiduals(x, r); }, pb.p, pb.pbox, lo).x;
  }
}

}  // namespace

void searchWindows(FitProblem& pb, bool wholeOnly) {
  bool first = !wholeOnly;
  for (double frac : kFitTuning.windows) {
    if (wholeOnly && frac < 1.0) continue;
    pb.setWindow(frac);
    if (pb.residualCount() == 0) continue;
    if (pb.np == 0) {
      pb.refitStrikes(frac < 1.0 ? 8 : 15);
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

}  // namespace carom::fitting
