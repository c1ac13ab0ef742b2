#include "carom/physics/invariants.h"

#include <algorithm>
#include <cmath>

#include "carom/physics/motion.h"

namespace carom {
namespace {
struct Sampler {
  const Model& model;
  const Shot& shot;
  InvariantReport& rep;
  double lastEnergy = INFINITY;

  BallState before(int i, double t) const { return shot.stateBefore(model, i, t); }

  void check(const std::vector<BallState>& balls) {
    const double R = model.ball.R, L = model.table.length, W = model.table.width;
    double energy = 0.0;
    for (size_t i = 0; i < balls.size(); ++i) {
      const BallState& b = balls[i];
      if (!b.p.allFinite() || !b.v.allFinite() || !b.w.allFinite()) { ++rep.nonFinite; continue; }
      energy += kineticEnergy(b, model.ball.m, model.ball.inertia());
      double off = std::max({R - b.p.x(), b.p.x() - (L - R), R - b.p.y(), b.p.y() - (W - R), 0.0});
      rep.maxOffTable = std::max(rep.maxOffTable, off);
      for (size_t j = 0; j < i; ++j)
        rep.maxOverlap = std::max(rep.maxOverlap, 2 * R - (b.p - balls[j].p).norm());
    }
    if (energy > lastEnergy) rep.maxEnergyGain = std::max(rep.maxEnergyGain, energy - lastEnergy);
    lastEnergy = energy;
    ++rep.samples;
  }
};
}  // namespace

InvariantReport checkInvariants(const Model& model, const Shot& shot, double dt) {
  InvariantReport rep;
  if (shot.paths.empty()) return rep;
  Sampler s{model, shot, rep};
  const int n = int(shot.paths.size());
  const double t0 = shot.startTime();
  // all times to look at: regular samples, and every event's left and right limits
  std::vector<std::pair<double, bool>> times;  // (t, left limit?)
  for (double t = t0; t < shot.restTime; t += dt) times.push_back({t, false});
  for (const Event& e : shot.events) times.push_back({e.t, true}), times.push_back({e.t, false});
  times.push_back({shot.restTime, false});
  std::sort(times.begin(), times.end(), [](auto& a, auto& b) {
    return a.first < b.first || (a.first == b.first && a.second && !b.second);
  });
  std::vector<BallState> balls(static_cast<size_t>(n));
  for (auto [t, left] : times) {
    for (int i = 0; i < n; ++i) balls[size_t(i)] = left ? s.before(i, t) : shot.stateAt(model, i, t);
    s.check(balls);
  }
  return rep;
}

}  // namespace carom
