#include "carom/measure/homography.h"

#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "carom/core/error.h"

namespace carom {
namespace {
double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
}  // namespace

Vec2 Homography::apply(const Vec2& uv) const {
  const Eigen::Vector3d q = H * Eigen::Vector3d(uv.x(), uv.y(), 1.0);
  return {q.x() / q.z(), q.y() / q.z()};
}

Vec2 Homography::inverse(const Vec2& xy) const {
  const Eigen::Vector3d q = H.inverse() * Eigen::Vector3d(xy.x(), xy.y(), 1.0);
  return {q.x() / q.z(), q.y() / q.z()};
}

Homography homographyFromCorners(const std::array<Vec2, 4>& c, double L, double W,
                                 const std::string& where) {
  static const char* kNames[] = {"lower-left", "lower-right", "upper-right", "upper-left"};
  // degenerate corners: non-finite, coincident, three collinear, crossing or non-convex
  double scale = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (!c[size_t(i)].allFinite()) throw InputError(where, std::string(kNames[i]) + " corner is not a finite pixel position");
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
      throw InputError(where, "the corners do not form a convex quadrilateral in the order lower-left, "
                              "lower-right, upper-right, upper-left");
  }
  // direct linear transform with h33 = 1: two equations per corner
  const Vec2 t[4] = {{0.0, 0.0}, {L, 0.0}, {L, W}, {0.0, W}};
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  // normalise pixels for conditioning
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : c) mean += p / 4.0;
  const double s = 1.0 / scale;
  for (int i = 0; i < 4; ++i) {
    const double u = (c[size_t(i)].x() - mean.x()) * s, v = (c[size_t(i)].y() - mean.y()) * s;
    const double x = t[i].x(), y = t[i].y();
    A.row(2 * i) << u, v, 1, 0, 0, 0, -u * x, -v * x;
    A.row(2 * i + 1) << 0, 0, 0, u, v, 1, -u * y, -v * y;
    b(2 * i) = x;
    b(2 * i + 1) = y;
  }
  Eigen::Matrix<double, 8, 1> h = A.fullPivLu().solve(b);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  Eigen::Matrix3d N;  // pixel -> normalised pixel
  N << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  Homography out;
  out.H = Hn * N;
  if (!out.H.allFinite()) throw InputError(where, "degenerate corners: the homography is singular");
  for (int i = 0; i < 4; ++i)
    if ((out.apply(c[size_t(i)]) - t[i]).norm() > 1e-6 * (L + W))
      throw InputError(where, "degenerate corners: the homography does not reproduce them");
  return out;
}

}  // namespace carom
