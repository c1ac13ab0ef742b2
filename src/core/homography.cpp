#include "carom/core/homography.h"

#include <algorithm>

#include <Eigen/Dense>

namespace carom {

Eigen::Matrix3d homography4(const std::array<Vec2, 4>& src, const std::array<Vec2, 4>& dst, bool conditionSource) {
  // the conditioning: src -> (src - mean) / scale, scale the largest pairwise distance
  Eigen::Matrix3d N = Eigen::Matrix3d::Identity();
  std::array<Vec2, 4> p = src;
  if (conditionSource) {
    double scale = 0.0;
    for (size_t i = 0; i < 4; ++i)
      for (size_t j = 0; j < i; ++j) scale = std::max(scale, (src[i] - src[j]).norm());
    Vec2 mean = Vec2::Zero();
    for (const Vec2& q : src) mean += q / 4.0;
    const double s = 1.0 / scale;
    for (size_t i = 0; i < 4; ++i) p[i] = {(src[i].x() - mean.x()) * s, (src[i].y() - mean.y()) * s};
    N << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  }
  // DLT with h33 = 1: eight linear equations in the other eight entries
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> rhs;
  for (int i = 0; i < 4; ++i) {
    const double x = p[size_t(i)].x(), y = p[size_t(i)].y();
    const double u = dst[size_t(i)].x(), v = dst[size_t(i)].y();
    A.row(2 * i) << x, y, 1, 0, 0, 0, -u * x, -u * y;
    A.row(2 * i + 1) << 0, 0, 0, x, y, 1, -v * x, -v * y;
    rhs(2 * i) = u;
    rhs(2 * i + 1) = v;
  }
  const Eigen::Matrix<double, 8, 1> h = A.fullPivLu().solve(rhs);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  if (conditionSource) return H * N;
  return H;
}

Vec2 applyHomography(const Eigen::Matrix3d& H, const Vec2& p) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return {q.x() / q.z(), q.y() / q.z()};
}

}  // namespace carom
