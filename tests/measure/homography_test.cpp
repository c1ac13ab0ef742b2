// The nose-corner homography: exact on the corners, projective in between, degenerate corners refused.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "carom/core/error.h"
#include "carom/measure/homography.h"

using namespace carom;

namespace {
std::string errorOf(const std::array<Vec2, 4>& c) {
  try {
    homographyFromCorners(c, 2.84, 1.42, "corners");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("homography maps the corners and a known camera exactly", "[measure]") {
  // a made-up projective camera: table (x, y) -> pixel, then read back through the corners
  Eigen::Matrix3d P;
  P << 480.0, 60.0, 200.0, -15.0, -410.0, 760.0, 0.02, 0.09, 1.0;
  auto project = [&](const Vec2& xy) {
    const Eigen::Vector3d q = P * Eigen::Vector3d(xy.x(), xy.y(), 1.0);
    return Vec2(q.x() / q.z(), q.y() / q.z());
  };
  const double L = 2.84, W = 1.42;
  const std::array<Vec2, 4> corners = {project({0, 0}), project({L, 0}), project({L, W}), project({0, W})};
  const Homography h = homographyFromCorners(corners, L, W);
  CHECK((h.apply(corners[0]) - Vec2(0, 0)).norm() < 1e-9);
  CHECK((h.apply(corners[2]) - Vec2(L, W)).norm() < 1e-9);
  // points inside: perspective, not bilinear, so the centre of the table is not the mean of the corners
  for (const Vec2& xy : {Vec2(1.42, 0.71), Vec2(0.3, 1.1), Vec2(2.5, 0.2)}) {
    CHECK((h.apply(project(xy)) - xy).norm() < 1e-9);
    CHECK((h.inverse(xy) - project(xy)).norm() < 1e-6);
  }
  Vec2 mean = Vec2::Zero();
  for (const Vec2& c : corners) mean += c / 4.0;
  CHECK((h.apply(mean) - Vec2(L / 2, W / 2)).norm() > 0.01);
}

TEST_CASE("degenerate corners are refused with the reason", "[measure]") {
  const Vec2 a(100, 800), b(1520, 800), c(1520, 90), d(100, 90);
  CHECK(errorOf({a, b, c, d}).empty());
  CHECK(errorOf({a, a, c, d}).find("coincide") != std::string::npos);
  CHECK(errorOf({a, a, a, a}).find("coincide") != std::string::npos);
  CHECK(errorOf({a, Vec2(810, 800), b, d}).find("collinear") != std::string::npos);
  // crossing (bow tie): upper corners swapped
  CHECK(errorOf({a, b, d, c}).find("convex") != std::string::npos);
  // non-convex (a dent)
  CHECK(errorOf({a, b, Vec2(700, 600), d}).find("convex") != std::string::npos);
  CHECK(errorOf({a, b, Vec2(NAN, 90), d}).find("finite") != std::string::npos);
}
