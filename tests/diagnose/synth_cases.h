// Synthetic datasets for the dataset tests: the three balls of the match table as the template
// of `carom synth --dataset`, and its options for tracking-like shots.
#pragma once
#include <cstdint>

#include "carom/diagnose/synth_dataset.h"

namespace carom::test {

inline const char* kSynthTemplate = R"({
  "table": {"preset": "match"},
  "balls": [ {"id": "white", "pos": [0.5, 0.5]}, {"id": "yellow", "pos": [1.5, 0.7]}, {"id": "red", "pos": [2.0, 1.0]} ],
  "physics": {"preset": "match"}
})";

// `shots` shots struck at minSpeed..maxSpeed m/s, sampled like a tracker (50 Hz, 0.5 mm noise,
// 1 mm rounding, 2 mm thinning)
inline SynthDatasetOptions trackingLike(int shots, std::uint64_t seed, double minSpeed, double maxSpeed) {
  SynthDatasetOptions o;
  o.shots = shots;
  o.seed = seed;
  o.minSpeed = minSpeed, o.maxSpeed = maxSpeed;
  o.track.fps = 50, o.track.noise = 0.0005, o.track.round = 0.001, o.track.minMove = 0.002;
  return o;
}

}  // namespace carom::test
