// Ball-ball impact with Coulomb friction of constant mu at the contact: throw and spin transfer
// (Alciatore TP; derivation in ball_friction.h and docs/laws.md)
#include "carom/physics/law.h"
#include "physics/laws/ball_friction.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"mu_ball", 0.06, "-", 0.0, 0.3, "ball-ball friction", 0.0},
};

void apply(const BallSpec& ball, const PhysicsParams& base, const double* p, BallState& b1, BallState& b2) {
  const double mu = p[0];
  frictionalBallBall(
      ball, base.e_ball, [mu](double) { return mu; }, b1, b2);
}
}  // namespace

extern const Law ball_friction_constant{
    .name = "ball_friction_constant",
    .summary = "ball-ball friction, constant mu_ball: throw and spin transfer",
    .kind = LawKind::BallImpact,
    .params = kParams,
    .source = "Alciatore, TP A-14 (ball-ball friction) and TP A-27 (throw); Han Eq. 11 normal impulse",
    .ballBall = apply};
}  // namespace carom::laws
