// The four-point homography: exact on its points, a projective map (not bilinear) in between,
// its inverse the map back, and the conditioned solve the same map.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "carom/core/homography.h"

using namespace carom;

namespace {
// a known projective map (a tilted camera) and its image of a point
const Eigen::Matrix3d kTruth =
    (Eigen::Matrix3d() << 480.0, 60.0, 200.0, -15.0, -410.0, 760.0, 0.02, 0.09, 1.0).finished();
Vec2 truth(const Vec2& p) {
  const Eigen::Vector3d q = kTruth * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return {q.x() / q.z(), q.y() / q.z()};
}
const std::array<Vec2, 4> kTable = {Vec2(0, 0), Vec2(2.84, 0), Vec2(2.84, 1.42), Vec2(0, 1.42)};
}  // namespace

TEST_CASE("homography4 maps four known correspondences exactly", "[core]") {
  std::array<Vec2, 4> px;
  for (size_t k = 0; k < 4; ++k) px[k] = truth(kTable[k]);
  for (bool condition : {false, true}) {
    INFO("conditioned: " << condition);
    const Eigen::Matrix3d H = homography4(kTable, px, condition);
    for (size_t k = 0; k < 4; ++k) CHECK((applyHomography(H, kTable[k]) - px[k]).norm() < 1e-9);
    // four pairs fix the map: it is the known one up to scale, also between the points
    CHECK((H / H(2, 2) - kTruth).norm() < 1e-9 * kTruth.norm());
    for (const Vec2& p : {Vec2(1.42, 0.71), Vec2(0.3, 1.1), Vec2(2.5, 0.2)})
      CHECK((applyHomography(H, p) - truth(p)).norm() < 1e-9);
  }
  // unconditioned, h33 is exactly 1
  CHECK(homography4(kTable, px)(2, 2) == 1.0);
}

TEST_CASE("homography4 round-trips through its inverse", "[core]") {
  std::array<Vec2, 4> px;
  for (size_t k = 0; k < 4; ++k) px[k] = truth(kTable[k]);
  // pixels -> table (conditioned, as the tracker reads them) and table -> pixels
  const Eigen::Matrix3d toTable = homography4(px, kTable, true);
  const Eigen::Matrix3d toPixel = homography4(kTable, px);
  for (const Vec2& p : {Vec2(0.1, 0.1), Vec2(1.42, 0.71), Vec2(2.7, 1.3)}) {
    CHECK((applyHomography(toTable.inverse(), applyHomography(toTable, truth(p))) - truth(p)).norm() < 1e-9);
    CHECK((applyHomography(toTable, applyHomography(toPixel, p)) - p).norm() < 1e-9);
  }
  // the two solves are each other's inverse up to scale
  const Eigen::Matrix3d I = toTable * toPixel;
  CHECK((I / I(2, 2) - Eigen::Matrix3d::Identity()).norm() < 1e-9);
}
