// The strike fit: on shots with nothing hidden it must reach the noise floor over the whole shot
// and find the clock; on a shot whose rail law is hidden it must leave the first free run right,
// so that the comparison blames the first cushion, not the strike.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/diagnose/noise.h"
#include "carom/diagnose/synth.h"
#include "strike_cases.h"

using namespace carom;

namespace {
// the scene's own strike simulated (the struck ball the scene names) and measured as `so` says
Measurement measuredShot(const Scene& sc, const SynthOptions& so) {
  EvolveOptions eo;
  eo.strikeBall = sc.strike->ball;
  return synthesize(sc.model, simulate(sc.model, sc.struck(), eo), so);
}
}  // namespace

TEST_CASE("fitInitialState: random strikes with nothing hidden reach the noise floor", "[diagnose][fit_initial]") {
  using test::Sampling;
  // both presets, every sampling; the sweep over 40 shots is bench/strike_fit_bench.cpp
  const auto [seed, match, sampling] = GENERATE(table<int, bool, Sampling>({
      {1, false, Sampling::Fps50},
      {2, true, Sampling::Fps120},
      {3, false, Sampling::Fps600},
      {4, true, Sampling::Tracking},
      {5, false, Sampling::Tracking},
      {6, true, Sampling::Fps50},
  }));
  const test::StrikeCase c = test::makeStrikeCase(std::uint64_t(seed), match, sampling);
  INFO(c.name);
  const InitialFit f = fitInitialState(c.scene.model, c.scene.initial, c.measured);
  REQUIRE(f.ok);
  CHECK(f.ball == 0);
  // rounding to 1 mm alone leaves 1 mm / sqrt(6) = 0.41 mm (2-D RMS); on such rows the estimate
  // of the floor scatters around that
  const double floor =
      std::max(estimateNoise(c.measured).rms, sampling == Sampling::Tracking ? 0.001 / std::sqrt(6.0) : 0.0);
  CHECK(f.rmse <= 1.3 * floor);
  CHECK(f.timeOffset == Approx(c.strikeTime).margin(0.004));
}

TEST_CASE("compare: with a hidden rail law the model leaves the data at the first cushion", "[diagnose][fit_initial]") {
  // the strike and the cloth are exact up to white's first cushion; the cushion law is not
  const Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json");
  Scene truth = sc;
  applyHiddenEffects(truth.model, {parseHiddenEffect("rail_constant:e=0.8,mu=0.1")});
  EvolveOptions eo;
  eo.strikeBall = truth.strike->ball;
  const Simulation shot = simulate(truth.model, truth.struck(), eo);
  SynthOptions so;
  so.noise = 0.001, so.fps = 120.0, so.drop = 0.02, so.seed = 7;
  const Measurement m = synthesize(truth.model, shot, so);
  struct Way {
    const char* name;
    bool fit;
    std::optional<double> offset;
  };
  for (const Way& w : {Way{"scene's strike, offset aligned", false, {}}, Way{"fitted strike and offset", true, {}},
                       Way{"fitted strike, offset 0", true, 0.0}}) {
    INFO(w.name);
    CompareRunOptions o;
    o.fitInitial = w.fit;
    o.timeOffset = w.offset;
    const CompareRun run = compareScene(sc, m, o);
    CHECK(run.comparison.timeOffset == Approx(0.0).margin(0.002));
    REQUIRE(run.comparison.firstDivergence);
    CHECK(run.comparison.firstDivergence->event.rfind("1st cushion of white", 0) == 0);
  }
}

TEST_CASE("fitInitialState: a cushion before the first moving row does not turn the aim", "[diagnose][fit_initial]") {
  // white 7 cm from the left cushion, aimed into it: at 50 Hz its first moving row is already
  // past the cushion, so the first samples show the outgoing direction, not the aim; and with
  // its first rows lost (the track starts after the strike) the data start away from where the
  // scene puts it
  const double aim = GENERATE(150.0, 205.0, 120.0);
  const bool lostRows = GENERATE(false, true);
  char json[640];
  std::snprintf(json, sizeof json,
                R"({"table": {"preset": "han2005"}, "physics": {"preset": "han2005"},
  "balls": [{"id": "white", "pos": [0.10, 0.60]}, {"id": "yellow", "pos": [1.60, 0.40]},
            {"id": "red", "pos": [1.20, 1.00]}],
  "shot": {"ball": "white", "speed": 3.5, "aim_deg": %.1f, "side": 0.2, "height": 0.1}})",
                aim);
  const Scene sc = parseScene(json, "near-cushion strike");
  SynthOptions so;
  so.fps = 50.0, so.noise = 0.001, so.seed = 11, so.before = 0.1, so.strikeTime = 0.013;
  Measurement m = measuredShot(sc, so);
  if (lostRows) {
    Track& w = *std::find_if(m.tracks.begin(), m.tracks.end(), [](const Track& t) { return t.ball == "white"; });
    std::erase_if(w.samples, [](const TrackSample& s) { return s.t < 0.02; });
  }
  INFO("aim " << aim << (lostRows ? ", rows before the strike lost" : ""));
  const InitialFit f = fitInitialState(sc.model, sc.initial, m);
  REQUIRE(f.ok);
  CHECK(std::remainder(f.strike.aimDeg - aim, 360.0) == Approx(0.0).margin(1.0));
  CHECK(f.strike.speed == Approx(3.5).epsilon(0.03));
  CHECK(f.timeOffset == Approx(0.013).margin(0.003));
  CHECK(f.rmse <= 1.3 * estimateNoise(m).rms);
}

TEST_CASE("fitInitialState: a cushion met straight on within the first frame does not halve the speed",
          "[diagnose][fit_initial]") {
  // white 14 cm from the bottom cushion, struck at 4.3 m/s almost straight into it and seen like
  // a tracker (50 Hz, 1 mm grid, a row only after a 2 mm move): its first moving row is on the
  // way in, the next already on the way out, so the rows after the first show a ball at a third
  // of the speed the run from rest needs (the aim stays, the speed does not)
  const double aim = GENERATE(267.7, 272.0, 262.0);
  char json[640];
  std::snprintf(json, sizeof json,
                R"({"table": {"preset": "match"}, "physics": {"preset": "match"},
  "balls": [{"id": "white", "pos": [0.465, 0.167]}, {"id": "yellow", "pos": [0.215, 0.431]},
            {"id": "red", "pos": [1.265, 1.158]}],
  "shot": {"ball": "white", "speed": 4.32, "aim_deg": %.1f, "side": 0.21, "height": 0.40}})",
                aim);
  const Scene sc = parseScene(json, "straight into a cushion");
  SynthOptions so;
  so.fps = 50.0, so.noise = 0.0005, so.round = 0.001, so.minMove = 0.002, so.seed = 21;
  const Measurement m = measuredShot(sc, so);
  INFO("aim " << aim);
  const InitialFit f = fitInitialState(sc.model, sc.initial, m);
  REQUIRE(f.ok);
  CHECK(std::remainder(f.strike.aimDeg - aim, 360.0) == Approx(0.0).margin(1.0));
  CHECK(f.strike.speed == Approx(4.32).epsilon(0.03));
  CHECK(f.rmse <= 1.5e-3);  // the noise floor: 0.5 mm noise on a 1 mm grid
}

TEST_CASE("fitInitialState: the spin escape takes a strike left in a wrong spin basin to the floor",
          "[diagnose][fit_initial]") {
  // two shots of a synthetic dataset (`carom synth --dataset` of the match scene, seed 24, shots
  // 012 and 013, nothing hidden, tracking-like 50 Hz) whose strike fits without the escape
  // stopped at 67 and 25 mm with the right speed and aim but the wrong side spin
  struct Shot {
    double wx, wy, rx, ry, yx, yy, speed, aim, side, height;
    std::uint64_t seed;
  };
  const Shot shot = GENERATE(Shot{0.1891954943501471, 1.1875974504327846, 0.49003289781471904, 0.3968875989649181,
                                  1.8555725759086887, 0.7187465191150276, 4.478535770630373, -66.86510084529364,
                                  0.177113452405609, -0.40940217108923965, 24 * 1000003ULL + 12},
                             Shot{1.6915165823370093, 0.05975244952927185, 1.6518358147077263, 0.5820339506413025,
                                  2.6186527743726873, 0.7606446546168271, 3.4330384641383977, 92.51815313767574,
                                  0.09328543046677859, -0.20630054089037425, 24 * 1000003ULL + 13});
  char json[900];
  std::snprintf(json, sizeof json,
                R"({"table": {"preset": "match"}, "physics": {"preset": "match"},
  "balls": [{"id": "white", "pos": [%.17g, %.17g]}, {"id": "red", "pos": [%.17g, %.17g]},
            {"id": "yellow", "pos": [%.17g, %.17g]}],
  "shot": {"ball": "white", "speed": %.17g, "aim_deg": %.17g, "side": %.17g, "height": %.17g}})",
                shot.wx, shot.wy, shot.rx, shot.ry, shot.yx, shot.yy, shot.speed, shot.aim, shot.side, shot.height);
  const Scene sc = parseScene(json, "spin basin");
  SynthOptions so;
  so.fps = 50.0, so.noise = 0.0005, so.round = 0.001, so.minMove = 0.002, so.seed = shot.seed;
  const Measurement m = measuredShot(sc, so);
  INFO("white at (" << shot.wx << ", " << shot.wy << ")");
  InitialFitOptions o;
  o.spinEscape = true;
  const InitialFit f = fitInitialState(sc.model, sc.initial, m, o);
  REQUIRE(f.ok);
  CHECK(f.rmse <= 1.5e-3);
  CHECK(f.strike.side == Approx(shot.side).margin(0.03));
}
