// Impact laws of the baseline model: ball-ball (Han Eq. 9-11) and ball-cushion (Han Eq. 12-27).
#pragma once
#include "carom/physics/model.h"
#include "carom/physics/state.h"

namespace carom {

// Han Eq. 26: rail restitution from the normal approach speed vn (m/s), clamped to [0, 1].
double hanRailRestitution(double vn);
// Han Eq. 27: rail friction from the incidence angle from the normal (rad), clamped to >= 0.
double hanRailFriction(double incidence);
// The law a NaN rail constant stands for (baseline_param_list.inc .nanLaw) at an impact whose
// centre approaches with normal speed vn and tangential speed vt (m/s): Eq. 26 of vn, Eq. 27 of
// the incidence atan2(vt, vn); NaN for HanRailLaw::None.
double hanRailLaw(HanRailLaw law, double vn, double vt);

// What a cushion impact did, for logs and tests.
struct CushionImpactInfo {
  double e = 0.0;         // restitution used
  double mu = 0.0;        // friction used
  double Pn = 0.0;        // normal impulse, N s (Han Eq. 17)
  double Pt = 0.0;        // tangential impulse, N s (Han Eq. 18/19)
  bool sticking = false;  // slip stopped during the impact (CASE 1-1)
  bool plastic = false;   // approach below 1 mm/s: no rebound (docs/conventions.md §3)
};

// Han's 3-D frictional cushion impact in the vector form of docs/conventions.md §3. n = horizontal unit
// vector from the centre towards the cushion; v, w of `b` are replaced by the post-impact
// values. Does nothing when the contact point is not approaching (c0 <= 0).
CushionImpactInfo hanCushionImpact(const Model& model, BallState& b, const Vec2& n);

// The same law on bare velocities (used by `carom law` and tests).
CushionImpactInfo hanCushionImpact(const BallSpec& ball, double eps, double eRail, double muRail, Vec2& v, Vec3& w,
                                   const Vec2& n);

// Frictionless ball-ball impact along the line of centres (Han Eq. 11), equal masses.
// Spins are unchanged. Returns the normal approach speed (m/s).
double hanBallBallImpact(double e, const Vec2& p1, Vec2& v1, const Vec2& p2, Vec2& v2);

}  // namespace carom
