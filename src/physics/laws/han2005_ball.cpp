// Han's ball-ball impact (Eq. 9-11): frictionless, restitution physics.params e_ball along the
// line of centres, spins unchanged. The default ball-ball law (law.h defaultLaw).
#include "carom/physics/impact.h"
#include "carom/physics/law.h"

namespace carom::laws {
namespace {
void apply(const BallSpec&, const PhysicsParams& base, const double*, BallState& b1, BallState& b2) {
  hanBallBallImpact(base.e_ball, b1.p, b1.v, b2.p, b2.v);
}
}  // namespace

extern const Law han2005_ball{.name = "han2005_ball",
                              .summary = "Han's frictionless ball-ball impact (the default ball-ball law)",
                              .kind = LawKind::BallImpact,
                              .params = {},
                              .source = "Han (2005) Eq. 9-11 (physics.params e_ball)",
                              .ballBall = apply,
                              .candidate = false};
}  // namespace carom::laws
