// Time alignment: where the strike lies on the measurement's clock.
//
// The cue ball is the first ball whose centre leaves its first measured position by more than a
// threshold (5 sigma, at least 3 mm). A line fitted to its first moving samples, run back to the
// rest position, gives the strike time (clamped between the last rest sample and the first
// moving one), the direction and the speed right after the strike. alignTime() then refines the
// offset between the clocks by minimising the cue ball's position error over its first moments.
#pragma once
#include <string>
#include <vector>

#include "carom/measure/track.h"
#include "carom/physics/evolve.h"

namespace carom {

struct StrikeEstimate {
  bool found = false;
  int ball = -1;             // index into the scene ids
  double t = 0.0;            // strike time on the measurement clock, s
  double tRest = 0.0;        // time of the last sample at rest before it, s
  double tMove = 0.0;        // time of the first moving sample, s
  Vec2 p = Vec2::Zero();     // rest position before the strike, m
  Vec2 v = Vec2::Zero();     // velocity right after the strike, m/s
  double aimDeg = 0.0;       // direction of v, deg from +x
};

StrikeEstimate estimateStrike(const Measurement& m, const std::vector<std::string>& ids, double sigma);

// The offset (measurement time of simulated t = 0) that minimises the position error of
// `ball` over [guess, guess + window] of measured time, searched within guess +- range.
double alignTime(const Model& model, const Shot& shot, const Measurement& m, int ball, double guess,
                 double window = 0.5, double range = 0.1);

}  // namespace carom
