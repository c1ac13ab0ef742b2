// Free motion between contacts (empirical.h, stage 2).
//
// A ball's track is cut into runs at its contacts (and at gaps of more than three spacings: a
// ball at rest leaves none), each trimmed by `runGuard` at both ends. A run starts sliding (after
// the strike or a contact) and then rolls (Han Eq. 6-8): the split is searched over the sample
// times of its first two seconds, with a free quadratic before the split (sliding: constant
// acceleration of magnitude mu g along -u) and, after it, a quadratic whose acceleration has the
// model's rolling deceleration as a prior; the split with the least residual plus the BIC price
// of the sliding part's six numbers wins (none: the run rolls throughout). The sliding part gives
// the slide-to-roll time, the cloth's deceleration and the initial slip |u0| = 7/2 |dv|.
// The rolling part is covered by windows of about `windowDistance` metres (overlapping by half),
// each a free quadratic: its acceleration, minus the model's rolling deceleration, is the
// residual the motion field bins.
// Failure modes: a slide-to-roll split within a few samples of a contact is not resolved (the
// run then reads as rolling); a ball rolling slower than `minSpeed` gives no windows.
#include <algorithm>
#include <cmath>

#include "carom/diagnose/empirical.h"
#include "carom/physics/motion.h"
#include "diagnose/empirical_common.h"
#include "diagnose/local_fit.h"

namespace carom::empirical {
namespace {
double rss(const std::vector<TrackSample>& s, size_t a, size_t b, const LocalFit& f, double tRef) {
  double ss = 0.0;
  for (size_t i = a; i < b; ++i) {
    const double tau = s[i].t - tRef;
    ss += (s[i].p - (f.p + f.v * tau + 0.5 * f.a * tau * tau)).squaredNorm();
  }
  return ss;
}

// the rolling model's acceleration for a velocity (the model's cloth, Han Eq. 7)
Vec2 rollingAccel(const Model& model, const Vec2& v) {
  BallState b;
  b.v = v;
  setRollingSpin(b.w, v, model.ball.R);
  b.phase = v.norm() > 0 ? Phase::Rolling : Phase::Stationary;
  return centreAcceleration(model, b);
}

// one run: its sliding part and the windows of its rolling part
void measureRun(std::vector<TrackSample> s, int ball, const Model& model, double sigma, const EmpiricalTuning& tu,
                ShotEmpirics& out) {
  // a ball at rest at either end (before its strike, after it stopped) is no part of the run
  const double still = 4.0 * sigma + 0.002;
  size_t first = 0, last = s.size();
  while (first + 1 < last && (s[first + 1].p - s.front().p).norm() < still) ++first;
  while (last > first + 1 && (s[last - 2].p - s.back().p).norm() < still) --last;
  s = std::vector<TrackSample>(s.begin() + long(first), s.begin() + long(last));
  const size_t n = s.size();
  if (n < size_t(2 * tu.minWindowSamples)) return;
  const double s2 = std::max(sigma, 2e-4) * std::max(sigma, 2e-4);
  const double dRoll = model.rollDecel();
  auto sub = [&](size_t a, size_t b) { return std::vector<TrackSample>(s.begin() + long(a), s.begin() + long(b)); };
  // rolling fit of [a, n): the model's deceleration along the run as a prior
  auto rollFit = [&](size_t a, double& cost) {
    const auto part = sub(a, n);
    const double tRef = part.front().t;
    const Vec2 dir = part.back().p - part.front().p;
    const Vec2 prior = dir.norm() > 1e-6 ? Vec2(-dRoll * dir.normalized()) : Vec2::Zero();
    const LocalFit f = fitLocal(part, tRef, sigma, prior, 0.05);
    cost = f.ok ? rss(part, 0, part.size(), f, tRef) : 1e300;
    return f;
  };

  // the split between sliding and rolling
  double bestCost = 0.0;
  rollFit(0, bestCost);
  bestCost /= s2;
  size_t split = 0;
  const double penalty = 6.0 * std::log(double(2 * n));
  for (size_t j = 4; j + 4 <= n && s[j].t - s[0].t < 2.0; ++j) {
    const auto slide = sub(0, j);
    const LocalFit fs = fitLocal(slide, slide.front().t, sigma, Vec2::Zero(), INFINITY);
    if (!fs.ok) continue;
    double cr = 0.0;
    rollFit(j, cr);
    const double c = (rss(slide, 0, slide.size(), fs, slide.front().t) + cr) / s2 + penalty;
    if (c < bestCost) bestCost = c, split = j;
  }
  FreeRun run;
  run.shot = out.name;
  run.ball = ball;
  run.t0 = s.front().t, run.t1 = s.back().t;
  if (split > 0) {
    const auto slide = sub(0, split);
    const LocalFit fs = fitLocal(slide, slide.front().t, sigma, Vec2::Zero(), INFINITY);
    run.sliding = true;
    // the split lies between the last sliding and the first rolling sample
    run.slideTime = 0.5 * (s[split - 1].t + s[split].t) - s.front().t;
    run.slideDecel = fs.a.norm();
    run.slip0 = 3.5 * run.slideDecel * run.slideTime;
  }
  out.runs.push_back(run);

  // the rolling part as a whole
  {
    const auto part = sub(split, n);
    if (part.size() >= size_t(tu.minWindowSamples) && part.back().t - part.front().t >= tu.minRollingRun) {
      const LocalFit fr = fitLocal(part, part.front().t, sigma, Vec2::Zero(), INFINITY);
      const double tMid = 0.5 * (part.back().t - part.front().t);
      const Vec2 vMid = fr.v + fr.a * tMid;
      if (fr.ok && vMid.norm() >= tu.minSpeed && (fr.v + fr.a * 2.0 * tMid).dot(fr.v) > 0.0) {
        RollingRun rr;
        rr.shot = out.name;
        rr.ball = ball;
        rr.samples = part;
        rr.t0 = part.front().t;
        rr.p = fr.p, rr.v = fr.v, rr.a = fr.a;
        rr.residual = fr.a - rollingAccel(model, vMid);
        rr.sigmaA = fr.sigmaA;
        out.rolling.push_back(std::move(rr));
      }
    }
  }

  // windows over the rolling part, each a free quadratic
  double t = s[split].t;
  const double tEnd = s.back().t;
  while (t < tEnd) {
    // the window's length from the local speed
    const auto it = std::lower_bound(s.begin(), s.end(), t, [](const TrackSample& a, double x) { return a.t < x; });
    const size_t i = size_t(it - s.begin());
    const size_t j = std::min(i + 3, n - 1);
    const double vEst = j > i ? (s[j].p - s[i].p).norm() / std::max(s[j].t - s[i].t, 1e-6) : 0.0;
    if (vEst < tu.minSpeed) break;  // too slow from here on: the ball is stopping
    const double W = std::clamp(tu.windowDistance / vEst, tu.minWindow, tu.maxWindow);
    if (t + W > tEnd) break;
    const double tc = t + 0.5 * W;
    std::vector<TrackSample> win;
    for (size_t k = i; k < n && s[k].t <= t + W; ++k) win.push_back(s[k]);
    t += 0.5 * W;
    if (int(win.size()) < tu.minWindowSamples || win.back().t - win.front().t < 0.8 * W) continue;
    const LocalFit fw = fitLocal(win, tc, sigma, Vec2::Zero(), INFINITY);
    if (!fw.ok || fw.v.norm() < tu.minSpeed) continue;
    RollingWindow rw;
    rw.shot = out.name;
    rw.ball = ball;
    rw.t = tc;
    rw.p = fw.p, rw.v = fw.v, rw.a = fw.a;
    rw.residual = fw.a - rollingAccel(model, fw.v);
    rw.sigmaA = fw.sigmaA;
    out.windows.push_back(rw);
  }
}
}  // namespace

void measureFreeMotion(const Track& tr, int ball, const std::vector<Event>& all, const Model& model, double sigma,
                       const EmpiricalTuning& tu, ShotEmpirics& out) {
  const auto& s = tr.samples;
  if (s.size() < 4) return;
  // cut times: the ball's contacts
  std::vector<double> cuts;
  for (const Event& e : all)
    if (e.ball == ball || e.other == ball) cuts.push_back(e.t);
  std::sort(cuts.begin(), cuts.end());
  const double spacing = medianSpacing(tr);
  // walk the samples, closing a run at a cut or a gap
  std::vector<TrackSample> run;
  size_t c = 0;
  while (c < cuts.size() && cuts[c] < s.front().t) ++c;
  double runStart = -1e300;
  auto close = [&](double runEnd) {
    std::vector<TrackSample> kept;
    for (const TrackSample& x : run)
      if (x.t >= runStart + tu.runGuard && x.t <= runEnd - tu.runGuard) kept.push_back(x);
    measureRun(kept, ball, model, sigma, tu, out);
    run.clear();
  };
  for (size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && s[i].t - s[i - 1].t > 3.0 * spacing) {
      close(1e300);
      runStart = -1e300;
    }
    while (c < cuts.size() && cuts[c] <= s[i].t) {
      close(cuts[c]);
      runStart = cuts[c];
      ++c;
    }
    run.push_back(s[i]);
  }
  close(1e300);
}

}  // namespace carom::empirical
