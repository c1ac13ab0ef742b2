// The invariants every simulated shot must keep, checked exactly (used by the stress suite and
// the tests): no ball-ball overlap, no centre past its nose line minus R, kinetic energy never
// rising, finite numbers, every ball at rest at the end with no cap hit.
//
// Exact, not sampled: between two consecutive segment starts each ball moves on a parabola
// (the exact evolver's closed forms), so the smallest ball-ball distance on that window is the
// minimum of a quartic (at an end or a root of its derivative) and the deepest cushion
// penetration the extremum of a quadratic. Energy can only rise at an event, so it is compared
// at the left and right limits of every segment start. The check reads Simulation::paths as
// closed-form segments: it is for shots of the exact evolver (the baseline).
#pragma once
#include <algorithm>
#include <string>

#include "carom/physics/evolve.h"
#include "carom/physics/model.h"
#include "carom/physics/state.h"

namespace carom {

// Thresholds of the counted outcomes.
inline constexpr double kStressOverlap = 1e-9;   // ball-ball overlap deeper than this, m
inline constexpr double kStressOffTable = 1e-9;  // centre past its nose line minus R, m
inline constexpr double kStressEnergy = 1e-12;   // energy rise, J (relative to max(1 J, E0))

// What one shot did.
struct StressOutcome {
  double maxOverlap = 0.0;     // deepest ball-ball overlap, m (exact, over every segment)
  double maxOffTable = 0.0;    // furthest past a nose line minus R, m (exact)
  double maxEnergyGain = 0.0;  // largest rise of total kinetic energy between events, J
  bool nonFinite = false;      // a NaN or infinity in any state
  Warnings warnings;           // the evolver's counters
  bool ended = true;           // every ball at rest, no cap hit
  bool rejected = false;       // simulate() threw (a bug: every case is a valid placement)
  std::string error;           // its message
  int events = 0;

  bool overlap() const { return maxOverlap > kStressOverlap; }
  bool offTable() const { return maxOffTable > kStressOffTable; }
  bool energyGained(double e0) const { return maxEnergyGain > kStressEnergy * std::max(1.0, e0); }
  bool clean(double e0) const {
    return !overlap() && !offTable() && !energyGained(e0) && !nonFinite && ended && warnings.total() == 0 && !rejected;
  }
};

// Exact invariant check of a finished shot (see the top of this file).
StressOutcome checkShotExact(const Model& model, const Simulation& shot);

// Total kinetic energy of a state, J.
double totalEnergy(const Model& model, const State& s);

}  // namespace carom
