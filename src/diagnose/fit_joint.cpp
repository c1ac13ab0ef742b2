// Joint refinement of the shared physics and every shot's strike over several shots: a
// Levenberg-Marquardt over all of them at once, solved by eliminating each shot's strike block
// (the Schur complement, as in bundle adjustment: a few shared parameters, many small blocks).
//
// Why. Refining in turns (every strike with the physics held, then the physics with the strikes
// held) stalls wherever a strike number trades with a physics parameter: side spin with cloth
// and rail friction, speed with rolling resistance, follow with cloth friction. A physics step
// with the strikes held is then met by the strikes' old values and undone; a shared parameter
// barely leaves its start (a dataset fit with e, mu, mu_cloth and mu_ball free stayed at its
// start). Here every step moves the physics together with the strike change each shot needs
// for it: per shot the residuals r_i(p, x_i) have the Jacobian blocks A_i = dr_i/dp and
// B_i = dr_i/dx_i, and the damped normal equations
//   [sum A'A + l D   A_i'B_i        ] [dp  ]   [-sum A'r ]
//   [B_i'A_i         B_i'B_i + l D_i] [dx_i] = [-B_i'r_i ]
// are solved for dp through S = sum_i (A'A - A'B (B'B + l D_i)^-1 B'A) + l D, then each dx_i.
// The cost per iteration is (1 + np + ns) simulations per shot for the Jacobian and one per
// shot for each trial step, all on opt.jobs threads in shot order (the same for any count).
//
// Robustness. A shot whose strike sits in a wrong basin (its error several times the others')
// must not steer the shared physics: each shot's mean square enters through a Cauchy loss
// c^2 ln(1 + ms / c^2) with c = FitTuning::jointRobustScale times the median of the shots' RMS
// at the start of the call (the weights are fixed within one call; each call re-estimates c,
// as an M-estimate with a scale from the median). Steps are accepted on that robust objective;
// fitPhysics still judges its paths by the plain RMSE over all data.
//
// Bounds: each coordinate is scaled by its box range and the steps are projected into the box.
// Safeguards (on 40 tracking-like shots every undamped step failed without them): the damping
// has a floor of a share of each block's mean curvature, no number moves more than a share of its
// box in one step, and each shot keeps its old strike under the new physics when that fits it
// better than the linearised strike step (two simulations per shot and trial).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "carom/core/parallel.h"
#include "carom/diagnose/tuning.h"
#include "diagnose/fit_problem.h"

namespace carom::fitting {
namespace {
using MatX = Eigen::MatrixXd;

// one shot's linearisation at the current point, coordinates scaled by their box ranges
struct Block {
  VecX r;   // residuals (2 per sample)
  MatX A;   // d r / d p (scaled), rows x np
  MatX B;   // d r / d x (scaled), rows x ns
  bool ok = false;
};

double meanSquare(const VecX& r) { return r.size() && r.allFinite() ? r.squaredNorm() / double(r.size() / 2) : INFINITY; }

}  // namespace

double jointRefine(FitProblem& pb, int maxIterations) {
  const FitTuning& T = kFitTuning;
  const int np = pb.np, ns = pb.ns;
  const size_t S = pb.cs.size();
  if (np == 0 || S == 0) return INFINITY;
  const VecX prange = pb.pbox.range();
  std::vector<Box> sbox(S);
  std::vector<VecX> x(S);
  for (size_t i = 0; i < S; ++i) sbox[i] = pb.freeBox(pb.cs[i]), x[i] = pb.freeStrike(pb.cs[i], pb.cs[i].x);
  VecX p = pb.p;

  // residuals of shot i at physics q and free strike xi (the shot's own model holds q)
  auto residuals = [&](size_t i, const VecX& q, const VecX& xi, VecX& r) {
    CaseData& d = pb.cs[i];
    for (int k = 0; k < np; ++k) setParam(d.c->model, pb.params[size_t(k)], q[k]);
    pb.caseResiduals(d, pb.fullStrike(d, xi), r);
  };
  // every shot's residuals at (q, xs); their mean squares
  auto evaluate = [&](const VecX& q, const std::vector<VecX>& xs, std::vector<VecX>& rs) {
    rs.assign(S, VecX());
    parallelFor(S, pb.opt.jobs, [&](size_t i) { residuals(i, q, xs[i], rs[i]); });
  };
  std::vector<VecX> rs;
  evaluate(p, x, rs);

  // the robust scale: the median shot RMS at the start
  std::vector<double> rms;
  for (const VecX& r : rs)
    if (std::isfinite(meanSquare(r))) rms.push_back(std::sqrt(meanSquare(r)));
  if (rms.empty()) return INFINITY;
  std::nth_element(rms.begin(), rms.begin() + long(rms.size() / 2), rms.end());
  const double c2 = std::pow(T.jointRobustScale * std::max(rms[rms.size() / 2], 1e-6), 2);
  // robust objective: each shot's samples times c^2 ln(1 + ms / c^2); +inf when any shot fails
  auto objective = [&](const std::vector<VecX>& r) {
    double f = 0.0;
    for (const VecX& ri : r) {
      const double ms = meanSquare(ri);
      if (!std::isfinite(ms)) return double(INFINITY);
      f += double(ri.size() / 2) * c2 * std::log1p(ms / c2);
    }
    return f;
  };
  double f = objective(rs);
  if (!std::isfinite(f)) return f;

  double lambda = T.jointLambda0;
  std::vector<Block> blk(S);
  const double f0 = f;
  int it = 0, rejected = 0;
  for (; it < maxIterations; ++it) {
    // the Jacobian blocks, forward differences stepping inwards at the upper bound
    parallelFor(S, pb.opt.jobs, [&](size_t i) {
      Block& b = blk[i];
      b.r = rs[i];
      b.A.resize(b.r.size(), np);
      b.B.resize(b.r.size(), ns);
      VecX rt;
      for (int k = 0; k < np; ++k) {
        VecX q = p;
        double h = T.jointRelStep * prange[k];
        if (q[k] + h > pb.pbox.hi[k]) h = -h;
        q[k] += h;
        residuals(i, q, x[i], rt);
        b.A.col(k) = (rt - b.r) / (h / prange[k]);
      }
      const VecX srange = sbox[i].range();
      for (int j = 0; j < ns; ++j) {
        VecX xi = x[i];
        double h = T.jointRelStep * srange[j];
        if (xi[j] + h > sbox[i].hi[j]) h = -h;
        xi[j] += h;
        residuals(i, p, xi, rt);
        b.B.col(j) = (rt - b.r) / (h / srange[j]);
      }
      b.ok = b.A.allFinite() && b.B.allFinite();
    });
    // per shot: the Cauchy weight of its mean square (IRLS), the normal-equation blocks
    std::vector<MatX> U(S), W(S);
    std::vector<VecX> gb(S);
    MatX V = MatX::Zero(np, np);
    VecX ga = VecX::Zero(np);
    for (size_t i = 0; i < S; ++i) {
      const Block& b = blk[i];
      if (!b.ok) {
        U[i] = MatX::Identity(ns, ns), W[i] = MatX::Zero(np, ns), gb[i] = VecX::Zero(ns);
        continue;
      }
      const double w = 1.0 / (1.0 + meanSquare(b.r) / c2);
      U[i] = w * b.B.transpose() * b.B;
      W[i] = w * b.A.transpose() * b.B;
      gb[i] = w * b.B.transpose() * b.r;
      V += w * b.A.transpose() * b.A;
      ga += w * b.A.transpose() * b.r;
    }
    bool stepped = false, converged = false;
    for (int tries = 0; tries < T.jointMaxTries; ++tries) {
      // the reduced system for dp, then each shot's dx
      MatX Sm = V;
      VecX g = ga;
      std::vector<Eigen::LDLT<MatX>> Ui(S);
      for (size_t i = 0; i < S; ++i) {
        // Marquardt's damping, with a floor of a share of the block's mean curvature: a strike
        // number the window hardly sees (a flat direction) must not take a step across its box
        MatX Ud = U[i];
        const double floorU = T.jointDampingFloor * std::max(U[i].trace() / ns, 1e-300);
        for (int j = 0; j < ns; ++j) Ud(j, j) += lambda * std::max(U[i](j, j), floorU);
        Ui[i].compute(Ud);
        Sm -= W[i] * Ui[i].solve(W[i].transpose());
        g -= W[i] * Ui[i].solve(gb[i]);
      }
      const double floorV = T.jointDampingFloor * std::max(V.trace() / np, 1e-300);
      for (int k = 0; k < np; ++k) Sm(k, k) += lambda * std::max(V(k, k), floorV);
      VecX dp = Sm.ldlt().solve(-g);
      if (!dp.allFinite()) {
        lambda *= 4.0;
        continue;
      }
      if (dp.cwiseAbs().maxCoeff() > T.jointMaxStep) dp *= T.jointMaxStep / dp.cwiseAbs().maxCoeff();
      const VecX pn = pb.pbox.clamp(p + dp.cwiseProduct(prange));
      std::vector<VecX> xn(S);
      for (size_t i = 0; i < S; ++i) {
        VecX dx = Ui[i].solve(-(gb[i] + W[i].transpose() * dp));
        if (!dx.allFinite()) dx = VecX::Zero(ns);
        // at most jointMaxStep of the box in any strike number (a trust region)
        const double big = dx.cwiseAbs().maxCoeff();
        if (big > T.jointMaxStep) dx *= T.jointMaxStep / big;
        xn[i] = sbox[i].clamp(x[i] + dx.cwiseProduct(sbox[i].range()));
      }
      // each shot takes its strike step or keeps its strike under the new physics, whichever
      // fits it better: a shot whose linearisation fails (an event appearing) does not spoil the
      // step of the others
      std::vector<VecX> rn(S), rk(S);
      parallelFor(S, pb.opt.jobs, [&](size_t i) {
        residuals(i, pn, xn[i], rn[i]);
        residuals(i, pn, x[i], rk[i]);
        if (meanSquare(rk[i]) < meanSquare(rn[i])) rn[i] = rk[i], xn[i] = x[i];
      });
      const double fn = objective(rn);
      if (fn < f) {
        const double gain = (f - fn) / std::max(f, 1e-300);
        double stepSize = ((pn - p).cwiseAbs().cwiseQuotient(prange)).maxCoeff();
        p = pn, x = std::move(xn), rs = std::move(rn), f = fn;
        lambda = std::max(lambda / 3.0, 1e-12);
        stepped = true;
        converged = gain < T.jointFTol || stepSize < T.jointXTol;
        break;
      }
      lambda *= 4.0;
      ++rejected;
    }
    if (!stepped || converged) break;
  }
  if (pb.opt.progress)
    std::fprintf(stderr, "fit: joint refinement: %d iteration(s), %d rejected step(s), robust objective %.4g -> %.4g m^2\n",
                 it + 1, rejected, f0, f);
  // the problem takes the point reached
  pb.p = p;
  for (size_t i = 0; i < S; ++i) pb.cs[i].x = pb.fullStrike(pb.cs[i], x[i]);
  pb.setPhysics(p);
  return f;
}

}  // namespace carom::fitting
