// Random cue strikes measured with nothing hidden, shared by the strike-fit tests and the sweep in
// bench/strike_fit_bench.cpp: three balls placed at random on a `han2005` or `match` table, a
// strike of 1.5-4 m/s with tip offsets within 0.5 R, seen at a frame rate with 1 mm noise and
// drops, or like a tracker (50 Hz, 1 mm grid, a row only after a 2 mm move).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "carom/physics/evolve.h"

namespace carom::test {

enum class Sampling { Fps50, Fps120, Fps600, Tracking };

inline const char* samplingName(Sampling s) {
  switch (s) {
    case Sampling::Fps50: return "50 fps";
    case Sampling::Fps120: return "120 fps";
    case Sampling::Fps600: return "600 fps";
    case Sampling::Tracking: return "tracking";
  }
  return "";
}

struct StrikeCase {
  std::string name;         // "match 50 fps seed 3"
  Scene scene;              // the truth: balls, table, physics and the strike
  Measurement measured;     // what the analysis gets
  double strikeTime = 0.0;  // measurement time of the strike, s
};

inline StrikeCase makeStrikeCase(std::uint64_t seed, bool match, Sampling sampling) {
  std::mt19937_64 rng(seed * 7919 + (match ? 1 : 0));
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53; };
  const double L = match ? 2.84 : 2.54, W = match ? 1.42 : 1.27, R = match ? 0.03075 : 0.03275;
  // three balls at least 3 R from the cushions and 4 R from each other
  double p[3][2];
  for (int i = 0; i < 3; ++i) {
    for (bool ok = false; !ok;) {
      p[i][0] = uniform(3 * R, L - 3 * R), p[i][1] = uniform(3 * R, W - 3 * R);
      ok = true;
      for (int j = 0; j < i; ++j) ok = ok && std::hypot(p[i][0] - p[j][0], p[i][1] - p[j][1]) > 4 * R;
    }
  }
  const double speed = uniform(1.5, 4.0), aim = uniform(0.0, 360.0);
  const double r = 0.5 * std::sqrt(uniform(0.0, 1.0)), phi = uniform(0.0, 2.0 * std::numbers::pi);
  char json[1024];
  std::snprintf(json, sizeof json,
                R"({"table": {"preset": "%s"}, "physics": {"preset": "%s"},
  "balls": [{"id": "white", "pos": [%.4f, %.4f]}, {"id": "yellow", "pos": [%.4f, %.4f]},
            {"id": "red", "pos": [%.4f, %.4f]}],
  "shot": {"ball": "white", "speed": %.4f, "aim_deg": %.3f, "side": %.4f, "height": %.4f}})",
                match ? "match" : "han2005", match ? "match" : "han2005", p[0][0], p[0][1], p[1][0], p[1][1], p[2][0],
                p[2][1], speed, aim, r * std::cos(phi), r * std::sin(phi));
  StrikeCase c;
  c.name = std::string(match ? "match " : "han2005 ") + samplingName(sampling) + " seed " + std::to_string(seed);
  c.scene = parseScene(json, c.name);
  EvolveOptions eo;
  eo.strikeBall = 0;
  const Simulation shot = simulate(c.scene.model, c.scene.struck(), eo);
  SynthOptions so;
  so.seed = seed;
  c.strikeTime = uniform(-0.5, 0.5);
  so.strikeTime = c.strikeTime;
  if (sampling == Sampling::Tracking) {
    so.fps = 50.0, so.round = 0.001, so.minMove = 0.002;
  } else {
    so.fps = sampling == Sampling::Fps50 ? 50.0 : sampling == Sampling::Fps120 ? 120.0 : 600.0;
    so.noise = 0.001, so.drop = 0.02, so.before = 0.1;
  }
  c.measured = synthesize(c.scene.model, shot, so);
  return c;
}

}  // namespace carom::test
