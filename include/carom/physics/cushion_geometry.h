// Where a ball touches a cushion (docs/conventions.md §1, §3): the nose line its centre reaches
// and the contact point on the ball, shared by both evolvers' event searches and by the cushion
// laws.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

#include "carom/core/vec.h"
#include "carom/table/table.h"

namespace carom {

// Horizontal unit vector from a ball centre towards cushion c (the values of cushionNormal, by
// reference for the event searches' inner loops).
inline const Vec2& noseNormal(Cushion c) {
  static const std::array<Vec2, 4> kNormals = {Vec2(0.0, -1.0), Vec2(1.0, 0.0), Vec2(0.0, 1.0), Vec2(-1.0, 0.0)};
  return kNormals[size_t(c)];
}

// Distance from the origin, along noseNormal(c), of the line the centre of a ball of radius R
// (m) is on when it touches cushion c, m: L - R (right), W - R (top), -R (bottom, left).
inline double noseDistance(const Table& table, double R, Cushion c) {
  return (c == Cushion::Right) ? table.length - R : (c == Cushion::Top) ? table.width - R : -R;
}

// Gap from a centre at p to the nose line of cushion c (> 0 while apart), m.
inline double noseGap(const Table& table, double R, Cushion c, const Vec2& p) {
  return noseDistance(table, R, c) - p.dot(noseNormal(c));
}

// Moves a centre at p that lies past the nose line of c back onto it (never away from it).
inline void keepOnNose(const Table& table, double R, Cushion c, Vec2& p) {
  const Vec2& nrm = noseNormal(c);
  const double over = p.dot(nrm) - noseDistance(table, R, c);
  if (over > 0.0) p -= over * nrm;
}

// The cushion's contact point on a ball of radius R whose nose sits eps above the centre
// (Han Fig. 5): theta_a = asin(eps / R), contact normal n_c = cos theta_a n + sin theta_a z and
// offset r = R n_c from the centre, for the horizontal unit normal n towards the cushion.
struct CushionContactPoint {
  double sinA = 0.0, cosA = 1.0;  // sin and cos of theta_a, -
  Vec3 nc = Vec3::Zero();         // contact normal n_c (unit, centre -> contact)
  Vec3 r = Vec3::Zero();          // centre -> contact offset, m
};
inline CushionContactPoint cushionContactPoint(double R, double eps, const Vec2& n) {
  CushionContactPoint c;
  c.sinA = std::clamp(eps / R, -1.0, 1.0);
  c.cosA = std::sqrt(1.0 - c.sinA * c.sinA);
  c.nc = c.cosA * lift(n) + c.sinA * Vec3::UnitZ();
  c.r = R * c.nc;
  return c;
}

}  // namespace carom
