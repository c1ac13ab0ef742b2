#include "diagnose/local_fit.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace carom {

LocalFit fitLocal(const std::vector<TrackSample>& s, double tRef, double sigma, const Vec2& aPrior, double aSigma) {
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

LocalFit fitLocal(const Track& tr, double t0, double t1, double tRef, double sigma, const Vec2& aPrior, double aSigma,
                  bool (*keep)(const TrackSample&, const void*), const void* ctx) {
  const auto& s = tr.samples;
  auto lo = std::lower_bound(s.begin(), s.end(), t0, [](const TrackSample& a, double x) { return a.t < x; });
  std::vector<TrackSample> sel;
  for (auto it = lo; it != s.end() && it->t <= t1; ++it)
    if (!keep || keep(*it, ctx)) sel.push_back(*it);
  return fitLocal(sel, tRef, sigma, aPrior, aSigma);
}

}  // namespace carom

namespace carom {
namespace {
// the displacement from a piecewise-constant acceleration, integrated twice from tau = 0:
// aNear on [0, tauS] (towards the side's far end), aFar beyond (tau signed: < 0 before the contact)
Vec2 pieceDisplacement(double tau, double tauS, const Vec2& aNear, const Vec2& aFar) {
  const double at = std::abs(tau), as = std::abs(tauS);
  if (at <= as) return 0.5 * aNear * tau * tau;
  const double sgn = tau < 0 ? -1.0 : 1.0;
  const double ts = sgn * as;
  // p(ts) = aNear ts^2 / 2, velocity there aNear ts, then aFar
  return 0.5 * aNear * ts * ts + aNear * ts * (tau - ts) + 0.5 * aFar * (tau - ts) * (tau - ts);
}

// least squares of p + v tau on the samples minus a known displacement, and (weights w > 0, per
// axis) a pseudo-sample p(0) = anchor of that weight; returns the RSS (the anchor's term included)
double linearFit(const std::vector<TrackSample>& s, const std::vector<double>& tau, const std::vector<Vec2>& known,
                 Vec2& p, Vec2& v, const Vec2& anchor = Vec2::Zero(), const Vec2& w = Vec2::Zero()) {
  double n = 0, st = 0, stt = 0;
  Vec2 sp = Vec2::Zero(), stp = Vec2::Zero();
  for (size_t i = 0; i < s.size(); ++i) {
    const Vec2 y = s[i].p - known[i];
    n += 1, st += tau[i], stt += tau[i] * tau[i], sp += y, stp += tau[i] * y;
  }
  double ss = 0.0;
  for (int a = 0; a < 2; ++a) {
    const double na = n + w[a], spa = sp[a] + w[a] * anchor[a];
    const double den = na * stt - st * st;
    if (!(std::abs(den) > 1e-18)) return 1e300;
    v[a] = (na * stp[a] - st * spa) / den;
    p[a] = (spa - v[a] * st) / na;
    ss += w[a] * (anchor[a] - p[a]) * (anchor[a] - p[a]);
  }
  for (size_t i = 0; i < s.size(); ++i) ss += (s[i].p - known[i] - p - v * tau[i]).squaredNorm();
  return ss;
}
}  // namespace

LocalFit fitContactSide(const std::vector<TrackSample>& s, double tRef, double sigma, double slideDecel,
                        double rollDecel, bool after, double scalePenalty, const Vec2* anchor,
                        const Vec2& anchorSigma, double fixedScale) {
  // the anchor as a pseudo-sample of weight (sigma / anchorSigma)^2 on each axis
  Vec2 w = Vec2::Zero();
  for (int a = 0; a < 2; ++a)
    if (anchor && anchorSigma[a] > 0.0) w[a] = std::pow(std::max(sigma, 1e-5) / anchorSigma[a], 2);
  const Vec2 a0 = anchor ? *anchor : Vec2::Zero();
  LocalFit best;
  best.n = int(s.size());
  if (s.size() < 3) return best;
  std::vector<double> tau;
  for (const TrackSample& x : s) tau.push_back(x.t - tRef);
  // the direction of motion from a straight line, for the rolling part
  Vec2 p0, v0;
  const std::vector<Vec2> zero(s.size(), Vec2::Zero());
  if (linearFit(s, tau, zero, p0, v0) >= 1e300) return best;
  const Vec2 aRoll = v0.norm() > 1e-6 ? Vec2(-rollDecel * v0.normalized()) : Vec2::Zero();
  // switch times: none (rolling throughout), between samples, beyond the last (sliding throughout)
  std::vector<double> switches = {0.0};
  for (size_t i = 0; i + 1 < s.size(); ++i) switches.push_back(0.5 * (std::abs(tau[i]) + std::abs(tau[i + 1])));
  switches.push_back(1e9);
  double bestRss = 1e300, bestCost = 1e300, bestPhi = 0.0, bestScale = 1.0, bestSwitch = 0.0;
  // a cloth other than the model's must buy its place: scalePenalty noise variances of residual
  const double price = scalePenalty * std::max(sigma, 1e-5) * std::max(sigma, 1e-5);
  std::vector<Vec2> known(s.size());
  // every trial's cost and velocity, for the profile of the velocity over direction, cloth scale
  // and switch time (which trade with it: the straight-line error alone is several times too small)
  struct Tried {
    double cost;
    Vec2 v, p;
  };
  std::vector<Tried> tried;
  tried.reserve(1 + 5 * 48 * switches.size() + 17);  // the trials below
  auto trial = [&](double phi, double scale, double tauS) {
    const Vec2 aSlide = scale * slideDecel * Vec2(std::cos(phi), std::sin(phi));
    // after: slide near the contact, roll beyond; before: roll near the contact, slide beyond
    const Vec2 aNear = after ? aSlide : aRoll, aFar = after ? aRoll : aSlide;
    for (size_t i = 0; i < s.size(); ++i) known[i] = pieceDisplacement(tau[i], tauS, aNear, aFar);
    Vec2 p, v;
    const double rss = linearFit(s, tau, known, p, v, a0, w);
    const double cost = rss + (fixedScale <= 0.0 && scale != 0.0 && scale != 1.0 ? price : 0.0);
    tried.push_back({cost, v, p});
    if (cost < bestCost) {
      bestCost = cost, bestRss = rss, bestPhi = phi, bestScale = scale, bestSwitch = tauS;
      best.p = p, best.v = v, best.a = aNear;
    }
  };
  // rolling throughout (no direction needed), then the grid of slides
  trial(0.0, 0.0, after ? 0.0 : 1e9);
  // real cloth pulls 1.8 to 2.3 times the han2005 preset's mu_cloth g: the scales reach it
  const std::vector<double> scales =
      fixedScale > 0.0 ? std::vector<double>{fixedScale} : std::vector<double>{0.6, 1.0, 1.6, 2.0, 2.4};
  for (double scale : scales)
    for (int k = 0; k < 48; ++k)
      for (size_t j = after ? 1 : 0; j < switches.size(); ++j) trial(2.0 * M_PI * k / 48.0, scale, switches[j]);
  // a finer direction around the best
  if (bestScale > 0.0)
    for (int k = -8; k <= 8; ++k) trial(bestPhi + k * M_PI / 192.0, bestScale, bestSwitch);
  // the velocity's standard error as for a straight line over these samples (and the anchor),
  // the larger of the two axes'
  double st = 0, stt = 0;
  for (double t : tau) st += t, stt += t * t;
  const double n = double(s.size()), var = stt - st * st / (n + std::min(w[0], w[1]));
  best.sigmaV = var > 0 ? std::max(sigma, 1e-5) / std::sqrt(var) : 0.0;
  // ... and the position's at tRef, per axis (the anchor's weight counts as samples there)
  for (int a = 0; a < 2; ++a) {
    const double den = (n + w[a]) * stt - st * st;
    best.pSigma[a] = den > 0 ? std::max(sigma, 1e-5) * std::sqrt(stt / den) : INFINITY;
  }
  // the velocity's error over the slide's direction, cloth scale and switch time marginalised
  // rather than profiled: each trial weighs exp(-(cost - best) / (2 sigma^2)) (a flat prior over
  // the grid); the weighted spread about the weighted mean, and the mean's distance from the
  // best trial (the estimate), add to the straight-line error. The profile (trials within one
  // variance of the best) missed that the best trial traded a slide lasting up to the contact for
  // an earlier slide-to-roll switch (2-3 % fast, 11 of its sigmas, on a drawn ball's first
  // contact): among thousands of trials noise favours a wrong one by a few units of chi^2. The
  // mean itself as the estimate gave better pulls but read 4 % fewer contacts within 3 % / 2 deg
  {
    const double s2 = std::max(sigma, 1e-5) * std::max(sigma, 1e-5);
    double W = 0.0;
    Vec2 mean = Vec2::Zero(), m2 = Vec2::Zero(), pMean = Vec2::Zero(), p2 = Vec2::Zero();
    for (const Tried& x : tried) {
      const double wt = std::exp(-0.5 * (x.cost - bestCost) / s2);
      W += wt, mean += wt * x.v, pMean += wt * x.p;
    }
    if (W > 0.0) {
      mean /= W, pMean /= W;
      for (const Tried& x : tried) {
        const double wt = std::exp(-0.5 * (x.cost - bestCost) / s2);
        m2 += wt * (x.v - mean).cwiseAbs2(), p2 += wt * (x.p - pMean).cwiseAbs2();
      }
      m2 /= W, p2 /= W;
      best.sigmaV = std::sqrt(best.sigmaV * best.sigmaV + (m2 + (mean - best.v).cwiseAbs2()).maxCoeff());
      best.pSigma =
          (best.pSigma.cwiseAbs2() + p2 + (pMean - best.p).cwiseAbs2()).cwiseSqrt();
    }
  }
  best.rms = std::sqrt(bestRss / (2.0 * n));
  // a side the piecewise cloth model does not fit to the noise (a slide it does not have the
  // shape of) has its error scaled by the residual's excess over the noise (Birge ratio, over
  // the samples' degrees of freedom), so its sigma says what the misfit costs
  const double dof = std::max(2.0 * n - 4.0, 1.0);
  const double birge = std::sqrt(std::max(bestRss, 0.0) / dof) / std::max(sigma, 1e-5);
  if (birge > 1.0) best.sigmaV *= birge, best.pSigma *= birge;
  best.ok = std::isfinite(best.v.x()) && std::isfinite(best.v.y());
  return best;
}

}  // namespace carom
