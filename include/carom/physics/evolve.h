// The exact event-driven evolver (DESIGN §4) and the shot it produces.
#pragma once
#include <vector>

#include "carom/physics/events.h"
#include "carom/physics/model.h"
#include "carom/physics/state.h"

namespace carom {

// One piece of a ball's path: from t0 on, the ball moves in closed form from `s` (Han Eq. 6-8)
// until the next segment starts.
struct Segment {
  double t0 = 0.0;
  BallState s;
};

struct EvolveOptions {
  int maxEvents = 20000;      // cap on events per shot (counted warning when hit)
  double maxTime = 600.0;     // cap on simulated time, s
  bool recordSegments = true;  // keep every ball's segments (needed for sampling)
  int strikeBall = -1;         // ball to log a `strike` event for at the start, or -1
};

// A simulated shot: every event, every ball's path as segments, and the final state.
struct Shot {
  std::vector<std::string> ids;
  std::vector<Event> events;                 // in time order, starting with the strike
  std::vector<std::vector<Segment>> paths;   // per ball, in time order
  State final;                               // state at rest (or at the cap)
  double restTime = 0.0;                     // time the last ball came to rest, s

  // Exact state of ball i at time t, from its segments (orientation not integrated).
  BallState stateAt(const Model& model, int i, double t) const;
};

// Runs the shot from `initial` (time initial.t; the caller applies any cue strike first) until
// every ball rests or a cap is hit. Throws InputError when the initial state is invalid
// (a ball off the table or overlapping another).
Shot evolveExact(const Model& model, const State& initial, const EvolveOptions& opt = {});

// Runs the shot with the evolver the model needs: the exact one when every active law has a
// closed form (the baseline), the general one otherwise. Use this unless you need a specific one.
Shot simulate(const Model& model, const State& initial, const EvolveOptions& opt = {});

// Checks that every ball lies on the table and no two overlap; throws InputError naming the
// ball(s). `where` prefixes the message (the scene file).
void validatePlacement(const Model& model, const State& s, const std::string& where);

}  // namespace carom
