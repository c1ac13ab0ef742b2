#include "carom/physics/shot_log.h"

namespace carom {

void logEvent(Simulation& shot, const Table& table, double t, EventType type, int ball, int other, const Vec2& p,
              double speed, Cushion c) {
  Event e;
  e.t = t;
  e.type = type;
  e.ball = ball;
  e.other = other;
  e.p = p;
  e.speed = speed;
  e.cushion = c;
  if (type == EventType::BallCushion) e.diamond = table.diamond(c, p);
  shot.events.push_back(e);
}

void recordSegment(Simulation& shot, int i, double t, const BallState& b) {
  auto& path = shot.paths[size_t(i)];
  if (!path.empty() && path.back().t0 == t) path.back().s = b;
  else path.push_back({t, b});
}

}  // namespace carom
