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

}  // namespace carom
