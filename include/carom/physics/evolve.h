// The evolvers (docs/conventions.md §4) and the shot they produce: the exact event-driven one
// (evolve_exact.cpp), the general integrating one (evolve_general.cpp), and their common front
// (evolve.cpp): the dispatcher, the shot from a struck state, reading a shot at any time, the
// placement check.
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
  int maxEvents = 20000;       // cap on events per shot (counted warning when hit)
  double maxTime = 600.0;      // cap on simulated time, s
  bool recordSegments = true;  // keep every ball's segments (needed for sampling)
  int strikeBall = -1;         // ball to log a `strike` event for at the start, or -1
};

// A knot of the general evolver's dense output: state and its time derivative at t.
struct Knot {
  double t = 0.0;
  BallState s;
  Vec2 a = Vec2::Zero();      // dv/dt, m/s^2
  Vec3 alpha = Vec3::Zero();  // dw/dt, rad/s^2
};

// Cubic Hermite interpolation of p, v and w between two knots at time t (the dense output);
// k1.s when the knots share a time.
BallState hermite(const Knot& k0, const Knot& k1, double t);

// A simulated shot: every event, every ball's path as segments, and the final state.
struct Simulation {
  std::vector<std::string> ids;
  std::vector<Event> events;                // in time order, starting with the strike
  std::vector<std::vector<Segment>> paths;  // per ball, in time order (phase pieces)
  std::vector<std::vector<Knot>> knots;     // general evolver only: per ball, dense output
  State final;                              // state at rest (or at the cap)
  double restTime = 0.0;                    // time the last ball came to rest, s

  double startTime() const { return paths.empty() || paths[0].empty() ? 0.0 : paths[0].front().t0; }
  // State of ball i at time t (after any event at t); exact for the exact evolver, cubic
  // Hermite between steps for the general one. Orientation is not integrated.
  BallState stateAt(const Model& model, int i, double t) const;
  // The same just before t (before any event at t).
  BallState stateBefore(const Model& model, int i, double t) const;
};

// Runs the shot from `initial` (time initial.t; the caller applies any cue strike first) until
// every ball rests or a cap is hit. Throws InputError when the initial state is invalid
// (a ball off the table or overlapping another).
Simulation evolveExact(const Model& model, const State& initial, const EvolveOptions& opt = {});

// The general evolver (docs/conventions.md §4): adaptive Dormand-Prince 5(4) integration of the equations
// of docs/conventions.md §2 with every active motion effect, events located on the dense output by sampling
// and regula falsi, the same impact laws and conventions as the exact evolver. Safe to call
// from several threads at once (on copies of a model, or one shared const model).
struct GeneralOptions {
  double tol = 1e-10;  // local error tolerance (absolute, m, m/s, rad/s)
  // longest step that holds a ball's friction direction (rolling slower than 5 cm/s or sliding
  // with less than 0.5 m/s of slip, docs/physics.md), s: its error grows with it (about 0.1 mm
  // over a sloped three-cushion shot at 0.05 s); a step with no ball sliding may be 5x longer
  double maxStep = 0.05;
};
Simulation evolveGeneral(const Model& model, const State& initial, const EvolveOptions& opt = {},
                         const GeneralOptions& gopt = {});

// Runs the shot with the evolver the model needs: the exact one when every active law has a
// closed form (the baseline), the general one otherwise. Use this unless you need a specific one.
// Keeps no state outside its arguments: shots may run on several threads at once.
Simulation simulate(const Model& model, const State& initial, const EvolveOptions& opt = {});

// The shot from `afterStrike` (the state right after a cue strike, or any start state) with a
// `strike` event logged for ball `strikeBall` (-1: none), run until every ball rests or until
// `maxTime` (s, simulated time; the EvolveOptions default otherwise). Other caps as EvolveOptions.
Simulation simulateStruck(const Model& model, const State& afterStrike, int strikeBall,
                          double maxTime = EvolveOptions{}.maxTime);

// Checks that every ball lies on the table and no two overlap; throws InputError naming the
// ball(s). `where` prefixes the message (the scene file).
void validatePlacement(const Model& model, const State& s, const std::string& where);

}  // namespace carom
