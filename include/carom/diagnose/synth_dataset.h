// Synthetic datasets: many shots on one table sharing hidden physics, laid out like a tracked
// dataset (DIR/shots/NNN/{scene.json,measured.csv}, docs/diagnosis.md "A dataset"), with the
// truth written apart (DIR/truth.json). The scenes carry only the balls' positions, the table
// and the physics the analysis is told about, like real tracked shots; the strikes, the hidden
// effects and their values are only in truth.json. Users test their pipeline on it; the tests
// and the calibration benchmarks of the fits use it.
//
// Each shot: the balls placed uniformly on the bed (clear of the cushions and of each other),
// the first ball struck; most strikes aim at an object ball with a random cut (so ball-ball
// contacts, and the effects they show, are common), the rest in a random direction; the speed,
// tip offset and aim come from one seeded generator, so the same options give the same dataset
// on any machine.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"

namespace carom {

struct SynthDatasetOptions {
  int shots = 20;               // number of shots
  std::uint64_t seed = 1;       // seed of the shots (positions, strikes) and of every shot's noise
  double minSpeed = 1.5;        // ball speed after the strike, m/s: uniform in [minSpeed, maxSpeed]
  double maxSpeed = 4.5;
  double maxOffset = 0.5;       // tip offset, ball radii: uniform over the disc of this radius
  double aimAtBall = 0.75;      // share of strikes aimed at an object ball (the rest: any direction)
  double maxDuration = 20.0;    // s: shots are simulated at most this long
  SynthOptions track;           // sampling, noise, rounding and thinning of every shot (seed per shot)
};

// One generated shot: what the analysis sees and what was hidden from it.
struct SynthShot {
  std::string name;     // "001", "002", ...
  State before;         // the balls at rest before the strike
  Strike strike;        // the strike (speed given)
  Measurement measured;
  double restTime = 0.0;  // s after the strike
};

// Generates the shots: `scene` gives the table, the balls (ids; their positions are redrawn)
// and the physics the analysis is told about; `hidden` is applied on top for the simulation.
std::vector<SynthShot> synthesizeDataset(const Scene& scene, const std::vector<HiddenEffect>& hidden,
                                         const SynthDatasetOptions& opt);

// Writes the dataset under `dir` (created; it must not exist or be empty): shots/NNN/scene.json
// (the template's table and physics, the balls' positions, no strike), shots/NNN/measured.csv,
// shots.csv (shot, cue_ball, samples, duration_s) and truth.json (the hidden effects, their
// values and every shot's strike). Everything is written into DIR.tmp-* and renamed at the end,
// so a run that dies leaves no half-made dataset. `sceneText` is the template scene file's text.
void writeSynthDataset(const std::string& dir, const std::string& sceneText, const std::string& sceneSource,
                       const Scene& scene, const std::vector<std::string>& hiddenSpecs,
                       const std::vector<HiddenEffect>& hidden, const SynthDatasetOptions& opt,
                       const std::vector<SynthShot>& shots);

}  // namespace carom
