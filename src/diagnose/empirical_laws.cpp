// Simple laws fitted to the measured contacts (empirical.h): the forms of Han's Eq. 26 and 27
// and a constant ball-ball friction.
//
// Each cushion contact carries the constant e and mu of Han's law that reproduce its outgoing
// velocity (empirical_contacts.cpp); e(v_n) and mu(theta) are quadratics fitted to those values
// by least squares, after one pass that drops points more than three robust standard deviations
// off (a misread contact, a spin far from rolling).
//
// mu(theta) is a censored fit. Han's law sticks whenever mu reaches the threshold mu* of the
// incoming state (Eq. 20), and then the rebound does not depend on mu at all: such a contact only
// says mu(theta) >= mu* (`muLower`), and for a rolling ball that is every contact nearer the
// normal than about 45-50 degrees (mu* ~ 0.21 / cos theta against Eq. 27's 0.47 - 0.24 theta).
// A least-squares fit over the bounds and the values together is biased low (the bounds sit
// below the truth by construction), and one over the values alone ignores what the bounds say, so
// the law maximises a Tobit likelihood: a value mu_i with its 1-sigma s_i counts
// N(mu_i; f(theta_i), s_i^2 + s^2), a bound b_j counts P(f(theta_j) + noise > b_j), with an
// intrinsic scatter s fitted too. The order (constant, line, quadratic) is the one of least BIC
// among those the sliding contacts' incidences can tell; with fewer than `muMinSliding` sliding
// contacts the data do not determine mu and the law stays Han's Eq. 27. Only contacts read with
// the scene's strike carried along count: with rolling spin assumed the side spin each cushion
// leaves is read as slip (on the synthetic test shots of Han's Eq. 27 that gave 0.74 - 1.95 theta
// + 1.37 theta^2, 0.05 at 0.7 rad where the truth is 0.30). mu_ball is the median of the per-contact values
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

// weighted least squares of y = c0 + c1 x + ... of the given order (weights w); returns the
// weighted residual sum of squares
double fitOrder(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& ws, int order,
                double c[3]) {
  Eigen::MatrixXd A(xs.size(), order + 1);
  Eigen::VectorXd b(xs.size());
  for (size_t i = 0; i < xs.size(); ++i) {
    const double r = std::sqrt(ws[i]);
    for (int k = 0; k <= order; ++k) A(Eigen::Index(i), k) = r * std::pow(xs[i], k);
    b(Eigen::Index(i)) = r * ys[i];
  }
  const Eigen::VectorXd sol = A.colPivHouseholderQr().solve(b);
  for (int k = 0; k < 3; ++k) c[k] = k <= order ? sol(k) : 0.0;
  return (A * sol - b).squaredNorm();
}

// Weighted least-squares quadratic y = c0 + c1 x + c2 x^2 with one 3-sigma clipping pass; point i
// weighs 1 / (sy_i^2 + floor^2) (its own 1-sigma sy, empty: all equal, and a floor for the scatter
// of the law itself), so a slow rebound whose e the noise leaves loose does not bend the law. The
// order (0, 1 or 2) is the one of least BIC, n ln(RSS / n) + (order + 1) ln n: a slope or a curve
// the scatter does not demand would bend the law where the contacts are few (the ends of the
// speed range); orders the x range cannot tell (under 0.3 wide, or < 6 points, for a curve; under
// 0.1, or < 3 points, for a slope) are not tried. The clipping pass measures the residuals in
// units of each point's sigma.
void fitQuadratic(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sy,
                  double floor, double c[3], int& used) {
  std::vector<bool> keep(x.size(), true);
  std::vector<double> w(x.size());
  for (size_t i = 0; i < x.size(); ++i) w[i] = 1.0 / ((sy.empty() ? 0.0 : sy[i] * sy[i]) + floor * floor);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> xs, ys, ws;
    for (size_t i = 0; i < x.size(); ++i)
      if (keep[i]) xs.push_back(x[i]), ys.push_back(y[i]), ws.push_back(w[i]);
    used = int(xs.size());
    if (xs.empty()) return;
    const auto [lo, hi] = std::minmax_element(xs.begin(), xs.end());
    const int maxOrder = xs.size() >= 6 && *hi - *lo > 0.3 ? 2 : (xs.size() >= 3 && *hi - *lo > 0.1 ? 1 : 0);
    const double n = double(xs.size());
    double bestBic = 1e300;
    for (int order = 0; order <= maxOrder; ++order) {
      double trial[3];
      const double rss = fitOrder(xs, ys, ws, order, trial);
      const double bic = n * std::log(std::max(rss, 1e-300) / n) + double(order + 1) * std::log(n);
      // a slope or curve is taken only when the law it gives is one rail_quadratic carries
      // (its bounds: e0 in [0, 1], e1 in [-2, 2], e2 in [-1, 1]) and a restitution in [0, 1]
      // from rest to the fastest contact: physics.json must be the law printed, not a clamped one
      bool admissible = order == 0 || (trial[0] >= 0.0 && trial[0] <= 1.0 && std::abs(trial[1]) <= 2.0 &&
                                       std::abs(trial[2]) <= 1.0);
      for (int k = 0; k <= 10 && admissible && order > 0; ++k) {
        const double v = *hi * k / 10.0, ev = trial[0] + trial[1] * v + trial[2] * v * v;
        admissible = ev >= 0.0 && ev <= 1.0;
      }
      if (order == 0) trial[0] = std::clamp(trial[0], 0.0, 1.0);
      if (order == 0 || (admissible && bic < bestBic)) bestBic = bic, std::copy(trial, trial + 3, c);
    }
    if (pass == 1) break;
    std::vector<double> res;
    for (size_t i = 0; i < x.size(); ++i)
      res.push_back(std::abs(y[i] - (c[0] + c[1] * x[i] + c[2] * x[i] * x[i])) * std::sqrt(w[i]));
    const double s = 1.4826 * median(res);
    for (size_t i = 0; i < x.size(); ++i) keep[i] = res[i] <= 3.0 * std::max(s, 1e-6);
  }
}

// one contact's information on mu: a value (sliding) or a lower bound (sticking), 1-sigma s
struct MuDatum {
  double theta, mu, sigma;
  bool lower;
};

double logNormalTail(double z) {  // ln P(Z > z), Z standard normal, without underflow
  if (z < 5.0) return std::log(0.5 * std::erfc(z / std::sqrt(2.0)));
  return -0.5 * z * z - std::log(z * std::sqrt(2.0 * M_PI)) + std::log1p(-1.0 / (z * z));
}

// minus the Tobit log likelihood of mu(theta) = c0 + c1 theta + c2 theta^2 with intrinsic
// scatter exp(x[order + 1])
double tobitCost(const std::vector<MuDatum>& d, int order, const double* x) {
  const double s2 = std::exp(2.0 * x[order + 1]);
  double nll = 0.0;
  for (const MuDatum& k : d) {
    double f = 0.0;
    for (int i = order; i >= 0; --i) f = f * k.theta + x[i];
    const double v = s2 + k.sigma * k.sigma;
    if (k.lower) nll -= logNormalTail((k.mu - f) / std::sqrt(v));
    else nll += 0.5 * (k.mu - f) * (k.mu - f) / v + 0.5 * std::log(2.0 * M_PI * v);
  }
  return nll;
}

// Nelder-Mead on the Tobit cost from x (order + 2 unknowns); returns the least cost
double tobitFit(const std::vector<MuDatum>& d, int order, std::vector<double>& x) {
  const int n = order + 2;
  std::vector<std::vector<double>> pts(size_t(n + 1), x);
  std::vector<double> f(size_t(n + 1));
  for (int i = 0; i < n; ++i) pts[size_t(i + 1)][size_t(i)] += i == n - 1 ? 0.5 : 0.05;
  for (int i = 0; i <= n; ++i) f[size_t(i)] = tobitCost(d, order, pts[size_t(i)].data());
  for (int it = 0; it < 4000; ++it) {
    std::vector<int> idx(size_t(n + 1));
    for (int i = 0; i <= n; ++i) idx[size_t(i)] = i;
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return f[size_t(a)] < f[size_t(b)]; });
    const auto best = size_t(idx[0]), worst = size_t(idx[size_t(n)]), second = size_t(idx[size_t(n - 1)]);
    if (f[worst] - f[best] < 1e-10) break;
    std::vector<double> c(size_t(n), 0.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) c[size_t(j)] += pts[size_t(idx[size_t(i)])][size_t(j)] / n;
    auto along = [&](double t) {
      std::vector<double> y(static_cast<size_t>(n));
      for (int j = 0; j < n; ++j) y[size_t(j)] = c[size_t(j)] + t * (pts[worst][size_t(j)] - c[size_t(j)]);
      return y;
    };
    std::vector<double> r = along(-1.0);
    const double fr = tobitCost(d, order, r.data());
    if (fr < f[best]) {
      std::vector<double> e = along(-2.0);
      const double fe = tobitCost(d, order, e.data());
      if (fe < fr) pts[worst] = e, f[worst] = fe;
      else pts[worst] = r, f[worst] = fr;
    } else if (fr < f[second]) {
      pts[worst] = r, f[worst] = fr;
    } else {
      std::vector<double> k = along(0.5);
      const double fk = tobitCost(d, order, k.data());
      if (fk < f[worst]) {
        pts[worst] = k, f[worst] = fk;
      } else {
        for (int i = 0; i <= n; ++i) {
          if (size_t(i) == best) continue;
          for (int j = 0; j < n; ++j)
            pts[size_t(i)][size_t(j)] = 0.5 * (pts[size_t(i)][size_t(j)] + pts[best][size_t(j)]);
          f[size_t(i)] = tobitCost(d, order, pts[size_t(i)].data());
        }
      }
    }
  }
  const size_t b = size_t(std::min_element(f.begin(), f.end()) - f.begin());
  x = pts[b];
  return f[b];
}

// the censored fit of mu(theta) (see the opening comment); returns false when the sliding
// contacts are too few to determine it
bool fitMu(std::vector<MuDatum> d, const EmpiricalTuning& tu, int orderCap, EmpiricalLaws& L) {
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> th;
    for (const MuDatum& k : d)
      if (!k.lower) th.push_back(k.theta);
    L.muSliding = int(th.size());
    L.muBounds = int(d.size()) - L.muSliding;
    if (L.muSliding < tu.muMinSliding) return false;
    const auto [lo, hi] = std::minmax_element(th.begin(), th.end());
    const int maxOrder =
        std::min(orderCap, th.size() >= 6 && *hi - *lo > 0.3 ? 2 : (th.size() >= 3 && *hi - *lo > 0.1 ? 1 : 0));
    double bestBic = 1e300;
    std::vector<double> bestX;
    for (int order = 0; order <= maxOrder; ++order) {
      // start: the sliding contacts' mean, no slope, a scatter of 0.03
      double mean = 0.0;
      for (const MuDatum& k : d)
        if (!k.lower) mean += k.mu / double(th.size());
      std::vector<double> x(size_t(order + 2), 0.0);
      x[0] = mean, x[size_t(order + 1)] = std::log(0.03);
      const double nll = tobitFit(d, order, x);
      const double bic = 2.0 * nll + double(order + 2) * std::log(double(d.size()));
      if (bic < bestBic) bestBic = bic, bestX = x, L.muOrder = order;
    }
    for (int i = 0; i < 3; ++i) L.mu[i] = i <= L.muOrder ? bestX[size_t(i)] : 0.0;
    L.muScatter = std::exp(bestX[size_t(L.muOrder + 1)]);
    if (pass == 1) break;
    // drop the values more than 3 robust sigma (the median absolute residual of the values as
    // scatter, with each one's own sigma) off the law, and the bounds as far above it: a misread
    // contact, a carried spin gone wrong (the fitted scatter itself widens to take them in)
    auto law = [&](double t) { return L.mu[0] + L.mu[1] * t + L.mu[2] * t * t; };
    std::vector<double> res;
    for (const MuDatum& k : d)
      if (!k.lower) res.push_back(std::abs(k.mu - law(k.theta)));
    const double rs = 1.4826 * median(res);
    std::erase_if(d, [&](const MuDatum& k) {
      const double s = std::sqrt(rs * rs + k.sigma * k.sigma);
      return k.lower ? k.mu - law(k.theta) > 3.0 * s : std::abs(k.mu - law(k.theta)) > 3.0 * s;
    });
  }
  return true;
}
}  // namespace

EmpiricalLaws fitEmpiricalLaws(const std::vector<ShotEmpirics>& shots, const Model& model, const EmpiricalTuning& tu) {
  EmpiricalLaws L;
  std::vector<double> vn, e, eSigma, muBall;
  std::vector<MuDatum> mus;
  for (const ShotEmpirics& s : shots) {
    for (const MeasuredCushionContact& k : s.cushions) {
      if (!std::isfinite(k.e) || !k.in.ok || !k.out.ok || k.flagged()) continue;
      vn.push_back(k.vnIn), e.push_back(k.e), eSigma.push_back(std::isfinite(k.eSigma) ? k.eSigma : 0.0);
      // mu only from contacts whose incoming spin is the scene's strike carried along: with
      // rolling spin assumed (or a fitted strike's, whose side spin is often wrong) the side spin
      // every earlier cushion gave the ball is read as slip and traded for mu
      // ... nor from a corner's contacts: the second's incoming spin is what the first's inverted
      // law leaves after a few milliseconds, and an error there is read as slip (a corner's mu
      // was 8 sigma off the truth on the synthetic tests)
      if (!std::isfinite(k.mu) || !std::isfinite(k.muSigma) || k.corner) continue;
      if (s.spinSource == SpinSource::SceneStrike && k.spinFromStrike)
        mus.push_back({k.angleIn, k.mu, k.muSigma, k.muLower});
      else ++L.muSpinUnknown;
    }
    for (const BallContact& k : s.balls)
      if (std::isfinite(k.mu) && k.cut > 10.0 * M_PI / 180.0 && k.cut < 80.0 * M_PI / 180.0) muBall.push_back(k.mu);
  }
  fitQuadratic(vn, e, eSigma, tu.eScatterFloor, L.e, L.eContacts);
  // mu(theta) censored (the best constant first, then the law), else Han's Eq. 27
  L.muContacts = int(mus.size());
  if (fitMu(mus, tu, 0, L)) L.muConst = L.mu[0];
  L.muMeasured = fitMu(mus, tu, 2, L);
  if (!L.muMeasured) L.mu[0] = 0.471, L.mu[1] = -0.241, L.mu[2] = 0.0, L.muOrder = 1, L.muScatter = NAN;
  // the best constants: the clipped means (a quadratic of order 0)
  {
    std::vector<double> zero(vn.size(), 0.0);
    double c[3] = {NAN, 0, 0};
    int n = 0;
    fitQuadratic(zero, e, eSigma, tu.eScatterFloor, c, n);
    L.eConst = c[0];
    double ss = 0.0;
    for (double x : e) ss += (x - c[0]) * (x - c[0]);
    L.eConstSigma = n > 1 ? std::sqrt(ss / double(e.size() - 1) / double(n)) : NAN;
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
      if (!k.in.ok || !k.out.ok || !(k.vnIn > 0.02) || k.flagged()) continue;
      const Vec2 nrm = cushionNormal(k.cushion);
      // the law physics.json carries: the fitted e(v_n) and mu(theta) (Han's Eq. 27 when the
      // data do not determine it), the contact's own incoming spin
      Vec2 v = k.in.v;
      Vec3 w = k.wIn;
      const double eFit = std::clamp(L.e[0] + L.e[1] * k.vnIn + L.e[2] * k.vnIn * k.vnIn, 0.0, 1.0);
      const double muFit = std::max(L.mu[0] + L.mu[1] * k.angleIn + L.mu[2] * k.angleIn * k.angleIn, 0.0);
      hanCushionImpact(model.ball, model.params.eps, std::isfinite(eFit) ? eFit : 0.6, muFit, v, w, nrm);
      s0 += (k.vOutModel - k.out.v).squaredNorm();
      s1 += (v - k.out.v).squaredNorm();
      ++n;
    }
  L.rmsBefore = n ? std::sqrt(s0 / n) : 0.0;
  L.rmsAfter = n ? std::sqrt(s1 / n) : 0.0;
  return L;
}

}  // namespace carom
