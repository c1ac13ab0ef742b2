#include "carom/physics/motion.h"

#include <cmath>
#include <limits>

#include "carom/physics/events.h"

namespace carom {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-9;  // m/s and rad/s below which a motion counts as stopped

// wz after dt under the constant-rate spin friction (docs/conventions.md §2); reaching zero is not an event
double decaySpin(double wz, double rate, double dt) {
  double mag = std::abs(wz) - rate * dt;
  return mag > 0.0 ? std::copysign(mag, wz) : 0.0;
}
}  // namespace

Vec2 centreAcceleration(const Model& model, const BallState& b) {
  switch (b.phase) {
    case Phase::Sliding: {
      // Han Eq. 6: Coulomb friction opposite the (constant) slip direction
      Vec2 u = slip(b, model.ball.R);
      double n = u.norm();
      return n > 0.0 ? Vec2(-model.slideDecel() * u / n) : Vec2::Zero();
    }
    case Phase::Rolling: {
      // Han Eq. 7/8: rolling resistance along -v
      double s = b.v.norm();
      return s > 0.0 ? Vec2(-model.rollDecel() * b.v / s) : Vec2::Zero();
    }
    case Phase::Spinning:
    case Phase::Stationary: return Vec2::Zero();
  }
  return Vec2::Zero();
}

double phaseDuration(const Model& model, const BallState& b) {
  switch (b.phase) {
    case Phase::Sliding: {
      // |u| falls at (7/2) mu g: time to roll 2|u0| / (7 mu g)
      double k = model.slideDecel();
      return k > 0.0 ? 2.0 * slip(b, model.ball.R).norm() / (7.0 * k) : kInf;
    }
    case Phase::Rolling: {
      double k = model.rollDecel();
      return k > 0.0 ? b.v.norm() / k : kInf;
    }
    case Phase::Spinning: {
      double k = model.spinDecel();
      return k > 0.0 ? std::abs(b.w.z()) / k : kInf;
    }
    case Phase::Stationary: return kInf;
  }
  return kInf;
}

BallState advance(const Model& model, const BallState& b, double dt) {
  BallState out = b;
  if (dt <= 0.0) return out;
  const double R = model.ball.R;
  out.w.z() = decaySpin(b.w.z(), model.spinDecel(), dt);
  switch (b.phase) {
    case Phase::Sliding: {
      Vec2 u = slip(b, R);
      double n = u.norm();
      if (n == 0.0) break;
      Vec2 uh = u / n;
      double k = model.slideDecel();
      Vec2 a = -k * uh;
      out.p = b.p + b.v * dt + 0.5 * a * dt * dt;
      out.v = b.v + a * dt;
      // Han Eq. 6: the friction torque R x f turns w_xy at (5/2) mu g / R
      const double kw = model.slideSpinDecel();
      out.w.x() = b.w.x() - kw * uh.y() * dt;
      out.w.y() = b.w.y() + kw * uh.x() * dt;
      break;
    }
    case Phase::Rolling: {
      double s = b.v.norm();
      if (s == 0.0) break;
      Vec2 vh = b.v / s;
      double k = model.rollDecel();
      Vec2 a = -k * vh;
      out.p = b.p + b.v * dt + 0.5 * a * dt * dt;
      out.v = b.v + a * dt;
      // w_xy stays that of rolling without slip: u = 0
      setRollingSpin(out.w, out.v, R);
      break;
    }
    case Phase::Spinning:
    case Phase::Stationary: break;
  }
  return out;
}

Phase classify(const Model& model, BallState& b) { return classify(model.ball.R, b); }

Phase classify(double R, BallState& b) {
  const Vec2 u = slip(b, R);
  if (u.norm() > kTol) return b.phase = Phase::Sliding;
  // no slip: snap to exact rolling the way the cloth would, with the remaining friction impulse
  // (v -= (2/7) u, then w_xy from v); setting w_xy from v alone could add energy
  b.v -= 2.0 / 7.0 * u;
  setRollingSpin(b.w, b.v, R);
  if (b.v.norm() > kTol) return b.phase = Phase::Rolling;
  b.v.setZero();
  b.w.x() = b.w.y() = 0.0;
  if (std::abs(b.w.z()) > kTol) return b.phase = Phase::Spinning;
  b.w.z() = 0.0;
  return b.phase = Phase::Stationary;
}

EventType endPhase(const Model& model, BallState& b) {
  const Phase before = b.phase;
  switch (before) {
    case Phase::Sliding:  // zero slip: rolling, or at rest if v vanished at the same instant
      setRollingSpin(b.w, b.v, model.ball.R);
      break;
    case Phase::Rolling:  // at rest: no speed and no roll (a curved stop may leave some of both)
      b.v.setZero();
      b.w.x() = b.w.y() = 0.0;
      break;
    case Phase::Spinning: b.w.z() = 0.0; break;
    case Phase::Stationary: break;
  }
  switch (classify(model, b)) {
    case Phase::Sliding:
    case Phase::Rolling: return EventType::SlideToRoll;
    case Phase::Spinning: return EventType::RollToSpin;
    case Phase::Stationary: return before == Phase::Spinning ? EventType::SpinStop : EventType::Stop;
  }
  return EventType::Stop;
}

}  // namespace carom
