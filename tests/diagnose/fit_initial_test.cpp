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
  EvolveOptions eo;
  eo.strikeBall = 0;
  const Simulation shot = simulate(sc.model, sc.struck(), eo);
  SynthOptions so;
  so.fps = 50.0, so.noise = 0.001, so.seed = 11, so.before = 0.1, so.strikeTime = 0.013;
  Measurement m = synthesize(sc.model, shot, so);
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
