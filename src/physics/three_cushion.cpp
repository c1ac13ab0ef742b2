#include "carom/physics/three_cushion.h"

#include <algorithm>

namespace carom {

std::string ThreeCushionReading::cushionSequence() const {
  std::string s;
  for (const auto& c : cushions) {
    if (!s.empty()) s += ",";
    s += cushionName(c.cushion);
  }
  return s;
}

ThreeCushionReading readThreeCushion(const Model& model, const Shot& shot, int cueBall) {
  ThreeCushionReading r;
  r.cueBall = cueBall;
  const int nObject = int(shot.ids.size()) - 1;
  for (const Event& e : shot.events) {
    if (e.type == EventType::BallCushion && e.ball == cueBall) {
      r.cushions.push_back({e.t, e.cushion, e.p, model.table.alongRail(e.cushion, e.p),
                            model.table.diamond(e.cushion, e.p)});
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
  r.cushionsBeforeSecond = int(std::count_if(r.cushions.begin(), r.cushions.end(),
                                             [&](const CushionContact& c) { return c.t < tSecond; }));
  r.scored = nObject >= 2 && r.ballsHit.size() >= 2 && r.cushionsBeforeSecond >= 3;
  return r;
}

}  // namespace carom
