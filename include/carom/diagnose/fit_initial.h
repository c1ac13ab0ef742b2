// Initial-state estimation: the cue strike that best explains the measured tracks.
//
// The speed, direction and spin of the struck ball right after the strike are not measured;
// they are fitted as a Strike (speed, aim, side and height tip offsets, optionally elevation)
// together with the clock offset, so that the comparison afterwards is about the physics, not
// the cue. The objective is the sum of squared centre errors of every ball at the measured times
// (Shot::stateAt via positionResiduals, no frame sampling).
//  1. a first guess from the data: strike time, direction and speed of the first moving samples
//     (align.h);
//  2. a short window (up to the cue ball's 2nd detected event, at least 0.4 s, at most 2.5 s
//     after the strike), simulated only that long: from nine starts over the tip offset,
//     Nelder-Mead finds the basin and Levenberg-Marquardt walks the narrow curved valley of
//     speed against follow; the first segment and the first events fix the strike without being
//     swamped by what the physics does later;
//  3. the fit window (`window`, by default the whole measurement): Levenberg-Marquardt from the best three distinct candidates,
//     Nelder-Mead to step over the jumps an appearing or vanishing event makes, and
//     Levenberg-Marquardt again.
// Cost: about maxEvals simulations, most of them short; 0.1 to 0.3 s for a 13 s real shot.
// The side spin sign is free (docs/conventions.md §6: the y axis of a recording may be mirrored).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "carom/measure/track.h"
#include "carom/physics/model.h"
#include "carom/physics/state.h"
#include "carom/shot/cue.h"

namespace carom {

struct InitialFitOptions {
  int ball = -1;              // struck ball (scene index), -1: the first ball that moves in the data
  bool fitTimeOffset = true;  // fit the clock offset as well (else keep timeOffset or the estimate)
  std::optional<double> timeOffset;  // known measurement time of the strike, s (else estimated)
  bool fitElevation = false;  // free the cue elevation (masse, swerve)
  double maxOffset = 0.8;     // largest |side|, |height| tip offset, ball radii (radius <= this)
  double maxSpeed = 10.0;     // m/s
  // data the final stage fits: < 0 (default): the whole measurement; > 0: that many seconds
  // after the strike; 0: through the struck ball's `events`-th measured impact (+0.25 s, at most
  // 5 s), leaving the rest of the shot as a test of the physics (small spin errors then grow
  // over a long shot, so a matching model may leave the noise floor late in the shot)
  double window = -1.0;
  int events = 3;
  // weight of the struck ball's first free run (strike to its first measured event), counted
  // once more on top of the window: the strike must explain that run before later events,
  // where the physics is under test, may pull it (0: off)
  double firstSegmentWeight = 3.0;
  int maxEvals = 3000;        // simulation budget (the stages share it out; a guide, not a cap)
};

struct InitialFit {
  bool ok = false;            // false when no ball moves in the data
  int ball = -1;
  Strike strike;              // the fitted strike (speed set)
  double timeOffset = 0.0;    // measurement time of the strike, s
  State state;                // the state right after the strike, t = 0
  double rmseGuess = 0.0;     // RMSE of the first guess, m
  double rmse = 0.0;          // RMSE of the fit over the fitted window, m
  double window = 0.0;        // end of the fitted window, measurement time, s
  int evals = 0;              // simulations run
  double seconds = 0.0;       // wall time of the fit, s
  std::string message;        // why ok is false
};

// `before` = the scene's state before any strike (balls at rest where the data starts).
InitialFit fitInitialState(const Model& model, const State& before, const Measurement& m,
                           const InitialFitOptions& opt = {});

}  // namespace carom
