// A scene's shot in one call: the same shot as the strike applied by hand, a strike event only
// for a struck ball, another model run from the scene's own strike.
#include <catch2/catch.hpp>

#include "carom/io/simulate_scene.h"
#include "fixtures.h"

using namespace carom;

namespace {
const char* kStruck = R"({"balls":[{"id":"white","pos":[0.6,0.4]},{"id":"yellow","pos":[1.9,0.95]},
  {"id":"red","pos":[0.95,0.32]}],"shot":{"ball":"white","speed":2.0,"aim_deg":30,"cue_point":"RF"}})";

void checkSame(const Simulation& a, const Simulation& b) {
  REQUIRE(a.events.size() == b.events.size());
  for (size_t k = 0; k < a.events.size(); ++k) {
    CHECK(a.events[k].type == b.events[k].type);
    CHECK(a.events[k].t == b.events[k].t);
    CHECK(a.events[k].p == b.events[k].p);
  }
  CHECK(a.restTime == b.restTime);
}
}  // namespace

TEST_CASE("simulate(scene) is the strike applied, a strike event, then simulate", "[io]") {
  const Scene sc = test::scene(kStruck);
  EvolveOptions eo;
  eo.strikeBall = sc.strike->ball;
  const Simulation byHand = simulate(sc.model, sc.struck(), eo);
  const Simulation shot = simulate(sc);
  REQUIRE(!shot.events.empty());
  CHECK(shot.events.front().type == EventType::Strike);
  CHECK(shot.events.front().ball == sc.strike->ball);
  checkSame(shot, byHand);
  // the state-based form with the same ball and the default cap is the same shot
  checkSame(simulateStruck(sc.model, sc.struck(), sc.strike->ball), byHand);
}

TEST_CASE("simulate(scene): no strike event without a strike, the time cap honoured", "[io]") {
  const Scene sc = test::scene(R"({"balls":[{"id":"white","pos":[0.6,0.4],"vel":[1.0,0.3]},
    {"id":"red","pos":[1.9,0.95]}]})");
  const Simulation shot = simulate(sc);
  for (const Event& e : shot.events) CHECK(e.type != EventType::Strike);
  CHECK(shot.restTime > 1.0);
  CHECK(shot.final.warnings.timeCap == 0);
  const Simulation capped = simulateStruck(sc.model, sc.initial, -1, 0.5);
  CHECK(capped.final.warnings.timeCap == 1);
}

TEST_CASE("simulate(scene, model) runs the scene's strike under another model", "[io]") {
  const Scene sc = test::scene(kStruck);
  Model other = sc.model;
  other.params.mu_cloth = 0.2;  // another cloth: the same strike, another shot
  const Simulation a = simulate(sc), b = simulate(sc, other);
  EvolveOptions eo;
  eo.strikeBall = sc.strike->ball;
  checkSame(b, simulate(other, sc.struck(), eo));
  REQUIRE(!b.events.empty());
  CHECK(b.events.front().t == a.events.front().t);
  CHECK(b.restTime != a.restTime);
}
