// Closed forms of Han Eq. 6-8 and their agreement with a direct integration of the equations.
#include <catch2/catch.hpp>

#include "carom/physics/motion.h"
#include "fixtures.h"

using namespace carom;

namespace {
Model hanModel() { return test::scene(R"({"balls":[{"id":"white","pos":[1,0.6]}]})").model; }

// Han Eq. 6 integrated by RK4 with a tiny step, as an independent check of the closed form
BallState integrateSliding(const Model& m, BallState b, double T, int steps) {
  const double R = m.ball.R, k = m.slideDecel();
  auto deriv = [&](const BallState& s, Vec2& dp, Vec2& dv, Vec3& dw) {
    Vec2 u = slip(s, R);
    Vec2 uh = u / u.norm();
    dp = s.v;
    dv = -k * uh;
    dw = Vec3(-2.5 * k / R * uh.y(), 2.5 * k / R * uh.x(), s.w.z() > 0 ? -m.spinDecel() : m.spinDecel());
  };
  double h = T / steps;
  for (int i = 0; i < steps; ++i) {
    Vec2 p1, v1, p2, v2, p3, v3, p4, v4;
    Vec3 w1, w2, w3, w4;
    BallState s = b;
    deriv(s, p1, v1, w1);
    s = b;
    s.p += 0.5 * h * p1;
    s.v += 0.5 * h * v1;
    s.w += 0.5 * h * w1;
    deriv(s, p2, v2, w2);
    s = b;
    s.p += 0.5 * h * p2;
    s.v += 0.5 * h * v2;
    s.w += 0.5 * h * w2;
    deriv(s, p3, v3, w3);
    s = b;
    s.p += h * p3;
    s.v += h * v3;
    s.w += h * w3;
    deriv(s, p4, v4, w4);
    b.p += h / 6 * (p1 + 2 * p2 + 2 * p3 + p4);
    b.v += h / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
    b.w += h / 6 * (w1 + 2 * w2 + 2 * w3 + w4);
  }
  return b;
}
}  // namespace

TEST_CASE("time to roll is 2|u0|/(7 mu g) and the rolling speed 5/7 of a stun start", "[physics]") {
  Model m = hanModel();
  BallState b;
  b.v = Vec2(2.0, 0.0);
  classify(m, b);
  REQUIRE(b.phase == Phase::Sliding);
  const double tRoll = 2.0 * 2.0 / (7.0 * 0.069 * 9.81);
  CHECK(phaseDuration(m, b) == Approx(tRoll).epsilon(1e-12));
  BallState e = advance(m, b, tRoll);
  CHECK(slip(e, m.ball.R).norm() == Approx(0.0).margin(1e-12));
  CHECK(e.v.x() == Approx(5.0 / 7.0 * 2.0).epsilon(1e-12));
  REQUIRE(endPhase(m, e) == EventType::SlideToRoll);
  CHECK(e.phase == Phase::Rolling);
}

TEST_CASE("rolling decelerates at (5/7) M_R/(m R) and stops at v0^2/(2a)", "[physics]") {
  Model m = hanModel();
  BallState b;
  b.v = Vec2(0.6, -0.8);  // |v| = 1
  b.w = Vec3(-b.v.y() / m.ball.R, b.v.x() / m.ball.R, 0.0);
  classify(m, b);
  REQUIRE(b.phase == Phase::Rolling);
  const double a = 5.0 / 7.0 * 3.8e-4 / (0.230 * 0.03275);
  CHECK(centreAcceleration(m, b).norm() == Approx(a).epsilon(1e-12));
  CHECK(phaseDuration(m, b) == Approx(1.0 / a).epsilon(1e-12));
  BallState e = advance(m, b, 1.0 / a);
  CHECK((e.p - b.p).norm() == Approx(1.0 / (2 * a)).epsilon(1e-12));
  CHECK(e.v.norm() == Approx(0.0).margin(1e-12));
  CHECK(endPhase(m, e) == EventType::Stop);
}

TEST_CASE("side spin decays at the constant rate 5 M_z/(2 m R^2) in every phase", "[physics]") {
  Model m = hanModel();
  const double k = 2.5 * 3.82e-4 / (0.230 * 0.03275 * 0.03275);
  BallState b;
  b.w = Vec3(0, 0, 30.0);
  classify(m, b);
  REQUIRE(b.phase == Phase::Spinning);
  CHECK(phaseDuration(m, b) == Approx(30.0 / k).epsilon(1e-12));
  CHECK(advance(m, b, 0.5).w.z() == Approx(30.0 - 0.5 * k).epsilon(1e-12));
  CHECK(endPhase(m, b) == EventType::SpinStop);
  // on a moving ball wz passes zero without an event and stays zero
  BallState r;
  r.v = Vec2(1.0, 0.0);
  r.w = Vec3(0.0, 1.0 / m.ball.R, -2.0);
  classify(m, r);
  CHECK(advance(m, r, 2.0 / k + 0.1).w.z() == 0.0);
}

TEST_CASE("the sliding closed form agrees with a direct integration of Han Eq. 6", "[physics]") {
  Model m = hanModel();
  BallState b;
  b.v = Vec2(1.5, 0.4);
  b.w = Vec3(20.0, -35.0, 12.0);  // draw and side
  classify(m, b);
  REQUIRE(b.phase == Phase::Sliding);
  const double T = 0.9 * phaseDuration(m, b);
  BallState exact = advance(m, b, T);
  BallState num = integrateSliding(m, b, T, 20000);
  CHECK((exact.p - num.p).norm() < 1e-9);
  CHECK((exact.v - num.v).norm() < 1e-9);
  CHECK((exact.w - num.w).norm() < 1e-6);
  // the slip keeps its direction (the basis of the closed form)
  Vec2 u0 = slip(b, m.ball.R).normalized(), u1 = slip(exact, m.ball.R).normalized();
  CHECK((u0 - u1).norm() < 1e-12);
}
