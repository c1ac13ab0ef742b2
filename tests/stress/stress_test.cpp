// The stress suite: its exact checker catches what it must, and a fast subset of the random and
// adversarial shots keeps every invariant (the full run: `carom stress --shots 100000
// --adversarial`, docs/robustness.md).
#include <catch2/catch.hpp>

#include "carom/physics/motion.h"
#include "carom/stress/stress.h"
#include "fixtures.h"

using namespace carom;

namespace {
Model hanModel() {
  Model m;
  m.table = tablePreset("han2005");
  m.ball = ballPreset("han2005");
  m.params = physicsPreset("han2005");
  return m;
}

// a shot whose balls move on given segments only (no evolver): what a broken evolver would give
Simulation handMade(const Model& m, const std::vector<BallState>& balls, double restTime) {
  Simulation s;
  for (size_t i = 0; i < balls.size(); ++i) {
    s.ids.push_back("b" + std::to_string(i));
    BallState b = balls[i];
    classify(m, b);
    s.paths.push_back({Segment{0.0, b}});
    s.final.balls.push_back(advance(m, b, restTime));
  }
  s.final.ids = s.ids;
  s.restTime = restTime;
  return s;
}

BallState rollingBall(const Model& m, Vec2 p, Vec2 v) {
  BallState b;
  b.p = p;
  b.v = v;
  b.w = Vec3(-v.y() / m.ball.R, v.x() / m.ball.R, 0.0);
  return b;
}

std::string describe(const StressReport& r) {
  std::string s;
  for (size_t k = 0; k < r.failures.size(); ++k) {
    const StressCase& c = r.failures[k];
    const StressOutcome& o = r.failureOutcomes[k];
    s += c.family + " " + std::to_string(c.copy) + "/" + std::to_string(c.index) + " (" + c.label + "): overlap " +
        std::to_string(o.maxOverlap) + ", off " + std::to_string(o.maxOffTable) + ", warnings " +
        std::to_string(o.warnings.total()) + (o.ended ? "" : ", did not end") +
        (o.rejected ? ", rejected: " + o.error : "") + "\n";
  }
  return s;
}
}  // namespace

TEST_CASE("the exact checker finds a pass-through between samples", "[stress]") {
  Model m = hanModel();
  // two balls crossing head on with no collision: overlap 2R at the crossing, whatever the
  // sampling would have seen
  Simulation s = handMade(m, {rollingBall(m, {0.5, 0.6}, {2.0, 0.0}), rollingBall(m, {1.5, 0.6}, {-2.0, 0.0})}, 0.5);
  StressOutcome o = checkShotExact(m, s);
  CHECK(o.maxOverlap == Approx(2 * m.ball.R).margin(1e-6));
  CHECK(o.overlap());
  // a grazing pass-through 1e-6 m deep between the balls' paths
  Simulation g = handMade(
      m, {rollingBall(m, {0.5, 0.6}, {2.0, 0.0}), rollingBall(m, {1.0, 0.6 + 2 * m.ball.R - 1e-6}, {0, 0})}, 0.5);
  CHECK(checkShotExact(m, g).maxOverlap == Approx(1e-6).margin(1e-12));
}

TEST_CASE("the exact checker finds a ball through a cushion", "[stress]") {
  Model m = hanModel();
  Simulation s = handMade(m, {rollingBall(m, {2.0, 0.6}, {3.0, 0.0})}, 0.5);
  StressOutcome o = checkShotExact(m, s);
  CHECK(o.offTable());
  CHECK(o.maxOffTable > 0.5);
  // and stays quiet on a real shot
  Simulation ok = simulate(m, [&] {
    State st;
    st.ids = {"a"};
    st.balls = {rollingBall(m, {2.0, 0.6}, {3.0, 0.0})};
    return st;
  }());
  StressOutcome r = checkShotExact(m, ok);
  CHECK_FALSE(r.offTable());
  CHECK(r.ended);
  CHECK(r.clean(totalEnergy(m, ok.final)));
}

TEST_CASE("stress cases are reproducible and round-trip through scene files", "[stress]") {
  StressCase a = randomStressCase(7, 123), b = randomStressCase(7, 123);
  REQUIRE(a.initial.balls.size() == b.initial.balls.size());
  for (size_t i = 0; i < a.initial.balls.size(); ++i) {
    CHECK(a.initial.balls[i].p == b.initial.balls[i].p);
    CHECK(a.initial.balls[i].v == b.initial.balls[i].v);
    CHECK(a.initial.balls[i].w == b.initial.balls[i].w);
  }
  for (const StressCase& c : {a, adversarialStressCases(3, 1)[57]}) {
    Scene sc = parseScene(stressCaseJson(c), "case.json");
    REQUIRE(sc.initial.balls.size() == c.initial.balls.size());
    CHECK(sc.model.table.length == c.model.table.length);
    CHECK(sc.model.ball.R == c.model.ball.R);
    for (size_t i = 0; i < c.initial.balls.size(); ++i) {
      CHECK(sc.initial.balls[i].p == c.initial.balls[i].p);
      CHECK(sc.initial.balls[i].v == c.initial.balls[i].v);
      CHECK(sc.initial.balls[i].w == c.initial.balls[i].w);
    }
  }
}

TEST_CASE("every adversarial family is present", "[stress]") {
  std::vector<StressCase> cases = adversarialStressCases(1, 0);
  for (const std::string& f : adversarialFamilies()) {
    long count = 0;
    for (const StressCase& c : cases) count += c.family == f;
    INFO(f);
    CHECK(count >= 20);
  }
}

TEST_CASE("random and adversarial shots keep every invariant (fast subset)", "[stress]") {
  StressOptions opt;
  opt.shots = 3000;
  opt.seed = 2026;
  opt.adversarial = true;
  opt.adversarialRepeat = 2;  // the exact set and one jittered copy
  StressReport r = runStress(opt);
  INFO("shots " << r.total.shots << ", events " << r.total.events << "\n" << describe(r));
  CHECK(r.total.shots > 10000);
  CHECK(r.total.overlaps == 0);
  CHECK(r.total.offTable == 0);
  CHECK(r.total.energyGain == 0);
  CHECK(r.total.notEnded == 0);
  CHECK(r.total.nonFinite == 0);
  CHECK(r.total.warnings == 0);
  CHECK(r.total.rejected == 0);
}
