// Simple laws fitted to the measured contacts (empirical.h): the forms of Han's Eq. 26 and 27
// and a constant ball-ball friction.
//
// Each cushion contact carries the constant e and mu of Han's law that reproduce its outgoing
// velocity (empirical_contacts.cpp); e(v_n) and mu(theta) are quadratics fitted to those values
// by least squares, after one pass that drops points more than three robust standard deviations
// off (a misread contact, a spin far from rolling). Contacts where the slip stopped only bound
// mu from below and are left out of mu(theta). mu_ball is the median of the per-contact values
// of contacts cut between 10 and 80 degrees (a full hit shows no throw, a thin one too little
// impulse to read it).
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "carom/diagnose/empirical.h"
#include "carom/physics/impact.h"

namespace carom {
namespace {
double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// least squares of y = c0 + c1 x + ... of the given order; returns the residual sum of squares
double fitOrder(const std::vector<double>& xs, const std::vector<double>& ys, int order, double c[3]) {
  Eigen::MatrixXd A(xs.size(), order + 1);
  Eigen::VectorXd b(xs.size());
  for (size_t i = 0; i < xs.size(); ++i) {
    for (int k = 0; k <= order; ++k) A(Eigen::Index(i), k) = std::pow(xs[i], k);
    b(Eigen::Index(i)) = ys[i];
  }
  const Eigen::VectorXd sol = A.colPivHouseholderQr().solve(b);
  for (int k = 0; k < 3; ++k) c[k] = k <= order ? sol(k) : 0.0;
  return (A * sol - b).squaredNorm();
}

// least-squares quadratic y = c0 + c1 x + c2 x^2 with one 3-sigma clipping pass. The order (0, 1
// or 2) is the one of least BIC, n ln(RSS / n) + (order + 1) ln n: a slope or a curve the scatter
// does not demand would bend the law where the contacts are few (the ends of the speed range);
// orders the x range cannot tell (under 0.3 wide, or < 6 points, for a curve; under 0.1, or < 3
// points, for a slope) are not tried
void fitQuadratic(const std::vector<double>& x, const std::vector<double>& y, double c[3], int& used) {
  std::vector<bool> keep(x.size(), true);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> xs, ys;
    for (size_t i = 0; i < x.size(); ++i)
      if (keep[i]) xs.push_back(x[i]), ys.push_back(y[i]);
    used = int(xs.size());
    if (xs.empty()) return;
    const auto [lo, hi] = std::minmax_element(xs.begin(), xs.end());
    const int maxOrder = xs.size() >= 6 && *hi - *lo > 0.3 ? 2 : (xs.size() >= 3 && *hi - *lo > 0.1 ? 1 : 0);
    const double n = double(xs.size());
    double bestBic = 1e300;
    for (int order = 0; order <= maxOrder; ++order) {
      double trial[3];
      const double rss = fitOrder(xs, ys, order, trial);
      const double bic = n * std::log(std::max(rss, 1e-300) / n) + double(order + 1) * std::log(n);
      if (order == 0 || bic < bestBic) bestBic = bic, std::copy(trial, trial + 3, c);
    }
    if (pass == 1) break;
    std::vector<double> res;
    for (size_t i = 0; i < x.size(); ++i) res.push_back(std::abs(y[i] - (c[0] + c[1] * x[i] + c[2] * x[i] * x[i])));
    const double s = 1.4826 * median(res);
    for (size_t i = 0; i < x.size(); ++i) keep[i] = res[i] <= 3.0 * std::max(s, 1e-6);
  }
}
}  // namespace

EmpiricalLaws fitEmpiricalLaws(const std::vector<ShotEmpirics>& shots, const Model& model) {
  EmpiricalLaws L;
  std::vector<double> vn, e, th, mu, muBall;
  for (const ShotEmpirics& s : shots) {
    for (const MeasuredCushionContact& k : s.cushions) {
      if (!std::isfinite(k.e) || !k.in.ok || !k.out.ok) continue;
      vn.push_back(k.vnIn), e.push_back(k.e);
      if (!k.muLower && std::isfinite(k.mu)) th.push_back(k.angleIn), mu.push_back(k.mu);
    }
    for (const BallContact& k : s.balls)
      if (std::isfinite(k.mu) && k.cut > 10.0 * M_PI / 180.0 && k.cut < 80.0 * M_PI / 180.0) muBall.push_back(k.mu);
  }
  fitQuadratic(vn, e, L.e, L.eContacts);
  fitQuadratic(th, mu, L.mu, L.muContacts);
  // the best constants: the clipped means (a quadratic of order 0)
  {
    std::vector<double> zero(vn.size(), 0.0);
    double c[3] = {NAN, 0, 0};
    int n = 0;
    fitQuadratic(zero, e, c, n);
    L.eConst = c[0];
    double ss = 0.0;
    for (double x : e) ss += (x - c[0]) * (x - c[0]);
    L.eConstSigma = n > 1 ? std::sqrt(ss / double(e.size() - 1) / double(n)) : NAN;
    std::vector<double> zm(th.size(), 0.0);
    fitQuadratic(zm, mu, c, n);
    L.muConst = c[0];
  }
  L.muBall = median(muBall);
  L.muBallContacts = int(muBall.size());
  if (!muBall.empty()) {
    std::vector<double> dev;
    for (double x : muBall) dev.push_back(std::abs(x - L.muBall));
    L.muBallSigma = 1.4826 * median(dev) * 1.25 / std::sqrt(double(muBall.size()));
  }

  // the outgoing-velocity error with the model's law and with the fitted one
  double s0 = 0.0, s1 = 0.0;
  int n = 0;
  for (const ShotEmpirics& s : shots)
    for (const MeasuredCushionContact& k : s.cushions) {
      if (!k.in.ok || !k.out.ok || !(k.vnIn > 0.02)) continue;
      const Vec2 nrm = cushionNormal(k.cushion);
      // the law physics.json carries: the fitted e(v_n) with Han's Eq. 27, the contact's own
      // incoming spin
      Vec2 v = k.in.v;
      Vec3 w = k.wIn;
      const double eFit = std::clamp(L.e[0] + L.e[1] * k.vnIn + L.e[2] * k.vnIn * k.vnIn, 0.0, 1.0);
      hanCushionImpact(model.ball, model.params.eps, std::isfinite(eFit) ? eFit : 0.6, hanRailFriction(k.angleIn), v, w,
                       nrm);
      s0 += (k.vOutModel - k.out.v).squaredNorm();
      s1 += (v - k.out.v).squaredNorm();
      ++n;
    }
  L.rmsBefore = n ? std::sqrt(s0 / n) : 0.0;
  L.rmsAfter = n ? std::sqrt(s1 / n) : 0.0;
  return L;
}

}  // namespace carom
