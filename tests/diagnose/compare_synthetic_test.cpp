// The comparison against measurements made by carom's own simulator plus noise: when the model
// matches, the RMSE is the noise; when one parameter differs, the first divergence sits at the
// event where that parameter first acts.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <sstream>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/noise.h"
#include "carom/measure/formats.h"
#include "carom/physics/sample.h"
#include "fixtures.h"

using namespace carom;

namespace {
// a three-cushion shot on the match table: white off the top rail into the red, then the right
// and bottom rails into the yellow (scenes/match_three_cushion.json)
std::string sceneJson(const std::string& params = "", const std::string& cuePoint = "RF") {
  return R"({"table": {"preset": "match"},
    "balls": [{"id": "white", "pos": [0.45, 1.05]}, {"id": "red", "pos": [1.55, 1.20]},
              {"id": "yellow", "pos": [2.40, 0.30]}],
    "shot": {"ball": "white", "stroke_force": 400, "aim_deg": 37, "cue_point": ")" +
      cuePoint + R"("},
    "physics": {"preset": "match", "params": {)" +
      params + R"(}}})";
}

struct Synth {
  double fps = 120.0;
  double sigma = 0.001;   // per-axis position noise, m
  double drop = 0.1;      // fraction of frames lost (whole frames), plus half as many single-ball gaps
  double shift = 0.3137;  // measurement time of the strike, s (off the frame grid)
  unsigned seed = 1;
};

// What a tracker would give for the shot of `truth`: frames from before the strike to rest,
// Gaussian noise, dropped frames, gaps, and a clock that does not start at the strike.
Measurement synthesize(const Scene& truth, const Synth& o) {
  const Simulation shot = test::run(truth);
  const auto frames = sampleFrames(truth.model, shot, o.fps);
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> noise(0.0, o.sigma);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<RawSample> rows;
  auto add = [&](double t, const std::vector<Vec2>& ps) {
    if (u(rng) < o.drop) return;  // the whole frame is lost
    for (size_t b = 0; b < ps.size(); ++b) {
      RawSample r{t, truth.initial.ids[b], ps[b].x() + noise(rng), ps[b].y() + noise(rng), int(rows.size() + 2)};
      if (u(rng) < 0.5 * o.drop) r.x = r.y = NAN;  // this ball was not found in this frame
      rows.push_back(r);
    }
  };
  std::vector<Vec2> rest;
  for (const BallState& b : truth.initial.balls) rest.push_back(b.p);
  const int before = int(std::floor(o.shift * o.fps));
  for (int k = before; k >= 1; --k) add(o.shift - k / o.fps, rest);
  for (const Frame& f : frames) {
    std::vector<Vec2> ps;
    for (const BallState& b : f.balls) ps.push_back(b.p);
    add(f.t + o.shift, ps);
  }
  return buildMeasurement(std::move(rows), "synthetic", "carom");
}
}  // namespace

TEST_CASE("the RMSE equals the noise when the model matches (60, 120, 600 fps, dropped frames)", "[diagnose]") {
  const Scene sc = test::scene(sceneJson());
  const double sigma = 0.001, noise2d = std::sqrt(2.0) * sigma;
  for (double fps : {60.0, 120.0, 600.0}) {
    Synth o;
    o.fps = fps;
    o.seed = unsigned(fps);
    Measurement m = synthesize(sc, o);
    checkAgainstScene(m, sc.model, sc.initial.ids);
    const CompareRun run = compareScene(sc, m);  // the clock offset is estimated
    const Comparison& c = run.comparison;
    INFO("fps " << fps << ": rmse " << c.rmse * 1e3 << " mm, noise floor " << c.noiseFloor * 1e3 << " mm, offset "
                << c.timeOffset << ", cushions measured " << c.measuredReading.cushionSequence() << ", simulated "
                << c.simulatedReading.cushionSequence());
    CHECK(std::abs(c.rmse / noise2d - 1.0) < 0.10);
    CHECK(std::abs(c.noiseFloor / noise2d - 1.0) < 0.10);
    CHECK(std::abs(c.timeOffset - o.shift) < 1e-3);
    CHECK_FALSE(c.firstDivergence.has_value());
    CHECK(c.sequenceMatches);
    for (const BallErrors& b : c.balls) CHECK(b.rmse < 1.3 * noise2d);
  }
}

TEST_CASE("the noise floor is read from the data alone", "[diagnose]") {
  const Scene sc = test::scene(sceneJson());
  for (double sigma : {0.0003, 0.001, 0.003}) {
    Synth o;
    o.sigma = sigma;
    o.seed = 7;
    const Measurement m = synthesize(sc, o);
    const NoiseEstimate e = estimateNoise(m);
    INFO("sigma " << sigma << " estimated " << e.sigma);
    CHECK(std::abs(e.sigma / sigma - 1.0) < 0.10);
    CHECK(e.rms == Approx(std::sqrt(2.0) * e.sigma));
  }
  // a noiseless track of constant acceleration has no noise; too few samples give no estimate
  Track t{"white", {}, {}};
  for (int k = 0; k < 30; ++k) t.samples.push_back({k * 0.01, Vec2(0.3 + 1.5 * k * 0.01 - 0.3 * k * k * 1e-4, 0.4)});
  CHECK(estimateNoise(t).sigma < 1e-9);
  Track few{"white", {{0.0, Vec2(1, 1)}, {0.1, Vec2(1.1, 1)}}, {}};
  CHECK(estimateNoise(few).windows == 0);
}

TEST_CASE("fitting the initial state brings an unknown strike down to the noise", "[diagnose]") {
  // the scene the user has: balls where the data starts, no strike known
  const Scene truth = test::scene(sceneJson());
  const Scene blank = test::scene(R"({"table": {"preset": "match"},
    "balls": [{"id": "white", "pos": [0.45, 1.05]}, {"id": "red", "pos": [1.55, 1.20]},
              {"id": "yellow", "pos": [2.40, 0.30]}], "physics": {"preset": "match"}})");
  Synth o;
  o.fps = 120.0;
  o.seed = 11;
  Measurement m = synthesize(truth, o);
  checkAgainstScene(m, blank.model, blank.initial.ids);
  const double noise2d = std::sqrt(2.0) * o.sigma;
  const State struck = truth.struck();
  const BallState& want = struck.balls[0];
  SECTION("early window: the first events fix the strike, the rest tests the physics") {
    CompareRunOptions ro;
    ro.fitInitial = true;
    ro.fit.window = 0.0;
    const CompareRun run = compareScene(blank, m, ro);
    REQUIRE(run.fit.has_value());
    REQUIRE(run.fit->ok);
    CHECK(run.usedFit);
    const Comparison& c = run.comparison;
    INFO("rmse " << c.rmse * 1e3 << " mm, in the window " << run.fit->rmse * 1e3 << " mm, fit " << run.fit->seconds
                 << " s, " << run.fit->evals << " simulations");
    CHECK(std::abs(run.fit->rmse / noise2d - 1.0) < 0.10);  // within the fitted window
    CHECK(c.rmse < 2.5 * noise2d);                          // small spin errors grow later
    CHECK(std::abs(c.timeOffset - o.shift) < 2e-3);
    CHECK((run.initial.balls[0].v - want.v).norm() < 0.05 * want.v.norm());
    CHECK(c.sequenceMatches);
  }
  SECTION("the whole measurement (default): the RMSE is the noise") {
    CompareRunOptions ro;
    ro.fitInitial = true;
    const CompareRun run = compareScene(blank, m, ro);
    REQUIRE(run.fit->ok);
    const Comparison& c = run.comparison;
    INFO("rmse " << c.rmse * 1e3 << " mm, fit " << run.fit->seconds << " s, " << run.fit->evals << " simulations");
    CHECK(std::abs(c.rmse / noise2d - 1.0) < 0.10);
    const BallState& got = run.initial.balls[0];
    CHECK((got.v - want.v).norm() < 0.05 * want.v.norm());
    CHECK((got.w - want.w).norm() < 0.15 * want.w.norm());
    CHECK_FALSE(c.firstDivergence.has_value());
    CHECK(c.sequenceMatches);
  }
}

TEST_CASE("a perturbed parameter diverges at the event where it first acts", "[diagnose]") {
  const Scene model = test::scene(sceneJson());
  auto divergence = [&](const std::string& params, const std::string& cuePoint = "RF") {
    const Scene truth = test::scene(sceneJson(params, cuePoint));
    const Scene base = test::scene(sceneJson("", cuePoint));
    Synth o;
    o.fps = 120.0;
    o.seed = 3;
    Measurement m = synthesize(truth, o);
    checkAgainstScene(m, base.model, base.initial.ids);
    CompareRunOptions ro;
    ro.timeOffset = o.shift;  // the strike is known: only the physics differs
    CompareRun run = compareScene(base, m, ro);
    // the truth's own events, on the measurement clock
    const Simulation shot = test::run(truth);
    return std::make_pair(run, shot);
  };
  auto firstOf = [](const Simulation& shot, EventType type, int ball) {
    for (const Event& e : shot.events)
      if (e.type == type && (e.ball == ball || e.other == ball)) return e;
    FAIL("no such event");
    return Event{};
  };

  SECTION("rail restitution: the first cushion contact") {
    auto [run, truth] = divergence(R"("e_rail": 0.85)");
    const Comparison& c = run.comparison;
    REQUIRE(c.firstDivergence.has_value());
    const Divergence& d = *c.firstDivergence;
    INFO(d.sentence);
    const Event cushion = firstOf(truth, EventType::BallCushion, 0);
    CHECK(d.event == "1st cushion of white (" + std::string(cushionName(cushion.cushion)) + ")");
    CHECK(std::abs(d.eventTime - (cushion.t + 0.3137)) < 0.02);
    CHECK(d.t > d.eventTime);
    CHECK(c.firstDivergence->ball == 0);
  }
  SECTION("ball restitution: the first ball-ball contact") {
    auto [run, truth] = divergence(R"("e_ball": 0.70)");
    const Comparison& c = run.comparison;
    REQUIRE(c.firstDivergence.has_value());
    const Divergence& d = *c.firstDivergence;
    INFO(d.sentence);
    const Event contact = firstOf(truth, EventType::BallBall, 0);
    CHECK(d.event ==
          std::string(model.initial.ids[size_t(contact.ball)]) + " hits " + model.initial.ids[size_t(contact.other)]);
    CHECK(std::abs(d.eventTime - (contact.t + 0.3137)) < 0.02);
  }
  SECTION("cloth friction acts from the strike on (a draw shot slides long)") {
    auto [run, truth] = divergence(R"("mu_cloth": 0.12)", "D");
    const Comparison& c = run.comparison;
    REQUIRE(c.firstDivergence.has_value());
    INFO(c.firstDivergence->sentence);
    CHECK(c.firstDivergence->event == "strike of white");
  }
}
