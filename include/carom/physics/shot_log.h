// The record of a shot both evolvers write: its event log and each ball's path of segments.
#pragma once
#include "carom/physics/evolve.h"

namespace carom {

// Appends an event at time t (s) to shot.events; a BallCushion event also gets its position along
// the rail in diamonds. p = centre of `ball` (m), speed = normal approach speed of an impact (m/s).
void logEvent(Simulation& shot, const Table& table, double t, EventType type, int ball, int other, const Vec2& p,
              double speed = 0.0, Cushion c = Cushion::Bottom);

// Starts a segment of ball i's path at time t (s) from state b; one that already starts at t is
// replaced (several events at one instant leave one segment).
void recordSegment(Simulation& shot, int i, double t, const BallState& b);

}  // namespace carom
