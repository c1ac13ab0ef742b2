#include "diagnose/local_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace carom {

LocalFit fitLocal(const std::vector<TrackSample>& s, double tRef, double sigma, const Vec2& aPrior,
                  double aSigma) {
  LocalFit f;
  f.n = int(s.size());
  if (s.size() < 2) return f;
  // normal equations of the columns (1, tau, tau^2/2), shared by both axes
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> b = Eigen::Matrix<double, 3, 2>::Zero();
  for (const TrackSample& x : s) {
    const double tau = x.t - tRef;
    const Eigen::Vector3d c(1.0, tau, 0.5 * tau * tau);
    N += c * c.transpose();
    b += c * x.p.transpose();
  }
  // the prior on a, in units of the noise: sigma^2 / aSigma^2 added to the a-a entry
  const double s2 = std::max(sigma, 1e-5) * std::max(sigma, 1e-5);
  if (std::isfinite(aSigma)) {
    const double w = aSigma > 0.0 ? s2 / (aSigma * aSigma) : 1e12;
    N(2, 2) += w;
    b.row(2) += w * aPrior.transpose();
  }
  if (s.size() < 3 && !std::isfinite(aSigma)) return f;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
  if (ldlt.info() != Eigen::Success || !(std::abs(N.determinant()) > 1e-30)) return f;
  const Eigen::Matrix<double, 3, 2> c = ldlt.solve(b);
  f.p = c.row(0).transpose();
  f.v = c.row(1).transpose();
  f.a = c.row(2).transpose();
  const Eigen::Matrix3d cov = s2 * ldlt.solve(Eigen::Matrix3d::Identity());
  f.sigmaP = std::sqrt(std::max(cov(0, 0), 0.0));
  f.sigmaV = std::sqrt(std::max(cov(1, 1), 0.0));
  f.sigmaA = std::sqrt(std::max(cov(2, 2), 0.0));
  double ss = 0.0;
  for (const TrackSample& x : s) {
    const double tau = x.t - tRef;
    ss += (x.p - (f.p + f.v * tau + 0.5 * f.a * tau * tau)).squaredNorm();
  }
  f.rms = std::sqrt(ss / (2.0 * double(s.size())));
  f.ok = std::isfinite(f.v.x()) && std::isfinite(f.v.y());
  return f;
}

LocalFit fitLocal(const Track& tr, double t0, double t1, double tRef, double sigma, const Vec2& aPrior,
                  double aSigma, bool (*keep)(const TrackSample&, const void*), const void* ctx) {
  const auto& s = tr.samples;
  auto lo = std::lower_bound(s.begin(), s.end(), t0, [](const TrackSample& a, double x) { return a.t < x; });
  std::vector<TrackSample> sel;
  for (auto it = lo; it != s.end() && it->t <= t1; ++it)
    if (!keep || keep(*it, ctx)) sel.push_back(*it);
  return fitLocal(sel, tRef, sigma, aPrior, aSigma);
}

}  // namespace carom
