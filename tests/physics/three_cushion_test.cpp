// The three-cushion reading of a shot, on hand-made event logs and on the bundled scenes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

#include "carom/physics/three_cushion.h"
#include "carom/stress/invariants.h"
#include "fixtures.h"

using namespace carom;

namespace {
Event cushion(double t, int ball, Cushion c, Vec2 p) {
  Event e;
  e.t = t;
  e.type = EventType::BallCushion;
  e.ball = ball;
  e.cushion = c;
  e.p = p;
  return e;
}
Event hit(double t, int a, int b) {
  Event e;
  e.t = t;
  e.type = EventType::BallBall;
  e.ball = a;
  e.other = b;
  return e;
}
}  // namespace

TEST_CASE("a point needs both object balls and three cushions before the second", "[physics]") {
  Model m = test::scene(R"({"balls":[{"id":"white","pos":[1,0.6]}]})").model;
  Simulation shot;
  shot.ids = {"white", "yellow", "red"};
  shot.events = {hit(0.1, 0, 1),
                 cushion(0.5, 0, Cushion::Top, {0.9525, 1.27 - 0.03275}),
                 cushion(0.9, 0, Cushion::Right, {2.54 - 0.03275, 0.635}),
                 hit(1.0, 2, 1),  // object balls touching each other do not count
                 cushion(1.3, 0, Cushion::Bottom, {1.27, 0.03275}),
                 hit(1.6, 2, 0)};
  ThreeCushionReading r = readThreeCushion(m, shot, 0);
  CHECK(r.cushionSequence() == "top,right,bottom");
  CHECK(r.ballsHit == std::vector<int>{1, 2});
  CHECK(r.cushionsBeforeSecond == 3);
  CHECK(r.scored);
  CHECK(r.cushions[0].diamond == Approx(3.0));  // x = 3 L/8
  CHECK(r.cushions[1].diamond == Approx(2.0));  // y = W/2 = 2 W/4
  CHECK(r.cushions[2].along == Approx(1.27));

  // only two cushions before the second ball: no point
  shot.events.erase(shot.events.begin() + 4);
  CHECK_FALSE(readThreeCushion(m, shot, 0).scored);
  // one object ball only: no point
  shot.events.pop_back();
  CHECK_FALSE(readThreeCushion(m, shot, 0).scored);
}

TEST_CASE("re-contacts of a rail the ball never left count as one cushion", "[physics]") {
  Model m = test::scene(R"({"balls":[{"id":"white","pos":[1,0.6]}]})").model;
  const double R = m.ball.R;
  // the cue ball touches the bottom rail three times within 37 ms; between the contacts its
  // path (a ball at rest, so the closed form keeps it exactly there) is `gap` from the rail
  auto reading = [&](double gap) {
    Simulation shot;
    shot.ids = {"white", "yellow", "red"};
    auto at = [&](double t, double y) {
      Segment s;
      s.t0 = t;
      s.s.p = {1.0, y};
      return s;
    };
    shot.paths = {
        {at(0.0, 0.5), at(0.100, R), at(0.101, R + gap), at(0.137, R), at(0.138, 0.5)}, {at(0.0, 0.9)}, {at(0.0, 1.0)}};
    shot.events = {cushion(0.100, 0, Cushion::Bottom, {1.0, R}), cushion(0.118, 0, Cushion::Bottom, {1.0, R}),
                   cushion(0.137, 0, Cushion::Bottom, {1.0, R}), cushion(0.5, 0, Cushion::Top, {1.0, 1.27 - R})};
    return readThreeCushion(m, shot, 0);
  };
  const ThreeCushionRules rules;
  // grazing: never more than 1 mm away -> one contact
  ThreeCushionReading graze = reading(0.001);
  CHECK(graze.cushionSequence() == "bottom,top");
  CHECK(graze.mergedContacts == 2);
  CHECK(graze.cushions[0].t == Approx(0.100));
  // just inside and just outside the limit
  CHECK(reading(rules.railLeaveDistance * 0.9).cushions.size() == 2);
  CHECK(reading(rules.railLeaveDistance * 1.1).cushionSequence() == "bottom,bottom,bottom,top");
  // events without paths (detected in a measurement) keep every contact
  Simulation bare;
  bare.ids = {"white", "yellow", "red"};
  bare.events = {cushion(0.1, 0, Cushion::Bottom, {1.0, R}), cushion(0.12, 0, Cushion::Bottom, {1.0, R})};
  CHECK(readThreeCushion(m, bare, 0).cushions.size() == 2);
}

TEST_CASE("a slow ball grazing the bottom rail is read as one contact", "[physics]") {
  // the exact evolver on a slow ball sent into the bottom rail at a grazing angle with side:
  // it touches the rail more than once while it runs along it
  Scene sc = test::scene(R"({"balls":[{"id":"white","pos":[0.5,0.0335]},{"id":"yellow","pos":[2.2,1.0]},
    {"id":"red","pos":[2.3,0.4]}], "shot":{"ball":"white","speed":0.3,"aim_deg":-1,"side":-0.4,"height":0}})");
  Simulation shot = test::run(sc);
  std::vector<double> bottom;
  for (const Event& e : shot.events)
    if (e.type == EventType::BallCushion && e.ball == 0 && e.cushion == Cushion::Bottom) bottom.push_back(e.t);
  REQUIRE(bottom.size() >= 2);
  // between them the ball stays within the merge distance of the rail (read at 1 ms steps)
  const double R = sc.model.ball.R;
  double far = 0.0;
  for (double t = bottom.front(); t <= bottom.back(); t += 1e-3)
    far = std::max(far, shot.stateAt(sc.model, 0, t).p.y() - R);
  CHECK(far < ThreeCushionRules{}.railLeaveDistance);
  const ThreeCushionReading r = readThreeCushion(sc.model, shot, 0);
  CHECK(r.mergedContacts == int(bottom.size()) - 1);
  REQUIRE(!r.cushions.empty());
  CHECK(r.cushions[0].cushion == Cushion::Bottom);
  CHECK(r.cushions[0].t == Approx(bottom.front()));
}

TEST_CASE("every bundled scene parses, runs to rest and keeps the invariants", "[physics][scenes]") {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(std::string(CAROM_SOURCE_DIR) + "/scenes")) {
    if (f.path().extension() != ".json") continue;
    INFO(f.path().string());
    Scene sc = loadScene(f.path().string());
    Simulation shot = test::run(sc);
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
