// The three-cushion reading of a shot, on hand-made event logs and on the bundled scenes.
#include <catch2/catch.hpp>

#include <filesystem>

#include "carom/physics/three_cushion.h"
#include "carom/stress/invariants.h"
#include "fixtures.h"

using namespace carom;

namespace {
Event cushion(double t, int ball, Cushion c, Vec2 p) {
  Event e;
  e.t = t; e.type = EventType::BallCushion; e.ball = ball; e.cushion = c; e.p = p;
  return e;
}
Event hit(double t, int a, int b) {
  Event e;
  e.t = t; e.type = EventType::BallBall; e.ball = a; e.other = b;
  return e;
}
}  // namespace

TEST_CASE("a point needs both object balls and three cushions before the second", "[physics]") {
  Model m = test::scene(R"({"balls":[{"id":"white","pos":[1,0.6]}]})").model;
  Shot shot;
  shot.ids = {"white", "yellow", "red"};
  shot.events = {hit(0.1, 0, 1), cushion(0.5, 0, Cushion::Top, {0.9525, 1.27 - 0.03275}),
                 cushion(0.9, 0, Cushion::Right, {2.54 - 0.03275, 0.635}),
                 hit(1.0, 2, 1),  // object balls touching each other do not count
                 cushion(1.3, 0, Cushion::Bottom, {1.27, 0.03275}), hit(1.6, 2, 0)};
  ThreeCushionReading r = readThreeCushion(m, shot, 0);
  CHECK(r.cushionSequence() == "top,right,bottom");
  CHECK(r.ballsHit == std::vector<int>{1, 2});
  CHECK(r.cushionsBeforeSecond == 3);
  CHECK(r.scored);
  CHECK(r.cushions[0].diamond == Approx(3.0));   // x = 3 L/8
  CHECK(r.cushions[1].diamond == Approx(2.0));   // y = W/2 = 2 W/4
  CHECK(r.cushions[2].along == Approx(1.27));

  // only two cushions before the second ball: no point
  shot.events.erase(shot.events.begin() + 4);
  CHECK_FALSE(readThreeCushion(m, shot, 0).scored);
  // one object ball only: no point
  shot.events.pop_back();
  CHECK_FALSE(readThreeCushion(m, shot, 0).scored);
}

TEST_CASE("every bundled scene parses, runs to rest and keeps the invariants", "[physics][scenes]") {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(std::string(CAROM_SOURCE_DIR) + "/scenes")) {
    if (f.path().extension() != ".json") continue;
    INFO(f.path().string());
    Scene sc = loadScene(f.path().string());
    Shot shot = test::run(sc);
    StressOutcome rep = checkShotExact(sc.model, shot);
    CHECK(rep.maxOverlap < 1e-9);
    CHECK(rep.maxOffTable < 1e-9);
    CHECK(rep.maxEnergyGain < 1e-12);
    CHECK(shot.final.warnings.total() == 0);
    ThreeCushionReading r = readThreeCushion(sc.model, shot, sc.cueBall);
    CHECK(!r.ballsHit.empty());  // every example reaches an object ball
    ++n;
  }
  CHECK(n >= 5);
}
