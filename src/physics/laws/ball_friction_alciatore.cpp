// Ball-ball impact with friction mu(v) = a + b exp(-c v) of the relative tangential speed v at the
// contact: Alciatore's fit to measured throw (TP A-14); impulses as in ball_friction.h
#include <cmath>

#include "carom/physics/law.h"
#include "physics/laws/ball_friction.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"a", 9.951e-3, "-", 0.0, 0.2, "friction at high slip speed"},
    {"b", 0.108, "-", 0.0, 0.5, "extra friction at low slip speed"},
    {"c", 1.088, "s/m", 0.0, 10.0, "decay rate of the extra friction with slip speed"},
};

void apply(const BallSpec& ball, const PhysicsParams& base, const double* p, BallState& b1, BallState& b2) {
  const double a = p[0], b = p[1], c = p[2];
  frictionalBallBall(
      ball, base.e_ball, [=](double vRel) { return a + b * std::exp(-c * vRel); }, b1, b2);
}
}  // namespace

extern const Law ball_friction_alciatore{
    .name = "ball_friction_alciatore",
    .summary = "ball-ball friction mu(v) = a + b exp(-c v) of the contact slip speed",
    .kind = LawKind::BallImpact,
    .params = kParams,
    .source = "Alciatore, TP A-14 (mu fit a = 9.951e-3, b = 0.108, c = 1.088 s/m) and TP A-27",
    .ballBall = apply};
}  // namespace carom::laws
