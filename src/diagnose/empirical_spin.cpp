// The incoming spin at each measured cushion contact (empirical.h), from the fitted strike.
//
// The tracks show the centre only. Reading every contact with rolling spin and no side spin
// biases what the contact says: a ball leaving a cushion carries the side spin the rail's
// friction gave it, and slides until the cloth turns it back to rolling, so at the next cushion
// Han's law with a rolling ball in needs a different e and mu to give the measured rebound
// (+0.11 in e at a side spin of 18 rad/s on the synthetic shots of the tests).
//
// So each ball's spin is carried along its own measured contacts, in time order, starting from
// the scene's strike (or, on request, one fitted to the shot; a ball not struck starts at rest):
//  - between contacts the model's cloth moves the ball (Han Eq. 6-8, closed form: motion.h);
//  - at a contact the carried state is put onto the measured incoming velocity: its spin beyond
//    rolling (the slip, turned with the direction of motion) and its side spin are kept;
//  - a cushion contact then gets that spin as its incoming spin (the model's prediction and the
//    inverted e and mu use it), and the ball leaves with the spin Han's law gives with that
//    contact's own inverted e and mu (the pair that reproduces the measured rebound), put onto
//    the measured outgoing velocity; where the contact was not measured, the model's law;
//  - a ball-ball contact gets each ball's carried spin as its incoming spin (the model's throw and
//    the inverted mu_ball use them), leaves with the spins ball_friction_constant gives with
//    that contact's inverted mu_ball (the friction that throws the object ball also changes
//    both spins; Han Eq. 9-11, frictionless, would leave them unchanged) and the measured outgoing
//    velocity replaces the centre's; where it was not measured the ball's chain stops there and
//    its later contacts keep rolling spin.
// Failure modes: a contact detectEvents missed is not applied (the chain runs through it); a
// wrong side spin at the start is carried on, because each contact's e and mu are inverted with
// it and then give it back (a fitted strike's side spin is often wrong: with a cushion law off
// the data the fit trades side spin for the rebounds, and e and side spin trade at each contact).
#include <algorithm>
#include <cmath>

#include "carom/physics/contact.h"
#include "carom/physics/impact.h"
#include "carom/physics/motion.h"
#include "diagnose/empirical_common.h"

namespace carom {
const char* spinSourceName(SpinSource s) {
  switch (s) {
    case SpinSource::Rolling: return "rolling";
    case SpinSource::SceneStrike: return "scene_strike";
    case SpinSource::FittedStrike: return "fitted_strike";
  }
  return "rolling";
}
}  // namespace carom

namespace carom::empirical {
namespace {
// the ball after dt seconds of the model's cloth motion alone (no cushions, no other balls)
BallState coast(const Model& model, BallState b, double dt) {
  // each pass ends a phase (slide, roll, spin): a handful at most
  for (int pass = 0; pass < 8 && dt > 0.0 && b.phase != Phase::Stationary; ++pass) {
    const double d = phaseDuration(model, b);
    if (dt <= d) return advance(model, b, dt);
    b = advance(model, b, d);
    endPhase(model, b);
    dt -= d;
  }
  return b;
}

Vec3 rollingSpin(const Vec2& v, double R) {
  Vec3 w = Vec3::Zero();
  setRollingSpin(w, v, R);
  return w;
}

// b's spin put onto the velocity v: rolling for v, plus b's spin beyond rolling turned by the
// angle from b.v to v (the slip keeps its angle to the motion), side spin unchanged
Vec3 transferSpin(const BallState& b, const Vec2& v, double R) {
  Vec3 dev = b.w - rollingSpin(b.v, R);
  if (b.v.norm() > 1e-6 && v.norm() > 1e-6) {
    const double a = std::atan2(b.v.x() * v.y() - b.v.y() * v.x(), b.v.dot(v));
    const double c = std::cos(a), s = std::sin(a);
    dev = Vec3(c * dev.x() - s * dev.y(), s * dev.x() + c * dev.y(), dev.z());
  }
  return rollingSpin(v, R) + dev;
}

// the ball leaving cushion contact k, which it reached in state `here`
BallState leaveCushion(const Model& model, const MeasuredCushionContact& k, BallState here) {
  if (!k.in.ok || !k.out.ok) {
    resolveCushionContact(model, here, k.cushion);
    return here;
  }
  BallState b = here;
  b.v = k.in.v;
  b.w = k.wIn;
  if (std::isfinite(k.e) && std::isfinite(k.mu)) {
    hanCushionImpact(model.ball, model.params.eps, k.e, k.mu, b.v, b.w, cushionNormal(k.cushion));
  } else {
    classify(model, b);
    resolveCushionContact(model, b, k.cushion);
  }
  b.w = transferSpin(b, k.out.v, model.ball.R);
  b.v = k.out.v;
  classify(model, b);
  return b;
}

// the ball (`striker` or the object of k) leaving ball contact k with spin as the friction k
// measures gives it (ball_friction_constant, mu = k.mu; unchanged when k has no mu), turned onto
// its measured outgoing velocity; `here` is its state at the contact with its incoming spin
BallState leaveBall(const Model& model, BallContact& k, bool striker, BallState here) {
  const Law* law = findLaw("ball_friction_constant");
  const SideVelocity& out = striker ? k.strikerOut : k.objectOut;
  if (!law || !k.strikerIn.ok || !k.objectIn.ok || !out.ok) return here;
  predictBallContact(model, k);  // mu_ball with the spins known so far
  const Vec2 d = k.pObject - k.pStriker;
  if (!std::isfinite(k.mu) || !(d.norm() > 1e-6)) return here;
  BallState b1, b2;
  b1.p = k.pStriker, b1.v = k.strikerIn.v, b1.w = k.strikerW;
  b2.p = k.pStriker + 2.0 * model.ball.R * d.normalized(), b2.v = k.objectIn.v, b2.w = k.objectW;
  classify(model, b1);
  classify(model, b2);
  double mu = k.mu;
  law->ballBall(model.ball, model.params, &mu, b1, b2);
  BallState b = here;
  const BallState& after = striker ? b1 : b2;
  b.v = after.v, b.w = after.w;
  b.w = transferSpin(b, out.v, model.ball.R);
  return b;
}

// one measured contact of a ball
struct Visit {
  double t;
  MeasuredCushionContact* cushion;  // or
  BallContact* ball;
};
}  // namespace

void carryStrikeSpin(const Model& model, const InitialFit& fit, const EmpiricalTuning& tu, ShotEmpirics& out) {
  if (!fit.ok) return;
  const double R = model.ball.R;
  for (size_t i = 0; i < fit.state.balls.size(); ++i) {
    const int ball = int(i);
    std::vector<Visit> visits;
    for (MeasuredCushionContact& k : out.cushions)
      if (k.ball == ball) visits.push_back({k.t, &k, nullptr});
    for (BallContact& k : out.balls)
      if (k.striker == ball || k.object == ball) visits.push_back({k.t, nullptr, &k});
    std::stable_sort(visits.begin(), visits.end(), [](const Visit& a, const Visit& b) { return a.t < b.t; });

    // the last known state and its measurement time: the struck ball from the strike, the
    // others at rest where the data start
    BallState s = fit.state.balls[i];
    if (ball != fit.ball) s.v = Vec2::Zero(), s.w = Vec3::Zero(), s.phase = Phase::Stationary;
    double t = fit.timeOffset;
    for (const Visit& v : visits) {
      const BallState here = coast(model, s, std::max(v.t - t, 0.0));
      if (v.cushion) {
        MeasuredCushionContact& k = *v.cushion;
        if (k.in.ok && k.out.ok) {
          k.wIn = transferSpin(here, k.in.v, R);
          k.spinFromStrike = true;
          predictCushionContact(model, k, tu);
        }
        s = leaveCushion(model, k, here);
      } else {
        BallContact& k = *v.ball;
        const bool striker = k.striker == ball;
        const SideVelocity& in = striker ? k.strikerIn : k.objectIn;
        const SideVelocity& after = striker ? k.strikerOut : k.objectOut;
        // the carried spin is this ball's incoming spin at the contact (the model's throw)
        if (in.ok) {
          (striker ? k.strikerW : k.objectW) = transferSpin(here, in.v, R);
          (striker ? k.strikerSpinCarried : k.objectSpinCarried) = true;
        }
        if (!after.ok) break;  // unknown from here on: rolling spin at the later contacts
        // the spins leave the contact as the ball friction the contact measures makes them
        // (ball_friction_constant with this contact's inverted mu_ball, both balls' spins as far
        // as they are known); frictionless (Han Eq. 9-11) they would go through unchanged, which
        // is wrong exactly when the throw being measured acts. The centre takes the measured velocity
        s = here;
        if (in.ok) s.w = transferSpin(here, in.v, R);
        s = leaveBall(model, k, striker, s);
        s.v = after.v;
        classify(model, s);
      }
      t = v.t;
    }
  }
  // the ball-ball contacts' throws with the carried spins
  for (BallContact& k : out.balls)
    if (k.strikerSpinCarried || k.objectSpinCarried) predictBallContact(model, k);
}

}  // namespace carom::empirical
