// Stage 2 of diagnose(): where the baseline leaves the data, and the character of the error
// there: each segment between events whose RMSE is above the divergence threshold, split along
// and across the simulated motion, its growth in time (a jump at the impact, flat, linear or
// quadratic), the share while sliding and where on the table the error sits.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/tuning.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/evolve.h"
#include "diagnose/diagnose_stages.h"

namespace carom::diagnosis {
namespace {

// along/cross split, growth and place of the error in each segment that leaves the floor
std::vector<Localized> localizeSegments(const Model& model, const Simulation& shot, const Comparison& c,
                                        const Measurement& m, double threshold) {
  std::vector<Localized> out;
  for (const SegmentErrors& sg : c.segments) {
    if (sg.samples < 4 || sg.rmse <= threshold) continue;
    const BallErrors* be = nullptr;
    for (const BallErrors& b : c.balls)
      if (b.ball == c.ids[size_t(sg.ball)]) be = &b;
    const Track* tr = be ? m.find(be->ball) : nullptr;
    if (!be || !tr) continue;
    Localized L;
    L.ball = be->ball;
    L.from = sg.from;
    L.to = sg.to;
    L.t0 = sg.t0;
    L.t1 = sg.t1;
    L.rmse = sg.rmse;
    double sa = 0, sc = 0, ss = 0, sAll = 0, wsum = 0;
    Vec2 cen = Vec2::Zero();
    std::vector<double> tau, err;
    for (size_t k = 0; k < be->t.size(); ++k) {
      const double t = be->t[k];
      if (t < sg.t0 || t > sg.t1) continue;
      const BallState s = shot.stateAt(model, sg.ball, t - c.timeOffset);
      const Vec2 e = be->sim[k] - tr->positionAt(t);  // simulated minus measured
      const Vec2 dir = s.v.norm() > 1e-6 ? Vec2(s.v.normalized()) : Vec2(1.0, 0.0);
      const double along = e.dot(dir), cross = dir.x() * e.y() - dir.y() * e.x();
      sa += along * along;
      sc += cross * cross;
      sAll += e.squaredNorm();
      if (s.phase == Phase::Sliding) ss += e.squaredNorm();
      cen += e.norm() * be->sim[k];
      wsum += e.norm();
      tau.push_back(t - sg.t0);
      err.push_back(e.norm());
    }
    const int n = int(tau.size());
    if (n < 4) continue;
    L.alongRms = std::sqrt(sa / n);
    L.crossRms = std::sqrt(sc / n);
    L.slidingShare = sAll > 0 ? ss / sAll : 0.0;
    L.centroid = wsum > 0 ? Vec2(cen / wsum) : Vec2::Zero();
    // growth: the error at the start against its rise; linear against quadratic least squares
    Eigen::MatrixXd A1(n, 2), A2(n, 3);
    Eigen::VectorXd y(n);
    for (int k = 0; k < n; ++k) {
      const double tk = tau[size_t(k)];
      A1(k, 0) = 1, A1(k, 1) = tk;
      A2(k, 0) = 1, A2(k, 1) = tk, A2(k, 2) = tk * tk;
      y[k] = err[size_t(k)];
    }
    const Eigen::VectorXd c1 = A1.colPivHouseholderQr().solve(y), c2 = A2.colPivHouseholderQr().solve(y);
    const double r1 = (A1 * c1 - y).squaredNorm(), r2 = (A2 * c2 - y).squaredNorm();
    const double rise = std::abs(c1[1]) * (tau.back() - tau.front());
    if (c1[0] > 2.0 * threshold && rise < 0.5 * c1[0]) L.growth = "jump at the impact";
    else if (rise < threshold) L.growth = "flat";
    else if (r2 < 0.7 * r1 && c2[2] > 0) L.growth = "quadratic";
    else L.growth = "linear";
    char b[500];
    std::snprintf(b, sizeof b,
                  "%s, %s -> %s (t = %.2f-%.2f s): RMSE %.1f mm (%s: along %.1f, across %.1f mm), %s%s, "
                  "centred near (%.2f, %.2f) m",
                  L.ball.c_str(), L.from.c_str(), L.to.c_str(), L.t0, L.t1, L.rmse * 1e3,
                  L.alongRms > 2.0 * L.crossRms       ? "along-track"
                      : L.crossRms > 2.0 * L.alongRms ? "cross-track"
                                                      : "mixed",
                  L.alongRms * 1e3, L.crossRms * 1e3, L.growth.c_str(),
                  L.slidingShare > 0.8 ? ", only while sliding" : "", L.centroid.x(), L.centroid.y());
    L.character = b;
    out.push_back(L);
  }
  return out;
}

}  // namespace

void localize(Context& c) {
  const double floor = kDiagnoseTuning.floorFactor * c.floor;
  // the scene's own strike, where it gives one, as `carom compare` reads the shot: a strike
  // refitted to the whole track absorbs some of the physics error and moves where it shows
  const Scene* sc = c.opt.scene;
  bool sceneMoves = sc && sc->strike;
  if (sc && !sceneMoves)
    for (const BallState& b : sc->initial.balls) sceneMoves = sceneMoves || b.v.norm() > 0.0 || b.w.norm() > 0.0;
  if (sceneMoves) {
    Scene own = *sc;
    own.model = c.d.baselineModel;
    const CompareRun run = compareScene(own, c.shot.measured);
    c.d.firstDivergence = run.comparison.firstDivergence;
    c.d.localization = localizeSegments(own.model, run.shot, run.comparison, c.shot.measured,
                                        std::max(run.comparison.threshold, floor));
    c.d.localizedOnScene = true;
    c.d.localizedOn = "the scene's own strike, as carom compare reads it";
    return;
  }
  const InitialFit& f = c.base.cases[0].initial;
  const Simulation s = simulateStruck(c.d.baselineModel, f.state, f.ball);
  CompareOptions co;
  co.timeOffset = f.timeOffset;
  const Comparison cmp = compareShot(c.d.baselineModel, s, c.shot.measured, co);
  c.d.firstDivergence = cmp.firstDivergence;
  c.d.localization = localizeSegments(c.d.baselineModel, s, cmp, c.shot.measured, std::max(cmp.threshold, floor));
  c.d.localizedOn =
      "the baseline with its strike refitted to the whole track (the scene gives no strike), which can absorb "
      "part of the error and move where it shows";
}

}  // namespace carom::diagnosis
