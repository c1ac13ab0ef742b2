// Closed-form motion of one ball between events (Han Eq. 6-8, docs/conventions.md §2).
//
// In every phase the centre has constant acceleration, so a ball's path between events is a
// parabola: this is what makes the exact evolver exact. Sliding: the slip direction is constant
// and |u| falls at (7/2) mu g (time to roll 2|u0|/(7 mu g)). Rolling: deceleration
// (5/7) M_R/(m R) along v. Side spin wz decays at the constant rate 5 M_z/(2 m R^2) in every
// phase (the constant-rate reading of docs/conventions.md §2).
#pragma once
#include "carom/physics/events.h"
#include "carom/physics/model.h"
#include "carom/physics/state.h"

namespace carom {

// Constant acceleration of the centre in the ball's current phase, m/s^2.
Vec2 centreAcceleration(const Model& model, const BallState& b);

// Time from now until the phase ends (slide->roll, roll->spin/stop, spin->stop), s;
// +inf when it never ends (e.g. mu_cloth = 0).
double phaseDuration(const Model& model, const BallState& b);

// The state after dt seconds in the same phase (0 <= dt <= phaseDuration). The orientation is
// left as it was: the sampler integrates it (it is only needed for drawing).
BallState advance(const Model& model, const BallState& b, double dt);

// The phase a ball with this v, w is in (tolerance 1e-9 m/s, 1e-9 rad/s); snaps to exact
// rolling when the slip is below the tolerance (v -= (2/7) u, w_xy from v: never adds energy).
Phase classify(const Model& model, BallState& b);
// The same for a ball of radius R, m.
Phase classify(double R, BallState& b);

// Ends the current phase of a ball that has just reached phaseDuration: sets the exact end
// state (zero slip, zero speed or zero spin), classifies the next phase and returns the event:
// SlideToRoll, RollToSpin, SpinStop or Stop.
EventType endPhase(const Model& model, BallState& b);

}  // namespace carom
