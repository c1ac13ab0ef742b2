// The exact invariant check (invariants.h): per-window parabolas, quartics of ball-ball
// distance, energy at both limits of every segment start.
#include "carom/stress/invariants.h"

#include <cmath>
#include <vector>

#include "carom/physics/motion.h"
#include "carom/physics/roots.h"

namespace carom {
namespace {
// one ball's segments as windows [t0, t1] with constant acceleration
struct Window {
  double t0, t1;
  BallState s;
  Vec2 a;
};

std::vector<Window> windows(const Model& m, const Simulation& shot, int i) {
  std::vector<Window> out;
  const auto& path = shot.paths[size_t(i)];
  for (size_t k = 0; k < path.size(); ++k) {
    double t1 = k + 1 < path.size() ? path[k + 1].t0 : shot.restTime;
    t1 = std::min(t1, path[k].t0 + phaseDuration(m, path[k].s));
    t1 = std::max(t1, path[k].t0);
    out.push_back({path[k].t0, t1, path[k].s, centreAcceleration(m, path[k].s)});
  }
  return out;
}

bool finite(const BallState& b) { return b.p.allFinite() && b.v.allFinite() && b.w.allFinite(); }

// the state of a window at absolute time t
BallState stateIn(const Model& m, const Window& w, double t) { return advance(m, w.s, t - w.t0); }

}  // namespace

double totalEnergy(const Model& model, const State& s) {
  double e = 0.0;
  for (const BallState& b : s.balls) e += kineticEnergy(b, model.ball.m, model.ball.inertia());
  return e;
}

StressOutcome checkShotExact(const Model& m, const Simulation& shot) {
  StressOutcome o;
  o.warnings = shot.final.warnings;
  o.events = int(shot.events.size());
  o.ended = shot.final.warnings.eventCap == 0 && shot.final.warnings.timeCap == 0;
  for (const BallState& b : shot.final.balls) o.ended = o.ended && b.phase == Phase::Stationary;
  const int n = int(shot.paths.size());
  if (n == 0) return o;
  const double R = m.ball.R, L = m.table.length, W = m.table.width;
  std::vector<std::vector<Window>> win(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) win[size_t(i)] = windows(m, shot, i);

  // non-finite numbers and cushions: per window, each coordinate is a parabola
  for (const auto& ws : win) {
    for (const Window& w : ws) {
      if (!finite(w.s) || !std::isfinite(w.t1)) {
        o.nonFinite = true;
        continue;
      }
      const double h = w.t1 - w.t0;
      for (int ax = 0; ax < 2; ++ax) {
        const double x0 = w.s.p[ax], v = w.s.v[ax], a = w.a[ax];
        double lo = x0, hi = x0;
        auto at = [&](double t) { return x0 + v * t + 0.5 * a * t * t; };
        for (double t : {h, (a != 0.0) ? -v / a : -1.0}) {
          if (t < 0.0 || t > h) continue;
          lo = std::min(lo, at(t));
          hi = std::max(hi, at(t));
        }
        const double lim = ax == 0 ? L : W;
        o.maxOffTable = std::max({o.maxOffTable, R - lo, hi - (lim - R)});
      }
    }
  }

  // ball-ball: on each common window the squared distance is a quartic; its minimum lies at an
  // end or at a root of its derivative
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const auto &wi = win[size_t(i)], &wj = win[size_t(j)];
      size_t a = 0, b = 0;
      while (a < wi.size() && b < wj.size()) {
        const double t0 = std::max(wi[a].t0, wj[b].t0);
        const double t1 = std::min(wi[a].t1, wj[b].t1);
        if (t1 >= t0 && finite(wi[a].s) && finite(wj[b].s)) {
          const BallState si = stateIn(m, wi[a], t0), sj = stateIn(m, wj[b], t0);
          const Vec2 d = sj.p - si.p, dv = sj.v - si.v, da = wj[b].a - wi[a].a;
          const double dq[4] = {2.0 * d.dot(dv), 2.0 * (dv.squaredNorm() + d.dot(da)), 3.0 * dv.dot(da),
                                0.5 * da.squaredNorm() * 2.0};
          double ts[5] = {0.0, t1 - t0};
          int nt = 2 + polyRootsIn(dq, 3, 0.0, t1 - t0, ts + 2);
          for (int k = 0; k < nt; ++k) {
            const double t = ts[k];
            const double dist = (d + dv * t + 0.5 * da * t * t).norm();
            o.maxOverlap = std::max(o.maxOverlap, 2.0 * R - dist);
          }
        }
        // step the window that ends first
        if (wi[a].t1 < wj[b].t1) ++a;
        else if (wj[b].t1 < wi[a].t1) ++b;
        else ++a, ++b;
      }
    }
  }

  // energy: every phase dissipates, so the total can only rise at an event; compare the left
  // and right limits at every segment start, in time order
  std::vector<double> times;
  for (const auto& ws : win)
    for (const Window& w : ws) times.push_back(w.t0);
  times.push_back(shot.restTime);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  // cursors into each ball's windows (times only grow): left = last window starting before t,
  // right = last window starting at or before t
  std::vector<size_t> curL(size_t(n), 0), curR(size_t(n), 0);
  auto energyAt = [&](double t, bool left) {
    double e = 0.0;
    for (size_t i = 0; i < win.size(); ++i) {
      const auto& ws = win[i];
      size_t& k = left ? curL[i] : curR[i];
      while (k + 1 < ws.size() && (left ? ws[k + 1].t0 < t : ws[k + 1].t0 <= t)) ++k;
      BallState s = stateIn(m, ws[k], std::min(t, ws[k].t1));
      e += kineticEnergy(s, m.ball.m, m.ball.inertia());
    }
    return e;
  };
  double prev = energyAt(times.front(), false);
  for (size_t k = 1; k < times.size(); ++k) {
    const double l = energyAt(times[k], true), r = energyAt(times[k], false);
    if (!std::isfinite(l) || !std::isfinite(r)) {
      o.nonFinite = true;
      continue;
    }
    o.maxEnergyGain = std::max({o.maxEnergyGain, l - prev, r - l});
    prev = r;
  }
  for (const BallState& b : shot.final.balls) o.nonFinite = o.nonFinite || !finite(b);
  return o;
}

}  // namespace carom
