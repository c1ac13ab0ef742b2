// The mutable part of a simulation: balls, time, warning counters (STYLE §1).
#pragma once
#include <string>
#include <vector>

#include "carom/core/vec.h"

namespace carom {

// Motion phase of a ball on the cloth (docs/conventions.md §2).
enum class Phase { Sliding, Rolling, Spinning, Stationary };
const char* phaseName(Phase p);  // "sliding", "rolling", "spinning", "stationary"

// One ball. p, v in the table plane; w = angular velocity (rad/s) in the table frame.
struct BallState {
  Vec2 p = Vec2::Zero();      // centre position, m
  Vec2 v = Vec2::Zero();      // centre velocity, m/s
  Vec3 w = Vec3::Zero();      // angular velocity, rad/s
  Quat q = Quat::Identity();  // orientation, body -> table (for drawing markings)
  Phase phase = Phase::Stationary;
};

// Counted numerical trouble (MuJoCo-style): a shot still returns a result.
struct Warnings {
  int eventCap = 0;      // the event cap stopped the shot
  int timeCap = 0;       // the time cap stopped the shot (a ball never came to rest)
  int nonFinite = 0;     // a NaN or infinity appeared
  int overlapFixed = 0;  // a contact was found already overlapping by more than 1e-9 m
  int total() const { return eventCap + timeCap + nonFinite + overlapFixed; }
};

struct State {
  double t = 0.0;                // time, s
  std::vector<std::string> ids;  // ball ids, one per ball
  std::vector<BallState> balls;  // same order as ids
  Warnings warnings;

  int indexOf(const std::string& id) const;  // -1 when absent
};

// Slip velocity of the cloth contact point, u = (vx - R wy, vy + R wx) (Han Eq. 3).
inline Vec2 slip(const BallState& b, double R) { return {b.v.x() - R * b.w.y(), b.v.y() + R * b.w.x()}; }

// The rolling constraint u = 0 (Han Eq. 3): sets w_x, w_y to z x v / R, the spin of a ball of
// radius R (m) rolling without slip at v (m/s); w_z is left as it is. The same map takes a centre
// acceleration to the spin acceleration of a ball that keeps rolling.
inline void setRollingSpin(Vec3& w, const Vec2& v, double R) {
  w.x() = -v.y() / R;
  w.y() = v.x() / R;
}

// Kinetic energy of one ball (translation + rotation), J.
double kineticEnergy(const BallState& b, double m, double I);

}  // namespace carom
