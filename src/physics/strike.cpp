// The cue strike as an instantaneous impulse along the cue axis (docs/cue-strike.md).
//
// The tip touches the ball at r = R (side * s + height * z - sqrt(1 - side^2 - height^2) d),
// with d the horizontal aim, s = d x z the player's right and z up. The impulse P acts along the
// cue f = cos(elev) d - sin(elev) z. The ball gets v = P f_xy / m (the cloth takes the vertical
// part, as at a cushion) and w = r x (P f) / I. With a cue speed V0 the impulse follows from a
// point collision of the cue (mass M) with the ball's effective mass along f:
// P = (1 + e_tip) V0 / (1/M + 1/m + |r x f|^2 / I).
#include "carom/physics/strike.h"

#include <cmath>
#include <numbers>

#include "carom/core/error.h"
#include "carom/physics/motion.h"

namespace carom {

bool cuePointOffset(const std::string& name, double& side, double& height) {
  const double a = 0.5, d = 0.5 * std::numbers::sqrt2 / 2.0;  // 0.5 R on the axes and at 45 deg
  struct Point {
    const char* name;
    double side, height;
  };
  static const Point kPoints[] = {{"C", 0, 0},  {"R", a, 0},   {"L", -a, 0},  {"F", 0, a},   {"D", 0, -a},
                                  {"RF", d, d}, {"LF", -d, d}, {"RD", d, -d}, {"LD", -d, -d}};
  for (const Point& p : kPoints)
    if (name == p.name) {
      side = p.side;
      height = p.height;
      return true;
    }
  return false;
}

void applyStrike(const Model& model, const Strike& st, State& state, const std::string& where) {
  const double R = model.ball.R, m = model.ball.m, I = model.ball.inertia();
  const double rr = st.side * st.side + st.height * st.height;
  if (!(rr < 1.0)) throw InputError(where, "tip offset (side, height) lies outside the ball");
  if (st.elevationDeg < 0.0 || st.elevationDeg >= 90.0)
    throw InputError(where + ".elevation_deg", "cue elevation must be in [0, 90) degrees");
  const double aim = st.aimDeg * std::numbers::pi / 180.0;
  const double elev = st.elevationDeg * std::numbers::pi / 180.0;
  const Vec3 d(std::cos(aim), std::sin(aim), 0.0);
  const Vec3 z = Vec3::UnitZ();
  const Vec3 s = d.cross(z);  // the player's right
  const Vec3 r = R * (st.side * s + st.height * z - std::sqrt(1.0 - rr) * d);
  const Vec3 f = std::cos(elev) * d - std::sin(elev) * z;

  double P = 0.0;
  if (st.speed) P = m * *st.speed / std::cos(elev);
  else if (st.impulse) P = *st.impulse;
  else if (st.cueSpeed) {
    const double M = model.params.cue_mass;
    P = (1.0 + model.params.e_tip) * *st.cueSpeed / (1.0 / M + 1.0 / m + r.cross(f).squaredNorm() / I);
  }
  if (!(P >= 0.0) || !std::isfinite(P)) throw InputError(where, "strike speed must be a finite number >= 0");

  BallState& b = state.balls[size_t(st.ball)];
  b.v = xy(P * f) / m;
  b.w = r.cross(P * f) / I;
  for (const ActiveLaw& law : model.laws)
    if (law.law->kind == LawKind::CueStrike) law.law->shot(model, st, law.params.data(), b);
  classify(model, b);
}

}  // namespace carom
