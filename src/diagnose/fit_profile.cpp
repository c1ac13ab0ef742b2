// Profile of one or two physics parameters: on a grid over the search box, and then in rounds of
// halved spacing around the best point, every shot's strike is refitted from scratch, so each
// value of the physics is judged with the strike it needs. With the strikes held, a strike
// fitted under the wrong physics can lead the physics astray, and where the event sequence hangs
// on a parameter the joint fit stops in a neighbouring basin. The grid is finer on the exact
// evolver than on the general one (motion effects), where each simulation costs more; which one
// runs is a property of the model, so the same input always takes the same path.
#include <cmath>
#include <cstdio>
#include <vector>

#include "carom/core/parallel.h"
#include "carom/diagnose/tuning.h"
#include "diagnose/fit_problem.h"

namespace carom::fitting {

bool profile(FitProblem& pb) {
  const FitTuning& T = kFitTuning;
  // the profiled parameters: all of them (one or two), or the ones asked for (the new member of
  // a set, the others held at their current values on the grid)
  std::vector<int> dims;
  if (pb.opt.profileOnly.empty()) {
    for (int k = 0; k < pb.np; ++k) dims.push_back(k);
  } else {
    for (int k : pb.opt.profileOnly)
      if (k >= 0 && k < pb.np) dims.push_back(k);
  }
  const int np = int(dims.size());
  if (np < 1 || np > 2 || !pb.opt.profile || pb.opt.holdStrike) return false;
  const int grid =
      pb.motion ? (np == 1 ? T.profileGrid1Motion : T.profileGrid2Motion) : (np == 1 ? T.profileGrid1 : T.profileGrid2);
  const int rounds = pb.motion ? T.profileRoundsMotion : T.profileRounds;
  const int strikeEvals = pb.motion ? T.profileStrikeEvalsMotion : T.profileStrikeEvals;
  const bool refineOnly = pb.opt.profileStrikes == FitOptions::ProfileStrikes::Refine ||
      (pb.motion && pb.opt.profileStrikes == FitOptions::ProfileStrikes::RefineOnMotion);

  // every shot's strike from scratch at physics q; the RMSE over all shots (each shot's samples
  // counted once)
  auto evaluate = [&](const VecX& q, std::vector<InitialFit>& fs) -> double {
    pb.setPhysics(q);
    fs.assign(pb.cs.size(), InitialFit{});
    if (refineOnly) {
      // strikes refined from the current point (the problem's), each shot's RMSE over all its data
      const std::vector<VecX> from = [&] {
        std::vector<VecX> x;
        for (const CaseData& d : pb.cs) x.push_back(d.x);
        return x;
      }();
      pb.setWindow(1.0);
      pb.refitStrikes(T.profileRefineIterations);
      parallelFor(pb.cs.size(), pb.opt.jobs, [&](size_t i) {
        CaseData& d = pb.cs[i];
        VecX r;
        pb.caseResiduals(d, d.x, r);
        InitialFit& f = fs[i];
        f = initialOf(d);
        f.ok = r.allFinite();
        f.rmse = d.samples.t.empty() ? 0.0 : std::sqrt(r.squaredNorm() / double(d.samples.t.size()));
      });
      for (size_t i = 0; i < pb.cs.size(); ++i) pb.cs[i].x = from[i];
    } else {
      parallelFor(pb.cs.size(), pb.opt.jobs, [&](size_t i) {
        FitCase& c = *pb.cs[i].c;
        InitialFitOptions io = pb.opt.initial;
        io.ball = pb.cs[i].sb.ball;
        io.maxEvals = strikeEvals;
        fs[i] = fitInitialState(c.model, c.before, c.measured, io);
        pb.evals += fs[i].evals;
      });
    }
    double ss = 0.0, n = 0.0;
    for (size_t i = 0; i < pb.cs.size(); ++i) {
      if (!fs[i].ok) return INFINITY;
      const double m = double(pb.cs[i].allSamples);
      ss += fs[i].rmse * fs[i].rmse * m, n += m;
    }
    return n > 0.0 ? std::sqrt(ss / n) : INFINITY;
  };

  // every evaluated point is kept with its RSS (the profile's standard errors, fit_uncertainty.cpp)
  const Box& sb = pb.searchBox;
  ProfileRecord& rec = pb.profiled;
  rec = ProfileRecord{};
  rec.dims = dims;
  rec.step = VecX(np);
  for (int k = 0; k < np; ++k) rec.step[k] = (sb.hi[dims[size_t(k)]] - sb.lo[dims[size_t(k)]]) / grid;
  double samples = 0.0;
  for (const CaseData& d : pb.cs) samples += double(d.allSamples);
  auto record = [&](const VecX& q, double r) {
    if (!std::isfinite(r)) return;
    rec.points.push_back(q);
    rec.rss.push_back(r * r * samples);
  };
  std::vector<InitialFit> bestF, fs;
  double bestR = evaluate(pb.p, bestF);
  VecX bestP = pb.p;
  record(bestP, bestR);
  auto consider = [&](const VecX& q) {
    const double r = evaluate(q, fs);
    record(q, r);
    if (r < bestR) bestR = r, bestP = q, bestF = fs;
  };
  for (int a = 0; a < grid; ++a)
    for (int b = 0; b < (np == 2 ? grid : 1); ++b) {
      VecX q = pb.p;
      const int i0 = dims[0], i1 = dims[np - 1];
      q[i0] = sb.lo[i0] + (sb.hi[i0] - sb.lo[i0]) * (a + 0.5) / grid;
      if (np == 2) q[i1] = sb.lo[i1] + (sb.hi[i1] - sb.lo[i1]) * (b + 0.5) / grid;
      consider(q);
    }
  // then around the best point, halving the spacing each round
  VecX span = (sb.hi - sb.lo) / double(grid);
  for (int round = 0; round < rounds; ++round) {
    span *= 0.5;
    const VecX centre = bestP;
    for (int a = -1; a <= 1; ++a)
      for (int b = (np == 2 ? -1 : 0); b <= (np == 2 ? 1 : 0); ++b) {
        if (a == 0 && b == 0) continue;
        VecX q = centre;
        q[dims[0]] += a * span[dims[0]];
        if (np == 2) q[dims[1]] += b * span[dims[1]];
        consider(pb.pbox.clamp(q));
      }
  }
  pb.p = bestP;
  rec.best = bestP;
  for (size_t i = 0; i < pb.cs.size() && i < bestF.size(); ++i)
    if (bestF[i].ok) pb.cs[i].x = strikeVector(bestF[i]), pb.cs[i].sb = strikeBoxAround(bestF[i], pb.opt.initial);
  pb.setPhysics(pb.p);
  if (pb.opt.progress)
    std::fprintf(stderr, "fit: profile over %d points: rmse %.2f mm (%d simulations)\n", np == 1 ? grid : grid * grid,
                 bestR * 1e3, pb.evals.load());
  return true;
}

}  // namespace carom::fitting
