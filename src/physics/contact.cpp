#include "physics/contact.h"

#include <cmath>

#include "carom/physics/impact.h"
#include "carom/physics/motion.h"

namespace carom {
namespace {
// apply the whole remaining cloth impulse of a sliding ball at once: v -> v - (2/7) u
void rollNow(const Model& model, BallState& b) {
  if (b.phase != Phase::Sliding) return;
  b.v -= 2.0 / 7.0 * slip(b, model.ball.R);
  b.w.x() = -b.v.y() / model.ball.R;
  b.w.y() = b.v.x() / model.ball.R;
  classify(model, b);
}
}  // namespace

double resolveCushionContact(const Model& model, BallState& b, Cushion c) {
  const Vec2 nrm = cushionNormal(c);
  const double vn = b.v.dot(nrm);
  if (const ActiveLaw* law = model.activeImpact(LawKind::CushionImpact))
    law->law->cushion(model.ball, model.params, law->params.data(), nrm, b);
  else
    hanCushionImpact(model, b, nrm);
  // DESIGN §3: a centre still moving into the cushion keeps no normal speed
  if (b.v.dot(nrm) > 0.0) b.v -= b.v.dot(nrm) * nrm;
  // a ball left on the nose line with its cloth slip pushing into the cushion would press
  // into it without end: the rail takes the spin that drives it there (docs/physics.md)
  if (std::abs(b.v.dot(nrm)) < 1e-12 && slip(b, model.ball.R).dot(nrm) < 0.0) {
    const Vec3 tAxis = Vec3::UnitZ().cross(lift(nrm));
    b.w -= b.w.dot(tAxis) * tAxis;
  }
  classify(model, b);
  return vn;
}

BallContactOutcome resolveBallContact(const Model& model, BallState& b1, BallState& b2,
                                      const Vec2& a1, const Vec2& a2) {
  const Vec2 nrm = (b2.p - b1.p).normalized();
  BallContactOutcome out;
  // striker: the larger approach speed along the line of centres
  out.firstStrikes = b1.v.dot(nrm) >= -b2.v.dot(nrm);
  // a contact closing at under 1 mm/s is a push: the cloth would drive the balls together
  // again and again in ever shorter bounces (inelastic collapse); the ball whose slip drives
  // it into the other is brought to rolling at once instead (docs/physics.md)
  if ((b1.v - b2.v).dot(nrm) < 1e-3) {
    if (a1.dot(nrm) > 0.0) rollNow(model, b1);
    if (a2.dot(nrm) < 0.0) rollNow(model, b2);
  }
  out.approach = (b1.v - b2.v).dot(nrm);
  if (const ActiveLaw* law = model.activeImpact(LawKind::BallImpact))
    law->law->ballBall(model.ball, model.params, law->params.data(), b1, b2);
  else
    hanBallBallImpact(model.params.e_ball, b1.p, b1.v, b2.p, b2.v);
  classify(model, b1);
  classify(model, b2);
  return out;
}

}  // namespace carom
