// Checks a simulated shot against the invariants every shot must keep (used by the tests and
// the stress suite): no overlap, nothing off the table, energy never rising, finite numbers.
#pragma once
#include "carom/physics/evolve.h"

namespace carom {

struct InvariantReport {
  double maxOverlap = 0.0;     // deepest ball-ball overlap seen, m
  double maxOffTable = 0.0;    // furthest a centre went past its nose line minus R, m
  double maxEnergyGain = 0.0;  // largest rise of total kinetic energy, J
  int nonFinite = 0;           // samples with NaN or infinity
  int samples = 0;
};

// Samples the shot every `dt` seconds and just before and after every event.
InvariantReport checkInvariants(const Model& model, const Shot& shot, double dt = 1e-3);

}  // namespace carom
