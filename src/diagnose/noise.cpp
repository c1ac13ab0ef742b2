#include "carom/diagnose/noise.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace carom {
namespace {
constexpr double kMedianChi2 = 0.45494;  // median of chi^2 with one degree of freedom

// squared standardised residuals r^2 / (1 - h) of the centre sample of every 5-sample window
void residuals(const Track& tr, double maxWindow, std::vector<double>& out) {
  const auto& s = tr.samples;
  for (size_t i = 2; i + 2 < s.size(); ++i) {
    if (s[i + 2].t - s[i - 2].t > maxWindow) continue;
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
  if (r.size() < 6) return e;
  auto mid = r.begin() + long(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  e.sigma = std::sqrt(*mid / kMedianChi2);
  e.rms = std::sqrt(2.0) * e.sigma;
  return e;
}
}  // namespace

NoiseEstimate estimateNoise(const Track& track, double maxWindow) {
  std::vector<double> r;
  residuals(track, maxWindow, r);
  return fromResiduals(r);
}

NoiseEstimate estimateNoise(const Measurement& m, double maxWindow) {
  std::vector<double> r;
  for (const Track& t : m.tracks) residuals(t, maxWindow, r);
  return fromResiduals(r);
}

}  // namespace carom
