// Ball-ball impact with friction at the contact point ("throw" and spin transfer), shared by
// ball_friction_constant and ball_friction_alciatore (docs/laws.md).
//
// Two equal balls touch at the equator: n = horizontal unit vector from ball 1 to ball 2,
// contact offsets r1 = R n, r2 = -R n. With the relative velocity of the contact points
// v_c = v1 + w1 x r1 - v2 - w2 x r2, the normal approach is c0 = v_c . n (the spin terms are
// normal to n) and the slip s0 = v_c - c0 n (3-D: spins about horizontal axes give it a
// vertical part). The normal impulse is Han's Eq. 11, Pn = (1 + e) c0 m / 2. A tangential
// impulse J_t on ball 1 at r1 (and -J_t on ball 2 at r2) changes each contact point's velocity by
// (1/m + R^2/I) J_t = 7/(2m) J_t, so the slip changes by 2 x 7/(2m) J_t = (7/m) J_t: the slip
// stops when Pt = m |s0| / 7 (sticking), which needs mu Pn >= m |s0| / 7; otherwise Pt = mu Pn
// (sliding throughout). As at the cushion (docs/conventions.md §3), the cloth cancels the vertical part of the
// impulse on each ball, not its moment.
#pragma once
#include <algorithm>
#include <cmath>

#include "carom/physics/model.h"
#include "carom/physics/state.h"

namespace carom::laws {

// What a frictional ball-ball impact did.
struct BallFrictionInfo {
  double c0 = 0.0;        // normal approach speed, m/s
  double slip = 0.0;      // |s0|, relative tangential speed of the contact points, m/s
  double mu = 0.0;        // friction used, -
  double Pn = 0.0;        // normal impulse, N s (Han Eq. 11)
  double Pt = 0.0;        // tangential impulse, N s
  bool sticking = false;  // the slip stopped during the impact
};

// Replaces v, w of both balls (b1 at b1.p touching b2 at b2.p). `mu(slip)` gives the friction
// coefficient for the initial relative tangential speed (m/s). Does nothing when the balls are
// not approaching.
template <class MuFn>
BallFrictionInfo frictionalBallBall(const BallSpec& ball, double e, MuFn mu, BallState& b1, BallState& b2) {
  BallFrictionInfo info;
  const Vec2 d = b2.p - b1.p;
  const double dn = d.norm();
  if (!(dn > 0.0)) return info;
  const double m = ball.m, I = ball.inertia(), R = ball.R;
  const Vec3 n = lift(d / dn);
  const Vec3 r1 = R * n, r2 = -R * n;

  // normal approach and slip of the contact points
  const Vec3 vc = lift(b1.v) + b1.w.cross(r1) - lift(b2.v) - b2.w.cross(r2);
  info.c0 = vc.dot(n);
  if (info.c0 <= 0.0) return info;
  const Vec3 s0 = vc - info.c0 * n;
  info.slip = s0.norm();

  // Han Eq. 11 normal impulse; friction stops the slip or slides throughout
  info.mu = std::max(mu(info.slip), 0.0);
  info.Pn = 0.5 * (1.0 + e) * info.c0 * m;
  const double PtStick = m * info.slip / 7.0;
  info.sticking = info.mu * info.Pn >= PtStick;
  info.Pt = info.sticking ? PtStick : info.mu * info.Pn;
  Vec3 J = -info.Pn * n;  // on ball 1; ball 2 gets -J
  if (info.slip > 0.0) J -= info.Pt * s0 / info.slip;

  // the cloth cancels the vertical part of J on each ball, not its moment
  b1.v += xy(J) / m;
  b1.w += r1.cross(J) / I;
  b2.v -= xy(J) / m;
  b2.w += r2.cross(-J) / I;
  return info;
}

}  // namespace carom::laws
