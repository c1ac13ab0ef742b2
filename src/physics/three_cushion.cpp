#include "carom/physics/three_cushion.h"

#include <algorithm>
#include <cmath>

namespace carom {
namespace {
// Farthest the ball's centre comes away from the line it touched the rail on (through `touch`,
// the centre at the first contact) between t0 and t1: the path is read at every segment start
// and at 64 evenly spaced times per gap, which resolves a rebound's arc to well under a mm.
double farthestFromRail(const Model& model, const Simulation& shot, int ball, Cushion c, const Vec2& touch, double t0,
                        double t1) {
  const Vec2 n = cushionNormal(c);
  auto away = [&](double t) { return (touch - shot.stateAt(model, ball, t).p).dot(n); };
  double far = 0.0;
  constexpr int kSteps = 64;
  for (int k = 1; k < kSteps; ++k) far = std::max(far, away(t0 + (t1 - t0) * k / kSteps));
  if (size_t(ball) < shot.paths.size())
    for (const Segment& s : shot.paths[size_t(ball)])
      if (s.t0 > t0 && s.t0 < t1) far = std::max(far, away(s.t0));
  return far;
}

bool hasPath(const Simulation& shot, int ball) {
  const size_t b = size_t(ball);
  return (b < shot.paths.size() && !shot.paths[b].empty()) || (b < shot.knots.size() && !shot.knots[b].empty());
}
}  // namespace

std::string ThreeCushionReading::cushionSequence() const {
  std::string s;
  for (const auto& c : cushions) {
    if (!s.empty()) s += ",";
    s += cushionName(c.cushion);
  }
  return s;
}

ThreeCushionReading readThreeCushion(const Model& model, const Simulation& shot, int cueBall,
                                     const ThreeCushionRules& rules) {
  ThreeCushionReading r;
  r.cueBall = cueBall;
  const int nObject = int(shot.ids.size()) - 1;
  const bool paths = hasPath(shot, cueBall);
  for (const Event& e : shot.events) {
    if (e.type == EventType::BallCushion && e.ball == cueBall) {
      // a re-contact of the rail the ball never came away from is the same contact
      if (paths && !r.cushions.empty() && r.cushions.back().cushion == e.cushion) {
        const CushionContact& last = r.cushions.back();
        if (farthestFromRail(model, shot, cueBall, e.cushion, last.p, last.t, e.t) <= rules.railLeaveDistance) {
          ++r.mergedContacts;
          continue;
        }
      }
      r.cushions.push_back(
          {e.t, e.cushion, e.p, model.table.alongRail(e.cushion, e.p), model.table.diamond(e.cushion, e.p)});
    } else if (e.type == EventType::BallBall && (e.ball == cueBall || e.other == cueBall)) {
      int obj = e.ball == cueBall ? e.other : e.ball;
      if (std::find(r.ballsHit.begin(), r.ballsHit.end(), obj) == r.ballsHit.end()) {
        r.ballsHit.push_back(obj);
        r.ballsHitTimes.push_back(e.t);
      }
    }
  }
  // cushions before the second object ball (all of them when it was never reached)
  const size_t decisive = nObject >= 2 ? 1 : 0;  // the ball that completes the shot
  const double tSecond = r.ballsHit.size() > decisive ? r.ballsHitTimes[decisive] : 1e300;
  r.cushionsBeforeSecond =
      int(std::count_if(r.cushions.begin(), r.cushions.end(), [&](const CushionContact& c) { return c.t < tSecond; }));
  r.scored = nObject >= 2 && r.ballsHit.size() >= 2 && r.cushionsBeforeSecond >= 3;
  return r;
}

}  // namespace carom
