#include "carom/physics/impact.h"

#include <algorithm>
#include <cmath>

#include "carom/physics/cushion_geometry.h"

namespace carom {

double hanRailRestitution(double vn) {
  // Han Eq. 26, with V the normal approach speed of the centre
  return std::clamp(0.39 + 0.257 * vn - 0.044 * vn * vn, 0.0, 1.0);
}

double hanRailFriction(double incidence) {
  // Han Eq. 27, incidence measured from the cushion normal
  return std::max(0.471 - 0.241 * incidence, 0.0);
}

double hanRailLaw(HanRailLaw law, double vn, double vt) {
  switch (law) {
    case HanRailLaw::Eq26: return hanRailRestitution(vn);
    case HanRailLaw::Eq27: return hanRailFriction(std::atan2(vt, std::max(vn, 0.0)));
    case HanRailLaw::None: break;
  }
  return NAN;
}

CushionImpactInfo hanCushionImpact(const BallSpec& ball, double eps, double eRail, double muRail, Vec2& v, Vec3& w,
                                   const Vec2& n2) {
  CushionImpactInfo info;
  const double R = ball.R, m = ball.m, I = ball.inertia();

  // contact point r = R (cos theta_a n + sin theta_a z), normal n_c = r / R (Han Fig. 5)
  const CushionContactPoint contact = cushionContactPoint(R, eps, n2);
  const Vec3& nc = contact.nc;
  const Vec3& r = contact.r;

  // Han Eq. 14: compression speed c0 and slip s0 of the contact point
  const Vec3 va = lift(v) + w.cross(r);
  const double c0 = va.dot(nc);
  if (c0 <= 0.0) return info;
  const Vec3 s0 = va - c0 * nc;
  const double slipSpeed = s0.norm();

  // Han Eq. 26 / 27 (or constants): e from the normal approach speed, mu from the incidence
  const double vn = v.dot(n2);
  const double vt = (v - vn * n2).norm();
  info.plastic = vn < 1e-3;  // docs/conventions.md §3: below 1 mm/s no rebound
  info.e = info.plastic ? 0.0 : (std::isnan(eRail) ? hanRailRestitution(vn) : eRail);
  info.mu = std::isnan(muRail) ? hanRailFriction(std::atan2(vt, std::max(vn, 0.0))) : muRail;

  // Han Eq. 16-20: normal impulse, and the tangential impulse that stops the slip or slides
  const double A = 7.0 / (2.0 * m), B = 1.0 / m;
  info.Pn = (1.0 + info.e) * c0 / B;                            // Eq. 17
  info.sticking = info.mu * info.Pn >= slipSpeed / A;           // Eq. 20 with mu (docs/conventions.md §3)
  info.Pt = info.sticking ? slipSpeed / A : info.mu * info.Pn;  // Eq. 18 / 19
  Vec3 J = -info.Pn * nc;
  if (slipSpeed > 0.0) J -= info.Pt * s0 / slipSpeed;

  // Han Eq. 12, 13, 23: the cloth cancels the vertical part of J, not its moment
  v += xy(J) / m;
  w += r.cross(J) / I;

  // docs/conventions.md §3: a centre still moving into the cushion, or a plastic hit, keeps no normal speed
  const double vnAfter = v.dot(n2);
  if (vnAfter > 0.0 || info.plastic) v -= vnAfter * n2;
  return info;
}

CushionImpactInfo hanCushionImpact(const Model& model, BallState& b, const Vec2& n) {
  return hanCushionImpact(model.ball, model.params.eps, model.params.e_rail, model.params.mu_rail, b.v, b.w, n);
}

double hanBallBallImpact(double e, const Vec2& p1, Vec2& v1, const Vec2& p2, Vec2& v2) {
  Vec2 d = p2 - p1;
  double dn = d.norm();
  if (dn == 0.0) return 0.0;
  Vec2 n = d / dn;
  double v1n = v1.dot(n), v2n = v2.dot(n);
  double approach = v1n - v2n;
  if (approach <= 0.0) return 0.0;
  // Han Eq. 11: equal masses, restitution e along the line of centres
  double v1nAfter = 0.5 * (1.0 - e) * v1n + 0.5 * (1.0 + e) * v2n;
  double v2nAfter = 0.5 * (1.0 + e) * v1n + 0.5 * (1.0 - e) * v2n;
  v1 += (v1nAfter - v1n) * n;
  v2 += (v2nAfter - v2n) * n;
  return approach;
}

}  // namespace carom
