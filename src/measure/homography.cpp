#include "carom/measure/homography.h"

#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "carom/core/error.h"
#include "carom/core/homography.h"

namespace carom {
namespace {
double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
}  // namespace

Vec2 Homography::apply(const Vec2& uv) const { return applyHomography(H, uv); }

Vec2 Homography::inverse(const Vec2& xy) const { return applyHomography(H.inverse(), xy); }

Homography homographyFromCorners(const std::array<Vec2, 4>& c, double L, double W, const std::string& where) {
  static const char* kNames[] = {"lower-left", "lower-right", "upper-right", "upper-left"};
  // degenerate corners: non-finite, coincident, three collinear, crossing or non-convex
  double scale = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (!c[size_t(i)].allFinite())
      throw InputError(where, std::string(kNames[i]) + " corner is not a finite pixel position");
    for (int j = 0; j < i; ++j) scale = std::max(scale, (c[size_t(i)] - c[size_t(j)]).norm());
  }
  if (!(scale > 0.0)) throw InputError(where, "the four corners coincide: cannot map pixels to the table");
  double sign = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Vec2& a = c[size_t(i)];
    const Vec2& b = c[size_t((i + 1) % 4)];
    const Vec2& d = c[size_t((i + 2) % 4)];
    if ((b - a).norm() < 1e-6 * scale)
      throw InputError(where, std::string(kNames[i]) + " and " + kNames[(i + 1) % 4] + " corners coincide");
    const double turn = cross2(b - a, d - b);
    if (std::abs(turn) < 1e-6 * scale * scale) {
      std::ostringstream s;
      s << kNames[i] << ", " << kNames[(i + 1) % 4] << " and " << kNames[(i + 2) % 4]
        << " corners are collinear: cannot map pixels to the table";
      throw InputError(where, s.str());
    }
    if (sign == 0.0) sign = turn;
    else if (sign * turn < 0.0)
      throw InputError(where,
                       "the corners do not form a convex quadrilateral in the order lower-left, "
                       "lower-right, upper-right, upper-left");
  }
  // direct linear transform, pixels conditioned (core/homography.h)
  const std::array<Vec2, 4> t = {Vec2(0.0, 0.0), Vec2(L, 0.0), Vec2(L, W), Vec2(0.0, W)};
  Homography out;
  out.H = homography4(c, t, true);
  if (!out.H.allFinite()) throw InputError(where, "degenerate corners: the homography is singular");
  for (int i = 0; i < 4; ++i)
    if ((out.apply(c[size_t(i)]) - t[size_t(i)]).norm() > 1e-6 * (L + W))
      throw InputError(where, "degenerate corners: the homography does not reproduce them");
  return out;
}

}  // namespace carom
