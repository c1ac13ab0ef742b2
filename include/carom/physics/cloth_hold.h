// What the cloth and the cushions do with a push (docs/physics.md, "The general evolver at low
// speed and against a cushion"). Motion effects (a slope above all) push a ball where the
// baseline never does; three rules keep such a push from stalling an evolver:
//  - leaning on a cushion: a ball that reaches a cushion slower than leanSpeed while the push
//    presses it on gets a plastic contact, and from then on the cushion carries the normal part
//    of its acceleration (a frictionless support) until the push turns away or the ball moves
//    off; without it a ball rolled onto a cushion by a slope bounces ever lower and ever faster
//    (a Zeno sequence);
//  - coming to rest: a rolling ball that the cloth will hold stops once it is slower than
//    stopSpeed; its direction turns towards the push ever faster as the speed vanishes, so the
//    speed never passes through zero along one direction;
//  - holding: a ball at rest stays at rest while the push is below M_R / R (Han Eq. 8, the
//    rolling resistance moment over the lever arm R; docs/conventions.md §4), and is released
//    only by a push above it by a relative margin, so a push at the threshold cannot start and
//    stop a ball at one instant for ever.
#pragma once
#include <algorithm>

#include "carom/core/vec.h"
#include "carom/physics/cushion_geometry.h"
#include "carom/physics/state.h"

namespace carom {

// The constants of the three rules, each with the reason for its value.
struct ClothHoldRules {
  double leanSpeed = 5e-4;    // m/s: slower cushion approaches under a push are plastic (the
                              // skipped bounce would be shorter than about 1 um)
  double leanRebound = 1e-6;  // m/s: an impact leaving less rebound than this under a push leans
  double stopSpeed = 1e-6;    // m/s: a held rolling ball this slow is at rest (it rolls < 1 nm on)
  double holdMargin = 1e-9;   // relative margin of the push over M_R / R that releases a ball, so
                              // a push at the threshold cannot start and stop it for ever
};
inline constexpr ClothHoldRules kClothHold;

// The cushions a ball leans on, as bits of Cushion.
inline unsigned cushionBit(Cushion c) { return 1u << int(c); }

// What of a push, velocity or acceleration a (any unit) the cushions a ball leans on leave: they
// carry the part against them.
inline Vec2 carried(Vec2 a, unsigned leanOn) {
  if (!leanOn) return a;
  for (Cushion c : kCushions)
    if (leanOn & cushionBit(c)) a -= std::max(0.0, a.dot(noseNormal(c))) * noseNormal(c);
  return a;
}

// The cloth holds a resting ball of radius R (m) against the horizontal push F (N) while F, less
// what the cushions it leans on carry, stays below M_R / R (M_R in N m, Han Eq. 8).
inline bool clothHolds(const Vec2& F, unsigned leanOn, double M_R, double R) {
  const double holdForce = M_R / R;
  return carried(F, leanOn).norm() <= (1.0 + kClothHold.holdMargin) * holdForce;
}

// A ball at rest or spinning in place that the cloth does not hold starts to roll; a resting
// ball with side spin spins. held() says whether the cloth holds it (asked only of such a ball).
template <class Held>
void releaseIfPushed(BallState& b, Held&& held) {
  if ((b.phase == Phase::Stationary || b.phase == Phase::Spinning) && !held()) b.phase = Phase::Rolling;
  if (b.phase == Phase::Stationary && b.w.z() != 0.0) b.phase = Phase::Spinning;
}

// A ball reaching a cushion at normal speed vn (m/s) while its acceleration along the cushion
// normal is aN (m/s^2, > 0 towards the cushion) leans on it with no impact: too slow to bounce.
inline bool leansOnArrival(double vn, double aN) { return vn < kClothHold.leanSpeed && aN > 0.0; }

// After an impact that leaves the normal velocity vn (m/s, < 0 away from the cushion) under a
// push aN (m/s^2) still pressing on: (almost) no rebound, so it leans.
inline bool leansAfterImpact(double vn, double aN) { return vn > -kClothHold.leanRebound && aN > 0.0; }

// A ball leaning on a cushion leaves it once its acceleration without the support, aFree
// (m/s^2), turns away or it moves off (v, m/s).
inline bool leavesCushion(const Vec2& aFree, const Vec2& v, Cushion c) {
  return aFree.dot(noseNormal(c)) < 0.0 || v.dot(noseNormal(c)) < 0.0;
}

}  // namespace carom
