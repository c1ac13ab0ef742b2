// The cue strike (docs/cue-strike.md): Han's named cue points at 0.5 R with the signs of
// docs/conventions.md §6, and the impulse model's closed forms for each way of giving the strength.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "carom/core/error.h"
#include "carom/physics/strike.h"
#include "fixtures.h"

using namespace carom;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

const char* kOneBall = R"({
  "table": {"preset": "han2005"},
  "balls": [{"id": "white", "pos": [1.0, 0.6]}]
})";

// the struck ball's state after `st` on the han2005 table
BallState struck(const Strike& st) {
  const Scene sc = test::scene(kOneBall);
  State s = sc.initial;
  applyStrike(sc.model, st, s);
  return s.balls[0];
}

Strike horizontal(double speed, double side, double height, double aimDeg = 0.0) {
  Strike st;
  st.speed = speed;
  st.side = side;
  st.height = height;
  st.aimDeg = aimDeg;
  return st;
}
}  // namespace

TEST_CASE("strike: Han's nine cue points sit at 0.5 R with the conventions' signs", "[physics][strike]") {
  struct Expected {
    const char* name;
    int side, height;  // sign of each offset
  };
  const Expected points[] = {{"C", 0, 0},  {"R", 1, 0},   {"L", -1, 0},  {"F", 0, 1},   {"D", 0, -1},
                             {"RF", 1, 1}, {"LF", -1, 1}, {"RD", 1, -1}, {"LD", -1, -1}};
  const double R = test::scene(kOneBall).model.ball.R;
  for (const Expected& p : points) {
    INFO(p.name);
    double side = 9.0, height = 9.0;
    REQUIRE(cuePointOffset(p.name, side, height));
    auto sign = [](double x) { return (x > 0.0) - (x < 0.0); };
    CHECK(sign(side) == p.side);
    CHECK(sign(height) == p.height);
    // every point but C on the circle of radius 0.5 R; the diagonals at 45 degrees
    CHECK(std::hypot(side, height) == Approx(p.side == 0 && p.height == 0 ? 0.0 : 0.5).margin(1e-15));
    if (p.side != 0 && p.height != 0) CHECK(std::abs(side) == Approx(std::abs(height)).epsilon(1e-15));
    // aimed along +x: right side spins counter-clockwise (wz > 0), follow gives top spin (wy > 0
    // is the rolling direction for +x), each by 5 v offset / (2R)
    const BallState b = struck(horizontal(2.0, side, height));
    CHECK(b.w.z() == Approx(5.0 * 2.0 * side / (2.0 * R)).margin(1e-12));
    CHECK(b.w.y() == Approx(5.0 * 2.0 * height / (2.0 * R)).margin(1e-12));
    CHECK(b.w.x() == Approx(0.0).margin(1e-12));
    CHECK(sign(b.w.z()) == p.side);
    CHECK(sign(b.w.y()) == p.height);
  }
  double side = 0.0, height = 0.0;
  CHECK_FALSE(cuePointOffset("X", side, height));
  CHECK_FALSE(cuePointOffset("rf", side, height));
}

TEST_CASE("strike: a horizontal cue gives v along the aim and w = 5 v (side z + height z x d) / (2R)",
          "[physics][strike]") {
  const double R = test::scene(kOneBall).model.ball.R;
  for (double aimDeg : {0.0, 30.0, 135.0, 270.0}) {
    INFO("aim " << aimDeg);
    const double v = 1.7, side = 0.3, height = -0.2;
    const BallState b = struck(horizontal(v, side, height, aimDeg));
    const Vec3 d(std::cos(aimDeg * kDeg), std::sin(aimDeg * kDeg), 0.0);
    const Vec3 zxd = Vec3::UnitZ().cross(d);
    CHECK(b.v.x() == Approx(v * d.x()).margin(1e-12));
    CHECK(b.v.y() == Approx(v * d.y()).margin(1e-12));
    const Vec3 w = 5.0 * v / (2.0 * R) * (side * Vec3::UnitZ() + height * zxd);
    for (int k = 0; k < 3; ++k) CHECK(b.w[k] == Approx(w[k]).margin(1e-11));
  }
  // the tip at 2/5 R above the centre gives exactly the rolling spin: u = v - R wy = 0
  const BallState roll = struck(horizontal(1.5, 0.0, 0.4));
  CHECK(roll.w.y() * R == Approx(1.5).epsilon(1e-14));
  CHECK(roll.phase == Phase::Rolling);
  const BallState slide = struck(horizontal(1.5, 0.0, 0.0));
  CHECK(slide.phase == Phase::Sliding);
}

TEST_CASE("strike: an elevated cue keeps the ball speed and adds back spin", "[physics][strike]") {
  // a centre hit with the cue raised by theta: r = -R d, r x f = R sin(theta) (d x z), so with
  // P = m v / cos(theta) the ball gets w = 5 v tan(theta) / (2R) (d x z): draw along the aim
  const double R = test::scene(kOneBall).model.ball.R;
  for (double elev : {10.0, 30.0, 60.0}) {
    Strike st = horizontal(2.0, 0.0, 0.0);
    st.elevationDeg = elev;
    const BallState b = struck(st);
    CHECK(b.v.x() == Approx(2.0).epsilon(1e-14));
    CHECK(b.v.y() == Approx(0.0).margin(1e-14));
    CHECK(b.w.y() == Approx(-5.0 * 2.0 * std::tan(elev * kDeg) / (2.0 * R)).epsilon(1e-12));
    CHECK(b.w.x() == Approx(0.0).margin(1e-12));
    CHECK(b.w.z() == Approx(0.0).margin(1e-12));
  }
}

TEST_CASE("strike: impulse, cue speed and Han's stroke force", "[physics][strike]") {
  const Scene sc = test::scene(kOneBall);
  const double m = sc.model.ball.m, M = sc.model.params.cue_mass, e = sc.model.params.e_tip;
  // impulse P along a horizontal cue: v = P / m
  Strike st;
  st.impulse = 0.5;
  CHECK(struck(st).v.x() == Approx(0.5 / m).epsilon(1e-14));
  // cue speed V0, centre hit: the point collision gives v = (1 + e_tip) V0 M / (M + m)
  st = Strike{};
  st.cueSpeed = 3.0;
  CHECK(struck(st).v.x() == Approx((1.0 + e) * 3.0 * M / (M + m)).epsilon(1e-13));
  // ... and off centre the ball's effective mass along the cue falls: |r x f|^2 / I joins 1/m
  st.side = 0.5;
  const double R = sc.model.ball.R, I = sc.model.ball.inertia();
  const double rxf2 = R * R * 0.25;  // |r x d| = R side for a horizontal cue
  const double P = (1.0 + e) * 3.0 / (1.0 / M + 1.0 / m + rxf2 / I);
  CHECK(struck(st).v.x() == Approx(P / m).epsilon(1e-13));
  // Han's stroke force: the mean force over a 1 ms contact, impulse = F * 1e-3 (500 N: 0.5 N s)
  const Scene hit = test::scene(R"({
    "table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [1.0, 0.6]}],
    "shot": {"ball": "white", "stroke_force": 500, "aim_deg": 90, "cue_point": "C"}
  })");
  const BallState b = hit.struck().balls[0];
  CHECK(b.v.x() == Approx(0.0).margin(1e-14));
  CHECK(b.v.y() == Approx(500.0 * kTipContactTime / m).epsilon(1e-14));
}

TEST_CASE("strike: follow and draw strokes move the tip 0.25 R", "[physics][strike]") {
  auto heightOf = [](const std::string& point, const std::string& stroke) {
    const Scene sc = test::scene(R"({"table": {"preset": "han2005"},
      "balls": [{"id": "white", "pos": [1.0, 0.6]}],
      "shot": {"ball": "white", "speed": 1, "aim_deg": 0, "cue_point": ")" +
                                 point + R"(", "stroke": ")" + stroke + R"("}})");
    return sc.strike->height;
  };
  CHECK(heightOf("F", "normal") == Approx(0.5));
  CHECK(heightOf("F", "follow") == Approx(0.75));
  CHECK(heightOf("D", "draw") == Approx(-0.75));
  CHECK(heightOf("C", "follow") == Approx(0.25));
}

TEST_CASE("strike: a tip outside the ball or a cue at 90 degrees is refused", "[physics][strike]") {
  CHECK_THROWS_AS(struck(horizontal(1.0, 0.8, 0.6)), InputError);  // on the outline
  CHECK_THROWS_AS(struck(horizontal(1.0, 1.2, 0.0)), InputError);
  Strike st = horizontal(1.0, 0.0, 0.0);
  st.elevationDeg = 90.0;
  CHECK_THROWS_AS(struck(st), InputError);
  st.elevationDeg = -1.0;
  CHECK_THROWS_AS(struck(st), InputError);
}
