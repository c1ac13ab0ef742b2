// The end of fitPhysics: final residuals per shot and ball, and the uncertainty of the physics.
//
// Standard errors come from the Gauss-Newton covariance s^2 (J^T J)^-1 of the whole problem
// (physics and every strike, forward differences), s^2 = RSS / (N - p). That assumes
// independent residuals. Where the model is wrong the residuals are smooth curves: consecutive
// residuals of a ball are strongly correlated and the data hold far fewer independent numbers
// than N. With rho the pooled lag-1 autocorrelation of consecutive residuals of each ball, an
// AR(1) model of the residuals has N (1 - rho) / (1 + rho) independent ones, so the covariance
// is scaled by (1 + rho) / (1 - rho). On data the model explains rho is near 0 and nothing
// changes. A parameter on a bound or that did not move from its start gets a flag instead of a
// meaningful standard error.
//
// The profile gives a second estimate, from the curvature of its RSS (each point with every
// strike refitted) rather than from the local Jacobian. Near the best grid point the profile's
// RSS is fitted by least squares with a parabola (one parameter) or a quadratic surface (two),
// RSS ~ c + g.u + u^T A u in units u of the first grid's spacing, and the same scaled
// chi-square as above, chi2 = RSS / (s^2 (1 + rho) / (1 - rho)), rises by 1 over the covariance
// s^2 (1 + rho) / (1 - rho) A^-1 (the per-axis profile minimised over the other parameter); for
// a value on a grid point the offset of the quadratic's minimum from it is added in quadrature. On
// the residuals of long chaotic shots, which are not smooth on the scale of a Levenberg-
// Marquardt step, every refinement step from the profile's best point is rejected and the
// Jacobian there is one of a tiny smooth patch: its standard errors are meaninglessly small.
// Such a parameter ends exactly on a grid point and is flagged OnGrid, with the profile's error.
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "carom/core/parallel.h"
#include "carom/diagnose/noise.h"
#include "carom/diagnose/tuning.h"
#include "carom/physics/evolve.h"
#include "diagnose/fit_problem.h"

namespace carom::fitting {
namespace {

// pooled lag-1 autocorrelation of consecutive residuals of one ball (x with x, y with y)
double residualRho(const std::vector<CaseData>& cs, const VecX& rAll) {
  double num = 0.0, den = 0.0;
  Eigen::Index at = 0;
  for (const CaseData& d : cs) {
    for (size_t b = 0; b + 1 < d.samples.begin.size(); ++b) {
      const size_t b0 = d.samples.begin[b], b1 = d.samples.begin[b + 1];
      for (size_t k = b0; k < b1; ++k) {
        const Eigen::Index i = at + Eigen::Index(2 * k);
        den += rAll[i] * rAll[i] + rAll[i + 1] * rAll[i + 1];
        if (k + 1 < b1) num += rAll[i] * rAll[i + 2] + rAll[i + 1] * rAll[i + 3];
      }
    }
    at += Eigen::Index(2 * d.samples.t.size());
  }
  if (!(den > 0.0)) return 0.0;
  return std::clamp(num / den, 0.0, kFitTuning.maxRho);
}

// a profiled parameter at `value` equals (within `tol`) a point the profile evaluated, and the
// refinement from the profile's best point moved it by no more than that
bool onProfileGrid(const ProfileRecord& rec, int k, double value, double tol) {
  if (std::find(rec.dims.begin(), rec.dims.end(), k) == rec.dims.end()) return false;
  if (rec.refined.size() == rec.best.size() && rec.best.size() > k && std::abs(rec.refined[k] - rec.best[k]) > tol)
    return false;
  for (const VecX& q : rec.points)
    if (std::abs(q[k] - value) <= tol) return true;
  return false;
}

// how close to a profile point a value must be, and how little the refinement may have moved it,
// to be "on the grid": a quarter of the profile's finest spacing (a tiny accepted step of the
// refinement leaves a value as good as the grid and no better), at least onGridShare of the range
double onGridTolerance(const FitProblem& pb, int k, double range) {
  const ProfileRecord& rec = pb.profiled;
  double tol = kFitTuning.onGridShare * range;
  for (size_t d = 0; d < rec.dims.size(); ++d)
    if (rec.dims[d] == k && rec.step.size() > Eigen::Index(d)) {
      const int rounds = pb.motion ? kFitTuning.profileRoundsMotion : kFitTuning.profileRounds;
      tol = std::max(tol, kFitTuning.onGridFinestShare * rec.step[Eigen::Index(d)] / std::pow(2.0, rounds));
    }
  return tol;
}

// what the profile's quadratic says for the chi-square scale `s2` (m^2 per unit chi-square), per
// physics parameter (np, NaN where there is none): the standard error from its curvature and
// where its minimum lies; the correlation of the profiled pair (NaN with fewer than two)
struct ProfileErrors {
  VecX se, minimum;
  double corr = NAN;
};

ProfileErrors profileErrors(const ProfileRecord& rec, int np, double s2) {
  const FitTuning& T = kFitTuning;
  ProfileErrors out{VecX::Constant(np, NAN), VecX::Constant(np, NAN), NAN};
  const int d = int(rec.dims.size());
  if (d < 1 || d > 2 || rec.points.empty() || !(s2 > 0.0)) return out;
  // monomials of the quadratic in grid units about the best point: 1, u, (v), u^2, (u v, v^2)
  const int nc = d == 1 ? 3 : 6;
  auto row = [&](const VecX& q) {
    VecX u(d), m(nc);
    for (int k = 0; k < d; ++k) u[k] = (q[rec.dims[size_t(k)]] - rec.best[rec.dims[size_t(k)]]) / rec.step[k];
    if (d == 1) m << 1.0, u[0], u[0] * u[0];
    else m << 1.0, u[0], u[1], u[0] * u[0], u[0] * u[1], u[1] * u[1];
    return std::pair<VecX, VecX>{u, m};
  };
  for (double w = T.profileWindow; w <= T.profileMaxWindow; w *= 2.0) {
    // the points within w grid steps of the best one (every axis)
    std::vector<VecX> rows;
    std::vector<double> ys;
    for (size_t i = 0; i < rec.points.size(); ++i) {
      const auto [u, m] = row(rec.points[i]);
      if (u.cwiseAbs().maxCoeff() <= w * (1.0 + 1e-9)) rows.push_back(m), ys.push_back(rec.rss[i]);
    }
    if (int(rows.size()) <= nc) continue;
    Eigen::MatrixXd M(Eigen::Index(rows.size()), nc);
    VecX y(Eigen::Index(rows.size()));
    for (size_t i = 0; i < rows.size(); ++i) M.row(Eigen::Index(i)) = rows[i].transpose(), y[Eigen::Index(i)] = ys[i];
    const VecX c = M.colPivHouseholderQr().solve(y);
    Eigen::MatrixXd A(d, d);
    if (d == 1) A << c[2];
    else A << c[3], 0.5 * c[4], 0.5 * c[4], c[5];
    // a minimum only where the quadratic form is positive definite
    const Eigen::LLT<Eigen::MatrixXd> llt(A);
    if (llt.info() != Eigen::Success || !c.allFinite()) continue;
    const Eigen::MatrixXd cov = llt.solve(Eigen::MatrixXd::Identity(d, d)) * s2;
    // the quadratic's minimum u* = -A^-1 g / 2, kept within the window
    const VecX g = d == 1 ? VecX(c.segment(1, 1)) : VecX(c.segment(1, 2));
    const VecX vertex = (-0.5 * llt.solve(g)).cwiseMax(-w).cwiseMin(w);
    for (int k = 0; k < d; ++k) {
      const int i = rec.dims[size_t(k)];
      out.se[i] = std::sqrt(cov(k, k)) * rec.step[k];
      out.minimum[i] = rec.best[i] + vertex[k] * rec.step[k];
    }
    if (d == 2) out.corr = cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1));
    return out;
  }
  return out;
}

// The per-shot results: every shot's residuals (into rAll, in shot order) and noise floor on
// the worker threads, then each shot's RMSE, per-ball RMSE and strike; the fit's RSS, RMSE, noise
// floor and residual correlation over all of them.
void caseResults(FitProblem& pb, FitResult& res, VecX& rAll) {
  const FitTuning& T = kFitTuning;
  const size_t N = pb.residualCount();
  rAll = VecX::Zero(Eigen::Index(N));
  double floorSs = 0.0, floorN = 0.0;
  {
    // every shot's residuals and noise floor on the worker threads, then assembled in order
    const size_t nc = pb.cs.size();
    std::vector<VecX> rcs(nc);
    std::vector<double> floors(nc, 0.0);
    parallelFor(nc, pb.opt.jobs, [&](size_t i) {
      pb.caseResiduals(pb.cs[i], pb.cs[i].x, rcs[i]);
      floors[i] = estimateNoise(pb.cs[i].c->measured).rms;
    });
    Eigen::Index at = 0;
    for (size_t i = 0; i < nc; ++i) {
      CaseData& d = pb.cs[i];
      const VecX& rc = rcs[i];
      rAll.segment(at, rc.size()) = rc;
      at += rc.size();
      CaseFit cf;
      cf.name = d.c->name;
      InitialFit f = initialOf(d);
      cf.samples = int(d.samples.t.size());
      cf.rmse = cf.samples ? std::sqrt(rc.squaredNorm() / cf.samples) : 0.0;
      f.rmse = cf.rmse;
      for (size_t b = 0; b + 1 < d.samples.begin.size(); ++b) {
        const size_t b0 = d.samples.begin[b], b1 = d.samples.begin[b + 1];
        if (b1 <= b0) continue;
        double ss = 0.0;
        for (size_t k = b0; k < b1; ++k) ss += rc.segment(Eigen::Index(2 * k), 2).squaredNorm();
        cf.ballRmse.push_back({d.c->before.ids[b], std::sqrt(ss / double(b1 - b0))});
      }
      cf.initial = f;
      res.cases.push_back(cf);
      const double floor = floors[i];
      floorSs += floor * floor * cf.samples, floorN += cf.samples;
    }
  }
  res.rss = rAll.squaredNorm();
  res.rmse = std::sqrt(res.rss / double(N / 2));
  res.noiseFloor = floorN > 0.0 ? std::sqrt(floorSs / floorN) : 0.0;
  res.modelError = res.rmse > T.modelErrorFloors * res.noiseFloor;
  res.rho = residualRho(pb.cs, rAll);
  res.seScale = std::sqrt((1.0 + res.rho) / (1.0 - res.rho));
}

// Each parameter's flag before the errors: unmoved from its start, at a bound, on a grid point of
// the profile, else free.
void statusFlags(const FitProblem& pb, FitResult& res) {
  const FitTuning& T = kFitTuning;
  const int np = pb.np;
  res.value = pb.p;
  res.stdErr = VecX::Constant(np, NAN);
  res.stdErrJacobian = VecX::Constant(np, NAN);
  res.stdErrProfile = VecX::Constant(np, NAN);
  res.corr = Eigen::MatrixXd::Identity(np, np);
  res.status.assign(size_t(np), ParamStatus::Free);
  for (int k = 0; k < np; ++k) {
    const double range = pb.pbox.hi[k] - pb.pbox.lo[k];
    if (std::abs(pb.p[k] - res.start[k]) <= T.unmovedShare * range) res.status[size_t(k)] = ParamStatus::Unmoved;
    else if (pb.p[k] - pb.pbox.lo[k] <= T.boundShare * range || pb.pbox.hi[k] - pb.p[k] <= T.boundShare * range)
      res.status[size_t(k)] = ParamStatus::AtBound;
    else if (onProfileGrid(pb.profiled, k, pb.p[k], T.onGridShare * range)) res.status[size_t(k)] = ParamStatus::OnGrid;
  }
}

// The Gauss-Newton step from the fitted physics to the minimum of the joint refinement's own
// objective (fit_joint.cpp: each shot's mean square through a Cauchy loss of scale
// jointRobustScale times the median shot RMS), every strike eliminated: -(sum_c w_c S_c)^+
// sum_c w_c g_c, with S_c = Jp_c^T Jp_c minus the strike's reduction and g_c the shot's score.
// Zero at a located minimum; its size says how far the refinement stopped from it.
VecX remainingStep(const FitProblem& pb, const VecX& rAll, const std::vector<Eigen::Index>& at,
                   const std::vector<Eigen::MatrixXd>& normal, const std::vector<Eigen::MatrixXd>& reduction,
                   const std::vector<VecX>& score) {
  const int np = pb.np;
  const size_t nc = pb.cs.size();
  std::vector<double> ms(nc);
  for (size_t c = 0; c < nc; ++c) {
    const Eigen::Index len = at[c + 1] - at[c];
    ms[c] = len > 0 ? rAll.segment(at[c], len).squaredNorm() / double(len / 2) : INFINITY;
  }
  const double c2 = robustScale2(ms);
  Eigen::MatrixXd Sw = Eigen::MatrixXd::Zero(np, np);
  VecX gw = VecX::Zero(np);
  for (size_t c = 0; c < nc; ++c) {
    const double w = std::isfinite(ms[c]) && std::isfinite(c2) ? robustWeight(ms[c], c2) : 0.0;
    Sw += w * (normal[c] - reduction[c]);
    gw += w * score[c];
  }
  const VecX step = -(Sw.completeOrthogonalDecomposition().pseudoInverse() * gw);
  return step.allFinite() ? step : VecX::Constant(np, NAN);
}

// The Gauss-Newton errors (stdErrJacobian, corr) and, over enough shots, the shot-resampling ones
// (stdErrShots), from the Jacobian at the fit. Returns the variance scale of the residuals (their
// mean square per degree of freedom times the correlation's inflation), which the profile's
// errors share.
double jacobianErrors(FitProblem& pb, FitResult& res, const VecX& rAll) {
  const FitTuning& T = kFitTuning;
  const int np = pb.np;
  const size_t N = pb.residualCount();
  // Jacobian of all residuals by physics (Jp, N x np) and by every shot's strike (a block
  // diagonal of N_c x 5 blocks Js_c). The physics block of (J^T J)^-1 is the inverse of the Schur
  // complement  S = Jp^T Jp - sum_c (Jp_c^T Js_c) (Js_c^T Js_c)^+ (Js_c^T Jp_c),  so the strike
  // blocks are eliminated shot by shot and the full N x (np + 5 n) matrix is never formed.
  const int nc = int(pb.cs.size());
  const int nAll = np + StrikeVector::kDims * nc;
  Eigen::MatrixXd Jp(Eigen::Index(N), np);
  VecX rt;
  for (int k = 0; k < np; ++k) {
    const double h = T.physicsStep * (pb.pbox.hi[k] - pb.pbox.lo[k]);
    const double step = (pb.p[k] + h > pb.pbox.hi[k]) ? -h : h;
    VecX q = pb.p;
    q[k] += step;
    pb.physicsResiduals(q, rt);
    Jp.col(k) = (rt - rAll) / step;
  }
  pb.setPhysics(pb.p);
  std::vector<Eigen::Index> at(size_t(nc) + 1, 0);
  for (int c = 0; c < nc; ++c) at[size_t(c) + 1] = at[size_t(c)] + Eigen::Index(2 * pb.cs[size_t(c)].samples.t.size());
  std::vector<Eigen::MatrixXd> reduction(static_cast<size_t>(nc),
                                         Eigen::MatrixXd());  // (Jp_c^T Js_c) (Js_c^T Js_c)^+ (Js_c^T Jp_c)
  // each shot's score in the physics with its strike eliminated: g_c = Jr_c^T r_c with the
  // reduced Jacobian Jr_c = Jp_c - Js_c (Js_c^T Js_c)^+ (Js_c^T Jp_c) (the shot-resampling error)
  std::vector<VecX> score(static_cast<size_t>(nc), VecX::Zero(np));
  std::vector<Eigen::MatrixXd> normal(static_cast<size_t>(nc));  // Jp_c^T Jp_c
  parallelFor(size_t(nc), pb.opt.jobs, [&](size_t c) {
    CaseData& d = pb.cs[c];
    const Eigen::Index len = Eigen::Index(2 * d.samples.t.size());
    Eigen::MatrixXd Js = Eigen::MatrixXd::Zero(len, StrikeVector::kDims);
    VecX rs;
    for (int j = d.held ? int(StrikeVector::kClock) : 0; j < StrikeVector::kDims; ++j) {
      const double h = T.strikeStep * (d.sb.box.hi[j] - d.sb.box.lo[j]);
      StrikeVector xs = d.x;
      const double step = (xs[j] + h > d.sb.box.hi[j]) ? -h : h;
      xs[j] += step;
      pb.caseResiduals(d, xs, rs);
      Js.col(j) = (rs - rAll.segment(at[c], len)) / step;
    }
    const Eigen::MatrixXd B = Jp.middleRows(at[c], len).transpose() * Js;
    const Eigen::MatrixXd C = Js.transpose() * Js;
    const Eigen::MatrixXd Cp = C.completeOrthogonalDecomposition().pseudoInverse();
    reduction[c] = B * Cp * B.transpose();
    normal[c] = Jp.middleRows(at[c], len).transpose() * Jp.middleRows(at[c], len);
    const Eigen::MatrixXd Jr = Jp.middleRows(at[c], len) - Js * (Cp * B.transpose());
    score[c] = Jr.transpose() * rAll.segment(at[c], len);
  });
  Eigen::MatrixXd S = Jp.transpose() * Jp;
  for (const Eigen::MatrixXd& m : reduction) S -= m;
  const double s2 = res.rss / std::max(1.0, double(N) - double(nAll));
  const Eigen::MatrixXd cov = S.completeOrthogonalDecomposition().pseudoInverse() * (s2 * res.seScale * res.seScale);
  for (int k = 0; k < np; ++k) res.stdErrJacobian[k] = std::sqrt(std::max(0.0, cov(k, k)));
  // the shot-resampling (cluster) covariance: S^-1 (sum_c g_c g_c^T) S^-1 n / (n - 1), the
  // linearised delete-one-shot jackknife. It takes the scatter of the physics from shot to
  // shot as it is (model error, correlated tracking error, a shot that disagrees), where the
  // Gauss-Newton error assumes the residuals are the model's noise.
  res.stdErrShots = VecX::Constant(np, NAN);
  res.stdErrResolution = VecX::Constant(np, NAN);
  res.shotsDof = nc - 1;
  res.remainingStep = remainingStep(pb, rAll, at, normal, reduction, score);
  if (nc >= T.minShotsForShotErrors) {
    const Eigen::MatrixXd Si = S.completeOrthogonalDecomposition().pseudoInverse();
    Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(np, np);
    for (const VecX& g : score) meat += g * g.transpose();
    const Eigen::MatrixXd covShots = Si * meat * Si * (double(nc) / double(nc - 1));
    for (int k = 0; k < np; ++k) res.stdErrShots[k] = std::sqrt(std::max(0.0, covShots(k, k)));
  }
  for (int a = 0; a < np; ++a)
    for (int b = 0; b < np; ++b) {
      const double den = std::sqrt(cov(a, a) * cov(b, b));
      res.corr(a, b) = den > 0.0 ? cov(a, b) / den : (a == b ? 1.0 : 0.0);
    }
  return s2 * res.seScale * res.seScale;
}

// The error reported for each parameter (FitResult::stdErr) from the Jacobian's, the profile's
// and the shot-resampling ones; `scale` is jacobianErrors' variance scale.
void chooseErrors(const FitProblem& pb, FitResult& res, double scale) {
  const FitTuning& T = kFitTuning;
  const int np = pb.np;
  const int nc = int(pb.cs.size());
  // the profile's errors on the same chi-square scale; the one to report (FitResult::stdErr): the
  // profile's for a value on its grid and for a free one whose profile is clearly wider (a value
  // on a bound or unmoved keeps its flag and the Jacobian's number)
  // An on-grid value is the grid point, not the quadratic's minimum: their offset is added in
  // quadrature (on precise data the grid, not the noise, limits what the value says).
  const ProfileErrors pe = profileErrors(pb.profiled, np, scale);
  res.stdErrProfile = pe.se;
  res.stdErr = res.stdErrJacobian;
  std::vector<bool> fromProfile(size_t(np), false);
  for (int k = 0; k < np; ++k) {
    const double sp = pe.se[k], sj = res.stdErrJacobian[k];
    // a tiny accepted step of the refinement does not take a value off the grid: within a quarter
    // of the profile's finest spacing of a grid point, and the profile clearly wider than the
    // local Jacobian (the landscape the profile walked is not the smooth patch the Jacobian saw),
    // the value is as good as the grid and no better. On a smooth problem the two agree and the
    // refined value keeps its Jacobian error.
    if (res.status[size_t(k)] == ParamStatus::Free && std::isfinite(sp) && sp > T.profileSeFactor * sj &&
        onProfileGrid(pb.profiled, k, pb.p[k], onGridTolerance(pb, k, pb.pbox.hi[k] - pb.pbox.lo[k])))
      res.status[size_t(k)] = ParamStatus::OnGrid;
    if (res.status[size_t(k)] == ParamStatus::OnGrid) {
      const double off = pb.p[k] - pe.minimum[k];
      res.stdErrProfile[k] = std::sqrt(sp * sp + off * off);
      fromProfile[size_t(k)] = true;
    } else {
      fromProfile[size_t(k)] =
          res.status[size_t(k)] == ParamStatus::Free && std::isfinite(sp) && !(sp <= T.profileSeFactor * sj);
    }
    if (fromProfile[size_t(k)]) res.stdErr[k] = res.stdErrProfile[k];
    // over enough shots the error reported is the shot-resampling one, never below the others
    if (std::isfinite(res.stdErrShots[k])) res.stdErr[k] = std::max(res.stdErr[k], res.stdErrShots[k]);
    // several shots: the joint refinement locates the physics no better than the scale its
    // Jacobian is measured on (its finite-difference step): long chaotic shots stop it there,
    // every smaller step rejected, a few such steps from the minimum (on 20 synthetic shots the
    // fitted values sat 1e-6 to 2e-5 from the truth while the Gauss-Newton errors said 1e-6)
    // (the step that remains to the minimum, where the quadratic model puts it further)
    if (nc > 1 && res.status[size_t(k)] != ParamStatus::OnGrid) {
      res.stdErrResolution[k] = T.jointRelStep * (pb.pbox.hi[k] - pb.pbox.lo[k]);
      if (k < res.remainingStep.size() && std::isfinite(res.remainingStep[k]))
        res.stdErrResolution[k] = std::max(res.stdErrResolution[k], std::abs(res.remainingStep[k]));
      res.stdErr[k] = std::hypot(res.stdErr[k], res.stdErrResolution[k]);
    }
  }
  // the profiled pair's correlation is the profile's when both errors are
  if (pb.profiled.dims.size() == 2 && std::isfinite(pe.corr)) {
    const int a = pb.profiled.dims[0], b = pb.profiled.dims[1];
    if (fromProfile[size_t(a)] && fromProfile[size_t(b)]) res.corr(a, b) = res.corr(b, a) = pe.corr;
  }
}
}  // namespace

void finish(FitProblem& pb, FitResult& res) {
  pb.setWindow(1.0);
  const size_t N = pb.residualCount();
  res.residuals = int(N);
  res.dof = pb.np + pb.ns * int(pb.cs.size());
  VecX rAll;
  caseResults(pb, res, rAll);
  statusFlags(pb, res);
  if (pb.np == 0) return;
  const double scale = jacobianErrors(pb, res, rAll);
  chooseErrors(pb, res, scale);
}

}  // namespace carom::fitting
