// The motion field (empirical.h): residual accelerations of rolling balls over the table.
//
// The binned field is the mean residual of the rolling windows (empirical_motion.cpp) per bin:
// a map, coarse because an acceleration read from a short stretch of track is noisy.
// The uniform part and the hotspots come from the rolling runs as a whole. Each run's
// quadratic (a rolling ball's exact path, Han Eq. 7) has a constant acceleration: its residual
// against the model's rolling deceleration, weighted by its variance, averaged over runs, is the
// uniform part (a bed slope; a rolling ball feels 5/7 of g sin(slope)).
// A local force is sought as the pull of a Gaussian dip (or the push of a bump):
//   a(p) = A g(p; c, s),  g = (c - p) / s exp(1/2 - |p - c|^2 / (2 s^2))   (peak A at |p - c| = s).
// Along a run's fitted path it adds a displacement d(t) (g integrated twice in time), linear in
// A. Each run's own quadratic absorbs whatever part of d is a quadratic (and with it any uniform
// force), so the evidence is d's remainder d_perp after projecting out the quadratic, held
// against the run's residuals r_perp: over all runs, A = sum <r_perp, d_perp> / sum |d_perp|^2
// with standard error sigma / sqrt(sum |d_perp|^2) (the matched filter on the positions
// themselves; sigma the per-axis scatter of the residuals, at least the noise). The largest
// |A| / se over a grid of centres and widths is a hotspot when above `hotspotZ`; its
// displacement is taken off every run and the search repeats (matching pursuit).
// Failure modes: a hotspot no ball rolled through is invisible; two hotspots closer than their
// width merge into one; a speed-dependent deceleration the model lacks leaves residuals along
// busy paths that the filter may read as weak hotspots (hence the high threshold).
#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>

#include <Eigen/Dense>

#include "carom/diagnose/empirical.h"

namespace carom {
namespace {
Vec2 kernel(const Vec2& p, const Vec2& c, double s) {
  const Vec2 d = c - p;
  const double q = d.squaredNorm() / (2.0 * s * s);
  return q > 12.0 ? Vec2::Zero() : Vec2(d / s * std::exp(0.5 - q));
}

// a rolling run prepared for the filter
struct FilterRun {
  std::vector<double> tau;  // sample times from t0, s
  Eigen::MatrixXd Q;        // n x 3 orthonormal basis of (1, tau, tau^2 / 2)
  Eigen::MatrixXd r;        // n x 2 residuals, the quadratic and the hotspots so far taken off
  Vec2 p, v, a;             // the fitted path
  Vec2 lo, hi;              // bounding box of the path, m
  Vec2 a0, b;               // the fitted path's first and last position, m
  double bend = 0.0;        // largest distance of the fitted path from that segment, m
};

FilterRun prepare(const RollingRun& rr) {
  FilterRun f;
  const Eigen::Index n = Eigen::Index(rr.samples.size());
  Eigen::MatrixXd B(n, 3), P(n, 2);
  f.lo = Vec2(1e9, 1e9), f.hi = Vec2(-1e9, -1e9);
  for (Eigen::Index i = 0; i < n; ++i) {
    const TrackSample& s = rr.samples[size_t(i)];
    const double tau = s.t - rr.t0;
    f.tau.push_back(tau);
    B(i, 0) = 1.0, B(i, 1) = tau, B(i, 2) = 0.5 * tau * tau;
    P(i, 0) = s.p.x(), P(i, 1) = s.p.y();
    f.lo = f.lo.cwiseMin(s.p), f.hi = f.hi.cwiseMax(s.p);
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(B);
  f.Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, 3);
  f.r = P - f.Q * (f.Q.transpose() * P);
  f.p = rr.p, f.v = rr.v, f.a = rr.a;
  const double T = f.tau.back();
  f.a0 = f.p, f.b = f.p + f.v * T + 0.5 * f.a * T * T;
  // a constant acceleration across the motion bends the path by at most |a_perp| T^2 / 8
  f.bend = 0.125 * f.a.norm() * T * T;
  return f;
}

// the displacement the kernel (c, s) adds along the run's path, with its quadratic part taken off
Eigen::MatrixXd displacement(const FilterRun& f, const Vec2& c, double s) {
  const Eigen::Index n = Eigen::Index(f.tau.size());
  Eigen::MatrixXd d(n, 2);
  Vec2 x = Vec2::Zero(), u = Vec2::Zero();
  auto at = [&](double t) { return kernel(f.p + f.v * t + 0.5 * f.a * t * t, c, s); };
  d(0, 0) = 0.0, d(0, 1) = 0.0;
  Vec2 g0 = at(f.tau[0]);
  for (Eigen::Index i = 1; i < n; ++i) {
    // trapezoid steps of at most 10 ms between samples
    const double t0 = f.tau[size_t(i - 1)], t1 = f.tau[size_t(i)];
    const int m = std::max(1, int(std::ceil((t1 - t0) / 0.01)));
    const double h = (t1 - t0) / m;
    for (int k = 1; k <= m; ++k) {
      const Vec2 g1 = at(t0 + k * h);
      const Vec2 u1 = u + 0.5 * h * (g0 + g1);
      x += 0.5 * h * (u + u1);
      u = u1, g0 = g1;
    }
    d(i, 0) = x.x(), d(i, 1) = x.y();
  }
  return d - f.Q * (f.Q.transpose() * d);
}

// the search leaves out the kernel's tail beyond 2.5 s of the centre (under a fifth of its peak
// there, and falling as exp(-r^2 / 2 s^2)); a rolling run's path is a straight segment (from its
// first to its last fitted position, bent by at most `bend`): a run reaches c when the segment
// passes within 2.5 s of it
bool reaches(const FilterRun& f, const Vec2& c, double s) {
  const double m = 2.5 * s;
  if (!(c.x() > f.lo.x() - m && c.x() < f.hi.x() + m && c.y() > f.lo.y() - m && c.y() < f.hi.y() + m)) return false;
  const Vec2 ab = f.b - f.a0, ac = c - f.a0;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp(ac.dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (ac - u * ab).norm() < m + f.bend;
}

struct Response {
  double A = 0.0, den = 0.0;
  int runs = 0;
};

Response respond(const std::vector<FilterRun>& runs, const Vec2& c, double s) {
  Response out;
  double num = 0.0;
  for (const FilterRun& f : runs) {
    if (!reaches(f, c, s)) continue;
    const Eigen::MatrixXd d = displacement(f, c, s);
    const double dd = d.squaredNorm();
    if (!(dd > 0.0)) continue;
    num += (d.array() * f.r.array()).sum();
    out.den += dd;
    ++out.runs;
  }
  out.A = out.den > 0.0 ? num / out.den : 0.0;
  return out;
}

double residualScale(const std::vector<FilterRun>& runs, double floor) {
  double ss = 0.0;
  size_t n = 0;
  for (const FilterRun& f : runs) ss += f.r.squaredNorm(), n += size_t(f.r.rows());
  // the quadratic took 3 numbers per axis of each run
  const double dof = double(2 * n) - 6.0 * double(runs.size());
  return std::max(dof > 0 ? std::sqrt(ss / dof) : 0.0, floor);
}
}  // namespace

MotionField motionField(const std::vector<ShotEmpirics>& shots, const Model& model, const EmpiricalTuning& tu) {
  MotionField f;
  const double L = model.table.length, W = model.table.width;

  // the binned map of the rolling windows
  f.binW = L / tu.binsX, f.binH = W / tu.binsY;
  f.bins.resize(size_t(tu.binsX * tu.binsY));
  for (int j = 0; j < tu.binsY; ++j)
    for (int i = 0; i < tu.binsX; ++i) {
      FieldBin& b = f.bins[size_t(j * tu.binsX + i)];
      b.x = (i + 0.5) * f.binW, b.y = (j + 0.5) * f.binH;
    }
  for (const ShotEmpirics& s : shots)
    for (const RollingWindow& rw : s.windows) {
      const int i = std::clamp(int(rw.p.x() / f.binW), 0, tu.binsX - 1);
      const int j = std::clamp(int(rw.p.y() / f.binH), 0, tu.binsY - 1);
      FieldBin& b = f.bins[size_t(j * tu.binsX + i)];
      b.a += rw.residual;
      ++b.samples;
      ++f.windows;
    }
  for (FieldBin& b : f.bins)
    if (b.samples > 0) b.a /= double(b.samples);

  // the uniform part: the runs' residual accelerations, inverse-variance weighted, with the
  // weights' scale taken from their scatter when that is larger (model errors)
  std::vector<const RollingRun*> rr;
  double noise = 0.0;
  for (const ShotEmpirics& s : shots) {
    noise = std::max(noise, s.sigma);
    for (const RollingRun& r : s.rolling) rr.push_back(&r);
  }
  f.runs = int(rr.size());
  if (rr.empty()) return f;
  double sw = 0.0, chi = 0.0;
  Vec2 sum = Vec2::Zero();
  for (const RollingRun* r : rr) {
    const double w = 1.0 / std::max(r->sigmaA * r->sigmaA, 1e-10);
    sum += w * r->residual, sw += w;
  }
  f.uniform = sum / sw;
  for (const RollingRun* r : rr)
    chi += (r->residual - f.uniform).squaredNorm() / std::max(r->sigmaA * r->sigmaA, 1e-10);
  const double scale = std::max(1.0, std::sqrt(chi / std::max(2.0 * double(rr.size()) - 2.0, 1.0)));
  const double se = scale / std::sqrt(sw);
  f.uniformSigma = Vec2(se, se);
  f.slopeX = 1.4 * f.uniform.x() / model.params.g;
  f.slopeY = 1.4 * f.uniform.y() / model.params.g;
  f.slopeSigma = 1.4 * se / model.params.g;

  // hotspots: matching pursuit with the matched filter on the runs' positions
  std::vector<FilterRun> runs;
  for (const RollingRun* r : rr) runs.push_back(prepare(*r));
  for (int found = 0; found < tu.maxHotspots; ++found) {
    const double sigma = residualScale(runs, noise);
    Hotspot best;
    double bestZ = 0.0;
    Response bestR;
    auto consider = [&](const Vec2& c, double s) {
      const Response q = respond(runs, c, s);
      if (q.runs < 2 || !(q.den > 0.0)) return;
      const double z = q.A * std::sqrt(q.den) / sigma;
      if (std::abs(z) > std::abs(bestZ)) {
        bestZ = z, bestR = q;
        best.x = c.x(), best.y = c.y(), best.scale = s;
      }
    };
    // a coarse grid per width (two threads share the rows; each keeps its own best, merged in a
    // fixed order so the result does not depend on timing), then the best centre refined
    const double m = tu.hotspotMargin;
    for (double s : tu.hotspotScales) {
      const double step = s / 3.0;
      std::vector<double> rows;
      for (double cy = m; cy <= W - m; cy += step) rows.push_back(cy);
      struct Best {
        double z = 0.0, x = 0.0, y = 0.0;
        Response r;
      };
      auto scan = [&](size_t first, Best& out) {
        for (size_t i = first; i < rows.size(); i += 2)
          for (double cx = m; cx <= L - m; cx += step) {
            const Response q = respond(runs, Vec2(cx, rows[i]), s);
            if (q.runs < 2 || !(q.den > 0.0)) continue;
            const double z = q.A * std::sqrt(q.den) / sigma;
            if (std::abs(z) > std::abs(out.z)) out = {z, cx, rows[i], q};
          }
      };
      Best b0, b1;
      std::thread other(scan, size_t(1), std::ref(b1));
      scan(0, b0);
      other.join();
      for (const Best& b : {b0, b1})
        if (std::abs(b.z) > std::abs(bestZ)) {
          bestZ = b.z, bestR = b.r;
          best.x = b.x, best.y = b.y, best.scale = s;
        }
    }
    if (std::abs(bestZ) < tu.hotspotZ) break;
    const double s = best.scale;
    const Vec2 c0(best.x, best.y);
    for (double dy = -s / 3.0; dy <= s / 3.0 + 1e-9; dy += tu.hotspotStep)
      for (double dx = -s / 3.0; dx <= s / 3.0 + 1e-9; dx += tu.hotspotStep) {
        const Vec2 c = c0 + Vec2(dx, dy);
        if (c.x() >= m && c.x() <= L - m && c.y() >= m && c.y() <= W - m) consider(c, s);
      }
    best.z = std::abs(bestZ);
    best.magnitude = std::abs(bestR.A);
    best.dip = bestR.A > 0.0;
    best.runs = bestR.runs;
    best.depth = 7.0 * best.magnitude * best.scale * std::exp(0.5) / (5.0 * model.params.g);
    f.hotspots.push_back(best);
    // take its displacement off every run it reaches
    for (FilterRun& fr : runs)
      if (reaches(fr, Vec2(best.x, best.y), best.scale))
        fr.r -= bestR.A * displacement(fr, Vec2(best.x, best.y), best.scale);
  }
  f.positionRms = residualScale(runs, 0.0);
  return f;
}

}  // namespace carom
