// Shots measured with a known truth for the fit and diagnosis tests: a bundled scene simulated
// with `hidden` switched on and sampled like a tracker; the case keeps the scene as written.
#pragma once
#include <cstdint>
#include <string>

#include "carom/diagnose/fit.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "carom/physics/evolve.h"

namespace carom::test {

inline FitCase measuredCase(const std::string& scene, const std::string& hidden, std::uint64_t seed = 7,
                            double noise = 0.001, double fps = 120.0, double drop = 0.02) {
  Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/" + scene);
  FitCase c;
  c.name = scene.substr(0, scene.size() - 5);
  c.model = sc.model;  // the analysis gets the scene as written
  c.before = sc.initial;
  if (!hidden.empty()) applyHiddenEffects(sc.model, {parseHiddenEffect(hidden)});
  EvolveOptions eo;
  eo.strikeBall = sc.strike->ball;
  const Simulation shot = simulate(sc.model, sc.struck(), eo);
  SynthOptions so;
  so.noise = noise, so.fps = fps, so.drop = drop, so.seed = seed;
  c.measured = synthesize(sc.model, shot, so);
  return c;
}

}  // namespace carom::test
