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

// The joint problem over every shot: the point (physics p, each shot's free strike numbers x),
// the residuals there and the robust objective.
struct Joint {
  FitProblem& pb;
  const FitTuning& T = kFitTuning;
  int np = pb.np, ns = pb.ns;
  size_t S = pb.cs.size();
  VecX prange;              // physics box ranges
  std::vector<Box> sbox;    // each shot's box of free strike numbers
  std::vector<VecX> x;      // each shot's free strike numbers
  VecX p;                   // physics
  std::vector<VecX> rs;     // each shot's residuals at (p, x)
  double c2 = 0.0;          // the Cauchy scale, squared, m^2

  explicit Joint(FitProblem& problem) : pb(problem), prange(problem.pbox.range()), sbox(S), x(S), p(problem.p) {
    for (size_t i = 0; i < S; ++i) sbox[i] = pb.freeBox(pb.cs[i]), x[i] = pb.freeStrike(pb.cs[i], pb.cs[i].x);
  }

  // residuals of shot i at physics q and free strike xi (the shot's own model holds q)
  void residuals(size_t i, const VecX& q, const VecX& xi, VecX& r) {
    CaseData& d = pb.cs[i];
    for (int k = 0; k < np; ++k) setParam(d.c->model, pb.params[size_t(k)], q[k]);
    pb.caseResiduals(d, pb.fullStrike(d, xi), r);
  }
  // every shot's residuals at (q, xs)
  void evaluate(const VecX& q, const std::vector<VecX>& xs, std::vector<VecX>& out) {
    out.assign(S, VecX());
    parallelFor(S, pb.opt.jobs, [&](size_t i) { residuals(i, q, xs[i], out[i]); });
  }
  // the robust scale: jointRobustScale times the median shot RMS at the start; false when no
  // shot has a finite one
  bool robustScale() {
    std::vector<double> ms;
    for (const VecX& r : rs) ms.push_back(meanSquare(r));
    c2 = robustScale2(ms);
    return std::isfinite(c2);
  }
  // robust objective: each shot's samples times c^2 ln(1 + ms / c^2); +inf when any shot fails
  double objective(const std::vector<VecX>& r) const {
    double f = 0.0;
    for (const VecX& ri : r) {
      const double ms = meanSquare(ri);
      if (!std::isfinite(ms)) return double(INFINITY);
      f += double(ri.size() / 2) * c2 * std::log1p(ms / c2);
    }
    return f;
  }

  // The Jacobian blocks of every shot at the current point: forward differences stepping
  // inwards at the upper bound, each coordinate scaled by its box range.
  void linearise(std::vector<Block>& blk) {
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
  }
};

// The normal equations of one linearisation: per shot the Cauchy weight of its mean square (IRLS)
// times its blocks U = B'B, W = A'B, gb = B'r; over all shots V = sum A'A and ga = sum A'r.
struct Normal {
  std::vector<MatX> U, W;
  std::vector<VecX> gb;
  MatX V;
  VecX ga;

  Normal(const Joint& J, const std::vector<Block>& blk)
      : U(J.S), W(J.S), gb(J.S), V(MatX::Zero(J.np, J.np)), ga(VecX::Zero(J.np)) {
    const int np = J.np, ns = J.ns;
    for (size_t i = 0; i < J.S; ++i) {
      const Block& b = blk[i];
      if (!b.ok) {
        U[i] = MatX::Identity(ns, ns), W[i] = MatX::Zero(np, ns), gb[i] = VecX::Zero(ns);
        continue;
      }
      const double w = robustWeight(meanSquare(b.r), J.c2);
      U[i] = w * b.B.transpose() * b.B;
      W[i] = w * b.A.transpose() * b.B;
      gb[i] = w * b.B.transpose() * b.r;
      V += w * b.A.transpose() * b.A;
      ga += w * b.A.transpose() * b.r;
    }
  }
};

// A trial step at damping `lambda`: the reduced system for dp, then each shot's dx, both limited
// to jointMaxStep of their boxes; each shot then takes its strike step or keeps its strike under
// the new physics, whichever fits it better (a shot whose linearisation fails, an event
// appearing, does not spoil the step of the others). False when the step is not finite (pn, xn,
// rn are then unset).
bool trialStep(Joint& J, const Normal& ne, double lambda, VecX& pn, std::vector<VecX>& xn, std::vector<VecX>& rn) {
  const FitTuning& T = J.T;
  const int np = J.np, ns = J.ns;
  const size_t S = J.S;
  MatX Sm = ne.V;
  VecX g = ne.ga;
  std::vector<Eigen::LDLT<MatX>> Ui(S);
  for (size_t i = 0; i < S; ++i) {
    // Marquardt's damping, with a floor of a share of the block's mean curvature: a strike
    // number the window hardly sees (a flat direction) must not take a step across its box
    MatX Ud = ne.U[i];
    const double floorU = T.jointDampingFloor * std::max(ne.U[i].trace() / ns, 1e-300);
    for (int j = 0; j < ns; ++j) Ud(j, j) += lambda * std::max(ne.U[i](j, j), floorU);
    Ui[i].compute(Ud);
    Sm -= ne.W[i] * Ui[i].solve(ne.W[i].transpose());
    g -= ne.W[i] * Ui[i].solve(ne.gb[i]);
  }
  const double floorV = T.jointDampingFloor * std::max(ne.V.trace() / np, 1e-300);
  for (int k = 0; k < np; ++k) Sm(k, k) += lambda * std::max(ne.V(k, k), floorV);
  VecX dp = Sm.ldlt().solve(-g);
  if (!dp.allFinite()) return false;
  if (dp.cwiseAbs().maxCoeff() > T.jointMaxStep) dp *= T.jointMaxStep / dp.cwiseAbs().maxCoeff();
  pn = J.pb.pbox.clamp(J.p + dp.cwiseProduct(J.prange));
  xn.assign(S, VecX());
  for (size_t i = 0; i < S; ++i) {
    VecX dx = Ui[i].solve(-(ne.gb[i] + ne.W[i].transpose() * dp));
    if (!dx.allFinite()) dx = VecX::Zero(ns);
    // at most jointMaxStep of the box in any strike number (a trust region)
    const double big = dx.cwiseAbs().maxCoeff();
    if (big > T.jointMaxStep) dx *= T.jointMaxStep / big;
    xn[i] = J.sbox[i].clamp(J.x[i] + dx.cwiseProduct(J.sbox[i].range()));
  }
  rn.assign(S, VecX());
  std::vector<VecX> rk(S);
  parallelFor(S, J.pb.opt.jobs, [&](size_t i) {
    J.residuals(i, pn, xn[i], rn[i]);
    J.residuals(i, pn, J.x[i], rk[i]);
    if (meanSquare(rk[i]) < meanSquare(rn[i])) rn[i] = rk[i], xn[i] = J.x[i];
  });
  return true;
}

}  // namespace

double robustScale2(const std::vector<double>& meanSquares) {
  std::vector<double> rms;
  for (double ms : meanSquares)
    if (std::isfinite(ms)) rms.push_back(std::sqrt(ms));
  if (rms.empty()) return NAN;
  std::nth_element(rms.begin(), rms.begin() + long(rms.size() / 2), rms.end());
  return std::pow(kFitTuning.jointRobustScale * std::max(rms[rms.size() / 2], kFitTuning.jointMinRms), 2);
}

double jointRefine(FitProblem& pb, int maxIterations) {
  const FitTuning& T = kFitTuning;
  if (pb.np == 0 || pb.cs.empty()) return INFINITY;
  Joint J(pb);
  J.evaluate(J.p, J.x, J.rs);
  if (!J.robustScale()) return INFINITY;
  double f = J.objective(J.rs);
  if (!std::isfinite(f)) return f;

  // Levenberg-Marquardt on the robust objective: the damping divided by jointLambdaDown after a
  // success, multiplied by jointLambdaUp after a failure, at most jointMaxTries failures per iteration
  double lambda = T.jointLambda0;
  std::vector<Block> blk(J.S);
  const double f0 = f;
  int it = 0, rejected = 0;
  for (; it < maxIterations; ++it) {
    J.linearise(blk);
    const Normal ne(J, blk);
    bool stepped = false, converged = false;
    for (int tries = 0; tries < T.jointMaxTries; ++tries) {
      VecX pn;
      std::vector<VecX> xn, rn;
      if (!trialStep(J, ne, lambda, pn, xn, rn)) {
        lambda *= T.jointLambdaUp;
        continue;
      }
      const double fn = J.objective(rn);
      if (fn < f) {
        const double gain = (f - fn) / std::max(f, 1e-300);
        double stepSize = ((pn - J.p).cwiseAbs().cwiseQuotient(J.prange)).maxCoeff();
        J.p = pn, J.x = std::move(xn), J.rs = std::move(rn), f = fn;
        lambda = std::max(lambda / T.jointLambdaDown, T.jointLambdaMin);
        stepped = true;
        converged = gain < T.jointFTol || stepSize < T.jointXTol;
        break;
      }
      lambda *= T.jointLambdaUp;
      ++rejected;
    }
    if (!stepped || converged) break;
  }
  if (pb.opt.progress)
    std::fprintf(stderr, "fit: joint refinement: %d iteration(s), %d rejected step(s), robust objective %.4g -> %.4g m^2\n",
                 it + 1, rejected, f0, f);
  // the problem takes the point reached
  pb.p = J.p;
  for (size_t i = 0; i < J.S; ++i) pb.cs[i].x = pb.fullStrike(pb.cs[i], J.x[i]);
  pb.setPhysics(J.p);
  return f;
}

}  // namespace carom::fitting
