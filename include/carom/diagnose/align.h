// Time alignment: where the strike lies on the measurement's clock.
//
// The cue ball is the first ball whose centre leaves its first measured position by more than a
// threshold (5 sigma, at least 3 mm). A line fitted to its first moving samples, run back to the
// rest position, gives the strike time (clamped between the last rest sample and the first
// moving one), the direction and the speed right after the strike. A ball that moves from its
// first row (its second row one sample spacing later is already away) may have been struck
// before that row: the strike time may then lie up to one spacing before it, and the line is
// run back to the ball's position in the scene when one is given. alignTime() then refines the
// offset between the clocks by minimising the cue ball's position error over its first free
// run (up to firstRunEnd()), so that an error at its first event cannot shift the strike.
#pragma once
#include <string>
#include <vector>

#include "carom/measure/track.h"
#include "carom/physics/events.h"
#include "carom/physics/evolve.h"

namespace carom {

struct StrikeEstimate {
  bool found = false;
  int ball = -1;          // index into the scene ids
  double t = 0.0;         // strike time on the measurement clock, s
  double tRest = 0.0;     // latest time the ball is known to be at rest before it, s (the
                          // last rest sample; one spacing before the first row when the
                          // ball moves from it)
  double spacing = 0.02;  // median time between the cue ball's samples, s
  double tMove = 0.0;     // time of the first moving sample, s
  Vec2 p = Vec2::Zero();  // rest position before the strike, m
  Vec2 v = Vec2::Zero();  // velocity right after the strike, m/s
  double aimDeg = 0.0;    // direction of v, deg from +x
  // > 0 when the first row is already this far from the scene's rest position, m (the ball
  // moved before the data start; the strike time then hangs on the speed: t = tMove - chord / v)
  double chord = 0.0;
};

// `before` (optional): the scene's balls at rest, whose positions the strike starts from.
StrikeEstimate estimateStrike(const Measurement& m, const std::vector<std::string>& ids, double sigma,
                              const State* before = nullptr);

// End of the first free run of `ball` after the strike at tStrike: `gap` before its first
// measured event (detect_events.h), or tStrike + cap when it has none, measurement clock, s.
double firstRunEnd(const std::vector<Event>& measured, int ball, double tStrike, double cap, double gap = 0.01);

// The offset (measurement time of simulated t = 0) that minimises the position error of
// `ball` over [guess, guess + window] of measured time, searched within guess +- range (pass
// window = firstRunEnd() - guess to keep the ball's first event out of it).
double alignTime(const Model& model, const Simulation& shot, const Measurement& m, int ball, double guess,
                 double window = 0.5, double range = 0.1);

}  // namespace carom
