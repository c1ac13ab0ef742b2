// Initial-state estimation: the cue strike that best explains the measured tracks.
//
// The speed, direction and spin of the struck ball right after the strike are not measured;
// they are fitted as a Strike (speed, aim, side and height tip offsets, optionally elevation)
// together with the clock offset, so that the comparison afterwards is about the physics, not
// the cue. The objective is the sum of squared centre errors of every ball at the measured times
// (Simulation::stateAt via positionResiduals, no frame sampling).
//  1. a first guess from the data: strike time, direction and speed of the first moving samples
//     (align.h; a ball that moves from its first row may have been struck before it);
//  2. the basin window: the struck ball's first free run (strike to just before its first
//     measured event), its first two events and 0.3 s after (at least 0.4 s, at most 2.5 s
//     after the strike), simulated only that long, the run counted four times as much as the
//     whole window. 162 starts over aim, speed, tip offset and clock are screened (one short
//     simulation each); from the best three Nelder-Mead finds the basin and Levenberg-Marquardt
//     walks the narrow curved valley of speed against follow. Levenberg-Marquardt on the first
//     run alone then gives what the run demands;
//     Before that, a ring of 24 aims at four speeds (no spin) moves the guess when its best
//     direction lies outside the aim box of the guess (aimRecentred);
//  3. the fit window (`window`, by default the whole measurement): Levenberg-Marquardt from the
//     best two basin results and the run's own fit, Nelder-Mead to step over the jumps an
//     appearing or vanishing event makes, and Levenberg-Marquardt again;
//  4. the guard: where the model explains the first run by itself (within two noise floors),
//     a window fit that leaves the run by more than one floor beyond that is trading an error
//     of the physics after the first event for a wrong strike; the window is refitted holding
//     the run, and the candidate that explains the run and then the window best stands
//     (basinKept).
// Deterministic (no decision depends on elapsed time). Cost: about 900-1400 simulations at the
// default budget, most of them short; 0.03-0.2 s for a 13 s real shot.
// The side spin sign is free (docs/conventions.md §6: the y axis of a recording may be mirrored).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "carom/measure/track.h"
#include "carom/physics/model.h"
#include "carom/physics/state.h"
#include "carom/physics/strike.h"

namespace carom {

struct InitialFit;

struct InitialFitOptions {
  int ball = -1;                     // struck ball (scene index), -1: the first ball that moves in the data
  bool fitTimeOffset = true;         // fit the clock offset as well (else keep timeOffset or the estimate)
  std::optional<double> timeOffset;  // known measurement time of the strike, s (else estimated)
  bool fitElevation = false;         // free the cue elevation (masse, swerve)
  double maxOffset = 0.8;            // largest |side|, |height| tip offset, ball radii (radius <= this)
  double maxSpeed = 10.0;            // m/s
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
  // the guard (stage 4): keep the strike that the struck ball's first free run demands when
  // the model explains that run and the window fit would leave it (false: the window fit stands)
  bool holdFirstRun = false;
  // stage 2a0: a ring of aims around the guess (24 directions x 4 speeds, no spin, judged on the
  // basin window) moves the guess when the first samples showed an outgoing direction (a ball
  // that meets a cushion within a frame or two of the strike)
  bool aimRing = true;
  // stage 5, the spin escape: a fit left above 3 noise floors over its window tries a 5 x 5 grid
  // of tip offsets over the whole window once more (side spin shows only after the first
  // cushion). `carom fit` and the Python fit turn it on (docs/measurements.md: with the first
  // guess's reading of a ball slowed by a cushion, 320 synthetic shots with the true physics held
  // went from 11 to 6 above the floor); the diagnosis leaves it off (its candidates' fits sit
  // above the floor by design; it added 40 % to the README's one-shot diagnosis)
  bool spinEscape = false;
  int maxEvals = 3000;  // simulation budget (the stages share it out; a guide, not a cap)
  // distinct screened starts refined in the basin window, and distinct basin results refined
  // over the fit window (each start costs its stage's share of the budget once more). Long real
  // shots have many basins: fits that fit nothing but the strikes take more of them
  // (FitTuning::strikeOnlyBasinStarts)
  int basinStarts = 3, windowStarts = 2;
  // an initial state to hold instead of fitting one (the scene's own strike, or its balls' given
  // velocities and spins: sceneStrikeFit in dataset.h); fitInitialState then returns it under the
  // model it is called with, only the clock offset fitted (holdInitialState)
  std::shared_ptr<const InitialFit> hold;
};

struct InitialFit {
  bool ok = false;  // false when no ball moves in the data
  int ball = -1;
  Strike strike;              // the fitted strike (speed set)
  double timeOffset = 0.0;    // measurement time of the strike, s
  State state;                // the state right after the strike, t = 0
  double rmseGuess = 0.0;     // RMSE of the first guess, m
  double rmse = 0.0;          // RMSE of the fit over the fitted window, m
  double window = 0.0;        // end of the fitted window, measurement time, s
  double firstRunEnd = 0.0;   // end of the struck ball's first free run, measurement time, s
  double rmseFirstRun = 0.0;  // the struck ball's RMSE over its first free run, m
  bool basinKept = false;     // the fit window would have moved the strike away from what the
                              // first free run demands; the basin (or first-run) strike stands
  bool aimRecentred = false;  // the ring of aims moved the guess (its first samples showed an
                              // outgoing direction, not the aim)
  int evals = 0;              // simulations run
  double seconds = 0.0;       // wall time of the fit, s
  std::string message;        // why ok is false
  // the state is the scene's own (the balls' velocities and spins as given, no strike made it): a
  // fit that holds it simulates from `state` as it is, and `strike` only names the first moving
  // ball with its speed and direction (no tip offset)
  bool stateGiven = false;
};

// `before` = the scene's state before any strike (balls at rest where the data starts).
// With opt.hold set, returns holdInitialState(model, before, m, *opt.hold, opt).
InitialFit fitInitialState(const Model& model, const State& before, const Measurement& m,
                           const InitialFitOptions& opt = {});

// A held initial state under `model`: a held strike applied to `before` (a given state kept as it
// is), the clock offset fitted to the whole measurement by Levenberg-Marquardt within 0.05 s of
// the held one (one simulation: the offset only shifts the sampling), unless opt.timeOffset gives
// it or opt.fitTimeOffset is false.
InitialFit holdInitialState(const Model& model, const State& before, const Measurement& m, const InitialFit& held,
                            const InitialFitOptions& opt = {});

}  // namespace carom
