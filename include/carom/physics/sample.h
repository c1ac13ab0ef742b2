// Ball states at a fixed frame rate (what renderers and comparisons read).
#pragma once
#include <vector>

#include "carom/physics/evolve.h"

namespace carom {

struct Frame {
  double t = 0.0;
  std::vector<BallState> balls;  // same order as Simulation::ids, orientation included
};

// Samples at t = t0 + k / fps for k = 0, 1, ... up to `until` (s; a negative value means the
// rest time, the last frame being the first one at or after rest).
std::vector<Frame> sampleFrames(const Model& model, const Simulation& shot, double fps, double until = -1.0);

}  // namespace carom
