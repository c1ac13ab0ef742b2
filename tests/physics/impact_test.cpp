// Impact laws against the closed forms of Han (2005) and docs/conventions.md §3.
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/physics/impact.h"
#include "fixtures.h"

using namespace carom;

namespace {
Model hanModel() { return test::scene(R"({"balls":[{"id":"white","pos":[1,0.6]}]})").model; }
}  // namespace

TEST_CASE("Han Eq. 26 and 27", "[physics]") {
  CHECK(hanRailRestitution(1.0) == Approx(0.39 + 0.257 - 0.044));
  CHECK(hanRailRestitution(2.0) == Approx(0.39 + 0.514 - 0.176));
  CHECK(hanRailRestitution(20.0) == 0.0);  // clamped
  CHECK(hanRailFriction(0.0) == Approx(0.471));
  CHECK(hanRailFriction(1.0) == Approx(0.230));
}

TEST_CASE("a head-on spinless cushion hit follows Han Eq. 24", "[physics]") {
  Model m = hanModel();
  const double thetaA = std::asin(0.00925 / 0.03275);
  for (double speed : {0.2, 0.5, 1.0, 2.0, 3.0}) {
    for (Cushion c : kCushions) {
      BallState b;
      Vec2 n = cushionNormal(c);
      b.v = speed * n;
      CushionImpactInfo info = hanCushionImpact(m, b, n);
      const double e = 0.39 + 0.257 * speed - 0.044 * speed * speed;
      const double factor =
          (1 + e) * std::cos(thetaA) * std::cos(thetaA) + 2.0 / 7.0 * std::sin(thetaA) * std::sin(thetaA);
      CHECK(info.e == Approx(e));
      CHECK(info.sticking);
      CHECK(b.v.dot(n) == Approx(speed - speed * factor).epsilon(1e-12));
      CHECK((b.v - b.v.dot(n) * n).norm() == Approx(0.0).margin(1e-12));
    }
  }
  // docs/conventions.md §3: at 1 m/s the ball comes back at about 0.50 m/s
  BallState b;
  b.v = Vec2(1.0, 0.0);
  hanCushionImpact(m, b, Vec2(1.0, 0.0));
  CHECK(b.v.x() == Approx(-0.50).margin(0.01));
}

TEST_CASE("cushion impacts never add energy and respect mirror symmetry", "[physics]") {
  Model m = hanModel();
  const double mass = m.ball.m, I = m.ball.inertia();
  int count = 0;
  for (double speed : {0.05, 0.3, 1.0, 2.5, 5.0})
    for (double angDeg = -85; angDeg <= 85; angDeg += 17)
      for (double wx : {-60.0, 0.0, 45.0})
        for (double wy : {-60.0, 0.0, 45.0})
          for (double wz : {-80.0, 0.0, 70.0}) {
            const double a = angDeg * M_PI / 180.0;
            BallState b;
            b.v = speed * Vec2(std::cos(a), std::sin(a));  // into the right cushion
            b.w = Vec3(wx, wy, wz);
            BallState before = b;
            hanCushionImpact(m, b, Vec2(1, 0));
            CHECK(kineticEnergy(b, mass, I) <= kineticEnergy(before, mass, I) * (1 + 1e-12));
            CHECK(b.v.x() <= 1e-12);  // the centre never keeps moving into the cushion
            // mirror in the x axis: y -> -y, v_y -> -v_y, w -> (-wx, wy, -wz)
            BallState mb;
            mb.v = Vec2(before.v.x(), -before.v.y());
            mb.w = Vec3(-wx, wy, -wz);
            hanCushionImpact(m, mb, Vec2(1, 0));
            CHECK(mb.v.x() == Approx(b.v.x()).margin(1e-12));
            CHECK(mb.v.y() == Approx(-b.v.y()).margin(1e-12));
            CHECK(mb.w.x() == Approx(-b.w.x()).margin(1e-9));
            CHECK(mb.w.y() == Approx(b.w.y()).margin(1e-9));
            CHECK(mb.w.z() == Approx(-b.w.z()).margin(1e-9));
            ++count;
          }
  CHECK(count > 1000);
}

TEST_CASE("head-on ball-ball impact leaves the striker (1-e)/2 of its speed", "[physics]") {
  for (double e : {0.98, 0.9, 1.0}) {
    Vec2 v1(2.0, 0.0), v2(0.0, 0.0);
    double approach = hanBallBallImpact(e, Vec2(0, 0), v1, Vec2(0.0655, 0), v2);
    CHECK(approach == Approx(2.0));
    CHECK(v1.x() == Approx((1 - e) / 2 * 2.0));
    CHECK(v2.x() == Approx((1 + e) / 2 * 2.0));
  }
  // oblique: the tangential parts are unchanged, momentum conserved
  Vec2 v1(1.0, 0.5), v2(-0.2, 0.1);
  Vec2 p1(0, 0), p2(0.05, 0.04);
  Vec2 before = v1 + v2;
  hanBallBallImpact(0.98, p1, v1, p2, v2);
  CHECK((v1 + v2 - before).norm() < 1e-14);
  // separating balls are left alone
  Vec2 a(-1, 0), b(1, 0);
  CHECK(hanBallBallImpact(0.98, Vec2(0, 0), a, Vec2(0.0655, 0), b) == 0.0);
  CHECK(a.x() == -1.0);
}
