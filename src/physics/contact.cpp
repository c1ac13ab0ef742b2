#include "carom/physics/contact.h"

#include <cmath>

#include "carom/physics/motion.h"

namespace carom {
namespace {
// apply the whole remaining cloth impulse of a sliding ball at once: v -> v - (2/7) u
void rollNow(const Model& model, BallState& b) {
  if (b.phase != Phase::Sliding) return;
  b.v -= 2.0 / 7.0 * slip(b, model.ball.R);
  setRollingSpin(b.w, b.v, model.ball.R);
  classify(model, b);
}
}  // namespace

double resolveCushionContact(const Model& model, BallState& b, Cushion c) {
  const ActiveLaw& law = model.impactLaw(LawKind::CushionImpact);
  return resolveCushionImpact(*law.law, law.params.data(), law.data.get(), model.ball, model.params, cushionNormal(c),
                              b);
}

double resolveCushionImpact(const Law& law, const double* p, const void* data, const BallSpec& ball,
                            const PhysicsParams& base, const Vec2& n, BallState& b) {
  const double vn = b.v.dot(n);
  law.cushion(ball, base, p, data, n, b);
  // docs/conventions.md §3: a centre still moving into the cushion keeps no normal speed
  if (b.v.dot(n) > 0.0) b.v -= b.v.dot(n) * n;
  // a ball left on the nose line with its cloth slip pushing into the cushion would press
  // into it without end: the rail takes the spin that drives it there (docs/physics.md)
  if (std::abs(b.v.dot(n)) < 1e-12 && slip(b, ball.R).dot(n) < 0.0) {
    const Vec3 tAxis = Vec3::UnitZ().cross(lift(n));
    b.w -= b.w.dot(tAxis) * tAxis;
  }
  classify(ball.R, b);
  return vn;
}

BallContactOutcome resolveBallContact(const Model& model, BallState& b1, BallState& b2, const Vec2& a1,
                                      const Vec2& a2) {
  const Vec2 nrm = (b2.p - b1.p).normalized();
  BallContactOutcome out;
  // striker: the larger approach speed along the line of centres
  out.firstStrikes = b1.v.dot(nrm) >= -b2.v.dot(nrm);
  out.approach = (b1.v - b2.v).dot(nrm);
  // the part of each acceleration that is not the cloth's (motion effects of the general
  // evolver); it stays the same through the impact
  const Vec2 extra1 = a1 - centreAcceleration(model, b1), extra2 = a2 - centreAcceleration(model, b2);
  const ActiveLaw& law = model.impactLaw(LawKind::BallImpact);
  law.law->ballBall(model.ball, model.params, law.params.data(), b1, b2);
  classify(model, b1);
  classify(model, b2);
  // relative normal acceleration after the impact, > 0 when it drives the balls together
  auto closing = [&] {
    return (centreAcceleration(model, b1) + extra1 - centreAcceleration(model, b2) - extra2).dot(nrm);
  };
  // a push (docs/physics.md): a contact closing at under 1 mm/s whose cloth forces drive the
  // balls together again would repeat in ever shorter bounces (inelastic collapse). Its limit is
  // taken at once: both balls rolling, with the normal parts of their rolling velocities
  // averaged (the cloth leaves each ball's rolling velocity v - (2/7) u unchanged, an impulse
  // along n changes it by 5/7 of dv, so the bounces only share out its normal parts)
  if (out.approach < kPushSpeed && closing() > 0.0) {
    rollNow(model, b1);
    rollNow(model, b2);
    const double mean = 0.5 * (b1.v + b2.v).dot(nrm);
    b1.v += (mean - b1.v.dot(nrm)) * nrm;
    b2.v += (mean - b2.v.dot(nrm)) * nrm;
    classify(model, b1);
    classify(model, b2);
    // rolling resistance along two different directions can still press the pair together:
    // when the relative motion cannot open the gap (|dv|^2 < 2R x closing acceleration, the
    // second derivative of the squared distance), the pair rolls on as one body
    const Vec2 dv = b2.v - b1.v;
    if (closing() > 0.0 && dv.squaredNorm() < 2.0 * model.ball.R * closing()) {
      const Vec2 v = 0.5 * (b1.v + b2.v);
      b1.v = b2.v = v;
      for (BallState* b : {&b1, &b2}) {
        setRollingSpin(b->w, b->v, model.ball.R);
        classify(model, *b);
      }
    }
  }
  return out;
}

}  // namespace carom
