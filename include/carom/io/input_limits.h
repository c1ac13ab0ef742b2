// Limits on what a scene or a flag may ask for, beyond which the input is a mistake (a unit
// slip: mm/s for m/s, ms for s) or would not fit on a disk. The scene reader and the commands
// that write frames refuse values beyond them with a message naming the key.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>

#include "carom/core/error.h"

namespace carom {

struct InputLimits {
  // m/s. The fastest cue-ball speeds a player reaches are break shots at 11-13 m/s; three-cushion
  // power shots stay under 8 m/s. 15 m/s is above every real stroke, so a larger ball speed
  // (balls[].vel, or what a shot's speed / cue_speed / impulse / stroke_force gives) is a unit
  // mistake, not a shot.
  double ballSpeed = 15.0;
  // m/s, the surface speed |w| R of a spin. A strike at ballSpeed with the tip at the edge of
  // the ball gives |w| R = 5/2 x 15 m/s x 1 = 37.5 m/s (Han's strike, docs/cue-strike.md);
  // 40 m/s lets every such strike through and refuses spins no cue can give.
  double spinSurfaceSpeed = 40.0;
  // 1/s. High-speed cameras used on billiards run at 600-1000 frames/s (Han's FASTCAM at 600);
  // 100 000 leaves room for numerical checks and refuses a slip such as 1e7.
  double fps = 100000.0;
  // s. The evolver stops any shot at 600 s (EvolveOptions::maxTime); frames beyond that would
  // repeat the last state.
  double until = 600.0;
  // rows of a trajectory CSV (one per ball and frame), about 100 bytes each: 10 million rows are
  // about 1 GB, more than any analysis of one shot needs. Checked before sampling.
  double trajectoryRows = 1e7;
  // images of `carom render` (PNG frames or video frames): 36 000 are 20 min at 30 frames/s.
  double renderFrames = 36000.0;
};

inline constexpr InputLimits kInputLimits{};

}  // namespace carom

namespace carom {

// Refuses, before anything is sampled, frames that would exceed `limit` items: `perFrame` items
// (balls for a trajectory, 1 for images) per frame at `fps` over `duration` s. `where` names the
// key or flag, `what` the items ("trajectory rows", "frames").
inline void checkFrameBudget(double fps, double duration, double perFrame, double limit, const char* what,
                             const std::string& where) {
  const double n = (std::floor(fps * duration) + 1.0) * perFrame;
  if (n <= limit) return;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%.3g %s (%g frames/s over %.3g s) exceed the limit of %.3g: lower the frame rate "
                "or the duration (docs/bad-inputs.md)",
                n, what, fps, duration, limit);
  throw InputError(where, buf);
}

}  // namespace carom
