// Holding a scene's given initial state (fit_initial.h: InitialFitOptions::hold, holdInitialState;
// dataset.h: sceneStrikeFit with givenState): a scene whose balls are given velocities and spins
// is simulated from that state as it is, only the clock offset fitted.
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/core/error.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/fit.h"
#include "carom/diagnose/synth.h"
#include "carom/io/simulate_scene.h"
#include "fixtures.h"

using namespace carom;

namespace {
// white given a velocity and a side and follow spin that no centred strike of that speed gives
const char* kGiven = R"({
  "table": {"preset": "han2005"},
  "balls": [ {"id": "white", "pos": [0.60, 0.40], "vel": [1.6, 0.7], "spin": [-10, 40, 30]},
             {"id": "yellow", "pos": [1.90, 0.95]}, {"id": "red", "pos": [0.95, 1.0]} ],
  "physics": {"preset": "han2005"}
})";

FitCase caseOf(const Scene& sc, const Measurement& m) {
  FitCase c;
  c.name = "given";
  c.model = sc.model;
  c.before = sc.initial;
  c.measured = m;
  return c;
}
}  // namespace

TEST_CASE("a scene's given velocities and spins held: simulated as given, the clock offset fitted", "[diagnose][fit]") {
  const Scene sc = test::scene(kGiven);
  SynthOptions so;
  so.noise = 0.0005;
  so.fps = 120.0;
  so.strikeTime = 0.2;  // the shot starts 0.2 s into the measurement clock
  so.seed = 4;
  const Measurement m = synthesize(sc.model, simulate(sc), so);
  std::vector<FitCase> cases = {caseOf(sc, m)};
  // without asking, a scene with no strike has nothing to hold
  CHECK_THROWS_AS(sceneStrikeFit(sc, cases[0]), InputError);
  const InitialFit held = sceneStrikeFit(sc, cases[0], true);
  REQUIRE(held.stateGiven);
  CHECK(held.ball == 0);
  CHECK(*held.strike.speed == Approx(std::hypot(1.6, 0.7)));
  // holdInitialState: the state as given, the offset found
  InitialFitOptions io;
  io.hold = std::make_shared<const InitialFit>(held);
  const InitialFit f = fitInitialState(sc.model, sc.initial, m, io);
  CHECK(f.stateGiven);
  CHECK(f.state.balls[0].w.z() == 30.0);
  CHECK(f.state.balls[0].v.x() == 1.6);
  CHECK(f.timeOffset == Approx(0.2).margin(1e-3));
  CHECK(f.rmse == Approx(0.0005).epsilon(0.2));
  CHECK(f.evals < 40);  // one simulation and the offset's steps, no strike search
  // a fit of the physics with it held: the start stays as given, the error stays at the noise
  FitOptions fo;
  fo.holdStrike = true;
  fo.initial.hold = io.hold;
  const std::vector<InitialFit> init = {held};
  const FitResult r = fitPhysics(cases, {}, fo, &init);
  REQUIRE(r.cases.size() == 1);
  CHECK(r.cases[0].initial.stateGiven);
  CHECK(r.cases[0].initial.state.balls[0].w.y() == 40.0);
  CHECK(r.cases[0].initial.state.balls[0].w.x() == -10.0);
  CHECK(r.rmse == Approx(0.0005).epsilon(0.2));
  // fit.json marks it, and a later fit does not take it for a strike
  const nlohmann::json j = fitJson(r, cases);
  CHECK(j["shots"]["given"]["state_given"] == true);
}

TEST_CASE("a held strike under another model: its state follows that model's strike", "[diagnose][fit]") {
  const Scene sc = test::scene(R"({
    "table": {"preset": "han2005"},
    "balls": [ {"id": "white", "pos": [0.60, 0.40]}, {"id": "red", "pos": [1.5, 0.9]} ],
    "shot": {"ball": "white", "speed": 2.0, "aim_deg": 25, "cue_point": "RF"},
    "physics": {"preset": "han2005"}
  })");
  SynthOptions so;
  so.noise = 0.0005;
  so.fps = 100.0;
  const Measurement m = synthesize(sc.model, simulate(sc), so);
  FitCase c = caseOf(sc, m);
  const InitialFit held = sceneStrikeFit(sc, c);
  CHECK_FALSE(held.stateGiven);
  InitialFitOptions io;
  io.hold = std::make_shared<const InitialFit>(held);
  const InitialFit f = fitInitialState(sc.model, sc.initial, m, io);
  // the state is the strike's (Han's cue point RF: right side, follow)
  CHECK((f.state.balls[0].v - sc.struck().balls[0].v).norm() < 1e-12);
  CHECK((f.state.balls[0].w - sc.struck().balls[0].w).norm() < 1e-12);
  CHECK(f.state.balls[0].w.z() > 0.0);
  CHECK(f.timeOffset == Approx(0.0).margin(1e-3));
}
