#include "carom/diagnose/noise.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace carom {
namespace {
constexpr double kMedianChi2 = 0.45494;  // median of chi^2 with one degree of freedom
// steps of a window that differ by less than this factor are one frame each (a skipped row
// doubles a step; timestamps jitter by far less than half a frame)
constexpr double kEvenSpacing = 1.5;
// fewest residuals a median is read from (three windows, two axes each)
constexpr size_t kMinResiduals = 6;
// on rounded positions the mean square leaves out residuals beyond this many sigmas (windows
// on an impact, or on a slide turning to roll), sigma from the median first, then from the mean
// square itself; a Gaussian keeps this share of its variance within three sigmas
constexpr double kTrimSigmas = 3.0;
constexpr double kTrimmedVariance = 0.97330;
constexpr int kTrimPasses = 3;

// Whether the four steps of the window centred on sample i are about equal. A tracker that keeps
// a row only when the ball moved far enough (DESIGN §7) leaves gaps where a ball is slow, and
// the rows it keeps there were chosen by their noise (a row is kept when its noise carries it far
// enough from the last one): their residuals overstate the noise. Windows with a gap (a skipped
// row, a dropped frame) are left out.
bool evenlySpaced(const std::vector<TrackSample>& s, size_t i) {
  double lo = INFINITY, hi = 0.0;
  for (size_t k = i - 2; k < i + 2; ++k) {
    const double dt = s[k + 1].t - s[k].t;
    lo = std::min(lo, dt), hi = std::max(hi, dt);
  }
  return lo > 0.0 && hi <= kEvenSpacing * lo;
}

// squared standardised residuals r^2 / (1 - h) of the centre sample of every 5-sample window
// (only of evenly spaced windows when `even`)
void residuals(const Track& tr, double maxWindow, bool even, std::vector<double>& out) {
  const auto& s = tr.samples;
  for (size_t i = 2; i + 2 < s.size(); ++i) {
    if (s[i + 2].t - s[i - 2].t > maxWindow) continue;
    if (even && !evenlySpaced(s, i)) continue;
    Eigen::Matrix<double, 5, 3> A;
    Eigen::Matrix<double, 5, 2> P;
    const double tc = s[i].t;
    for (int k = 0; k < 5; ++k) {
      const double tau = s[i - 2 + size_t(k)].t - tc;
      A.row(k) << 1.0, tau, tau * tau;
      P.row(k) = s[i - 2 + size_t(k)].p.transpose();
    }
    // hat value of the centre sample (tau = 0): h = e1^T (A^T A)^-1 e1
    const Eigen::Matrix3d AtA = A.transpose() * A;
    Eigen::FullPivLU<Eigen::Matrix3d> lu(AtA);
    if (!lu.isInvertible()) continue;
    const Eigen::Matrix3d inv = lu.inverse();
    const double h = inv(0, 0);
    if (!(h < 0.999)) continue;
    const Eigen::Matrix<double, 3, 2> coef = inv * A.transpose() * P;
    for (int ax = 0; ax < 2; ++ax) {
      const double r = s[i].p[ax] - coef(0, ax);
      out.push_back(r * r / (1.0 - h));
    }
  }
}

NoiseEstimate fromResiduals(std::vector<double>& r) {
  NoiseEstimate e;
  e.windows = int(r.size() / 2);
  if (r.size() < kMinResiduals) return e;
  auto mid = r.begin() + long(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  e.sigma = std::sqrt(*mid / kMedianChi2);
  e.rms = std::sqrt(2.0) * e.sigma;
  return e;
}
}  // namespace

// the residuals of the evenly spaced windows, or of every window when those are too few to say
// anything (timestamps that never repeat their step)
std::vector<double> windowResiduals(const std::vector<const Track*>& tracks, double maxWindow) {
  std::vector<double> r;
  for (const Track* t : tracks) residuals(*t, maxWindow, true, r);
  if (r.size() >= kMinResiduals) return r;
  r.clear();
  for (const Track* t : tracks) residuals(*t, maxWindow, false, r);
  return r;
}

NoiseEstimate estimateNoise(const Track& track, double maxWindow) {
  std::vector<double> r = windowResiduals({&track}, maxWindow);
  return fromResiduals(r);
}

double positionGrid(const Measurement& m) {
  // the smallest nonzero step between distinct coordinate values is the candidate spacing; every
  // coordinate must then be a whole multiple of it (to a millionth of the spacing)
  std::vector<double> v;
  for (const Track& t : m.tracks)
    for (const auto& s : t.samples) v.push_back(s.p.x()), v.push_back(s.p.y());
  if (v.size() < 20) return 0.0;
  std::sort(v.begin(), v.end());
  double q = INFINITY;
  for (size_t i = 1; i < v.size(); ++i)
    if (v[i] - v[i - 1] > 1e-9) q = std::min(q, v[i] - v[i - 1]);
  if (!std::isfinite(q) || q < 1e-6) return 0.0;
  for (const double x : v)
    if (std::abs(x / q - std::round(x / q)) > 1e-6 * std::max(1.0, std::abs(x / q)) + 1e-6) return 0.0;
  return q;
}

NoiseEstimate estimateNoise(const Measurement& m, double maxWindow) {
  std::vector<const Track*> tracks;
  for (const Track& t : m.tracks) tracks.push_back(&t);
  std::vector<double> r = windowResiduals(tracks, maxWindow);
  NoiseEstimate e = fromResiduals(r);
  // rounding to a grid leaves at least its own uniform error (header)
  e.grid = positionGrid(m);
  const double sigmaGrid = e.grid / std::sqrt(12.0);
  // ... and makes the residuals discrete: their median moves in steps (a quarter of the grid
  // spacing on 2-D RMS, up to 20 % of a 1 mm grid's floor either way), so on a grid the variance
  // is the mean of the standardised squares instead, those beyond kTrimSigmas sigmas left out
  // as windows on an event (sigma from the median first, then from that mean itself)
  if (e.grid > 0.0 && e.windows > 0) {
    double s = std::max(e.sigma, sigmaGrid);
    for (int pass = 0; pass < kTrimPasses; ++pass) {
      const double cut = kTrimSigmas * kTrimSigmas * s * s;
      double sum = 0.0;
      size_t n = 0;
      for (const double x : r)
        if (x <= cut) sum += x, ++n;
      if (n < kMinResiduals) break;
      s = std::sqrt(sum / double(n) / kTrimmedVariance);
    }
    e.sigma = s;
    e.rms = std::sqrt(2.0) * s;
  }
  if (e.grid > 0.0 && e.sigma < sigmaGrid) {
    e.sigma = sigmaGrid;
    e.rms = std::sqrt(2.0) * sigmaGrid;
  }
  return e;
}

// --- the correlated error (noise.h, CorrelatedError) ---
namespace {
// the grid the REML likelihood is maximised over: correlation times (s) and correlated shares
constexpr double kTaus[] = {0.02, 0.03, 0.05, 0.08, 0.12, 0.18, 0.27, 0.4, 0.6, 0.9, 1.35, 2.0, 3.0};
constexpr double kLambdas[] = {0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55,
                               0.6,  0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.93, 0.96, 0.98};
// fewest samples of a window, and most (longer windows are thinned evenly: the cost is cubic)
constexpr size_t kMinWindowSamples = 8, kMaxWindowSamples = 40;
// a window whose residual RMS exceeds this many times the median window's holds an event
constexpr double kOutlierWindowFactor = 4.0;
// the REML log-likelihood gain over white noise that counts as found: with the correlation
// time a free nuisance parameter, a gain of 12 (a likelihood ratio of e^12) is never reached by
// white noise on the bundled shots and the battery's controls
constexpr double kFoundLogLikelihood = 12.0;
// the least correlated variance that changes a floor: a sixth of the white variance (the floor
// then grows by 8 %)
constexpr double kMinCorrelatedShare = 1.0 / 6.0;

struct Window {
  std::vector<double> t;  // s, relative to the window's centre
  Eigen::MatrixXd z;      // (n - 3) x 2: the contrasts of x and y orthogonal to the quadratic
  Eigen::MatrixXd Q;      // n x (n - 3)
};

bool makeWindow(const Track& tr, double t0, double t1, Window& w) {
  std::vector<const TrackSample*> in;
  for (const TrackSample& s : tr.samples)
    if (s.t >= t0 && s.t <= t1) in.push_back(&s);
  if (in.size() < kMinWindowSamples) return false;
  if (in.size() > kMaxWindowSamples) {
    std::vector<const TrackSample*> thin;
    for (size_t k = 0; k < kMaxWindowSamples; ++k)
      thin.push_back(in[k * (in.size() - 1) / (kMaxWindowSamples - 1)]);
    in = thin;
  }
  const Eigen::Index n = Eigen::Index(in.size());
  const double tc = 0.5 * (in.front()->t + in.back()->t), half = std::max(1e-9, 0.5 * (in.back()->t - in.front()->t));
  Eigen::MatrixXd A(n, 3), P(n, 2);
  w.t.clear();
  for (Eigen::Index k = 0; k < n; ++k) {
    const double u = (in[size_t(k)]->t - tc) / half;
    A.row(k) << 1.0, u, u * u;
    P.row(k) = in[size_t(k)]->p.transpose();
    w.t.push_back(in[size_t(k)]->t - tc);
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  const Eigen::MatrixXd full = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  w.Q = full.rightCols(n - 3);
  w.z = w.Q.transpose() * P;
  return true;
}
}  // namespace

double CorrelatedError::floorRms(const NoiseEstimate& white) const {
  return found ? std::sqrt(white.rms * white.rms + 2.0 * sd * sd) : white.rms;
}

double CorrelatedError::correlationSamples() const {
  if (!found || !(tau > 0.0) || !(step > 0.0)) return 1.0;
  const double lambda = sd * sd / (sd * sd + whiteSd * whiteSd), phi = std::exp(-step / tau);
  return 1.0 + 2.0 * lambda * phi / (1.0 - phi);
}

CorrelatedError estimateCorrelatedError(const Measurement& m, const std::vector<QuietWindow>& quiet,
                                        double minWindow, double maxWindow) {
  CorrelatedError out;
  // the windows, long ones cut into pieces
  std::vector<Window> ws;
  std::vector<double> steps;
  for (const QuietWindow& q : quiet) {
    if (q.track >= m.tracks.size() || !(q.t1 - q.t0 >= minWindow)) continue;
    const int pieces = int(std::ceil((q.t1 - q.t0) / maxWindow));
    const double len = (q.t1 - q.t0) / pieces;
    for (int k = 0; k < pieces; ++k) {
      Window w;
      if (!makeWindow(m.tracks[q.track], q.t0 + k * len, q.t0 + (k + 1) * len, w)) continue;
      ws.push_back(std::move(w));
    }
    const auto& s = m.tracks[q.track].samples;
    for (size_t k = 1; k < s.size(); ++k)
      if (s[k].t >= q.t0 && s[k].t <= q.t1 && s[k].t > s[k - 1].t) steps.push_back(s[k].t - s[k - 1].t);
  }
  // windows holding an event: residual RMS far above the median window's
  if (ws.empty()) return out;
  std::vector<double> rms;
  for (const Window& w : ws) rms.push_back(std::sqrt(w.z.squaredNorm() / double(w.z.size())));
  std::vector<double> sorted = rms;
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  const double cut = kOutlierWindowFactor * sorted[sorted.size() / 2];
  std::vector<Window> keep;
  for (size_t k = 0; k < ws.size(); ++k)
    if (rms[k] <= cut) keep.push_back(std::move(ws[k]));
  double M = 0.0, zz = 0.0;
  for (const Window& w : keep) M += double(w.z.size()), zz += w.z.squaredNorm();
  out.windows = int(keep.size());
  out.samples = int(M / 2.0) + 3 * out.windows;
  if (M < 40.0 || !(zz > 0.0)) return out;
  // white noise alone: the REML log-likelihood (constants dropped) and its variance
  const double l0 = -0.5 * M * std::log(zz / M);
  double best = l0, bestTau = 0.0, bestLambda = 0.0, bestS2 = zz / M;
  for (const double tau : kTaus) {
    // Q^T R Q per window for this correlation time
    std::vector<Eigen::MatrixXd> qrq;
    for (const Window& w : keep) {
      const Eigen::Index n = Eigen::Index(w.t.size());
      Eigen::MatrixXd R(n, n);
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j) R(i, j) = std::exp(-std::abs(w.t[size_t(i)] - w.t[size_t(j)]) / tau);
      qrq.push_back(w.Q.transpose() * R * w.Q);
    }
    for (const double lambda : kLambdas) {
      double quad = 0.0, logdet = 0.0;
      bool ok = true;
      for (size_t k = 0; k < keep.size() && ok; ++k) {
        const Eigen::Index r = qrq[k].rows();
        const Eigen::MatrixXd C = (1.0 - lambda) * Eigen::MatrixXd::Identity(r, r) + lambda * qrq[k];
        const Eigen::LLT<Eigen::MatrixXd> llt(C);
        if (llt.info() != Eigen::Success) ok = false;
        else {
          const Eigen::MatrixXd L = llt.matrixL();
          for (Eigen::Index i = 0; i < r; ++i) logdet += 2.0 * 2.0 * std::log(L(i, i));  // two axes
          quad += (llt.matrixL().solve(keep[k].z)).squaredNorm();
        }
      }
      if (!ok) continue;
      const double l = -0.5 * (M * std::log(quad / M) + logdet);
      if (l > best) best = l, bestTau = tau, bestLambda = lambda, bestS2 = quad / M;
    }
  }
  std::sort(steps.begin(), steps.end());
  out.step = steps.empty() ? 0.0 : steps[steps.size() / 2];
  out.logLikelihood = best - l0;
  out.tau = bestTau;
  out.sd = std::sqrt(bestLambda * bestS2);
  out.whiteSd = std::sqrt((1.0 - bestLambda) * bestS2);
  out.found = out.logLikelihood >= kFoundLogLikelihood && bestLambda > 0.0 &&
              bestLambda * bestS2 >= kMinCorrelatedShare * (1.0 - bestLambda) * bestS2;
  if (!out.found) out.sd = 0.0, out.tau = 0.0, out.whiteSd = std::sqrt(zz / M);
  return out;
}

}  // namespace carom
