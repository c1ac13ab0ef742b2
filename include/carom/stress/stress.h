// The stress suite: random and adversarial shots, run through simulate() and counted against
// the invariants every shot must keep (docs/robustness.md).
//
// Random shots: both presets, three balls placed anywhere on the table, a cue strike of up to
// 8 m/s with any tip offset inside the ball and any cue elevation up to 85 degrees.
// Adversarial shots aim at the known failures of event-driven billiards simulators, one family
// each: exact corner double hits, parallel rolling (degenerate quartic), frozen clusters,
// Newton's-cradle rows, grazing ball-ball and ball-cushion contacts, simultaneous events,
// tunnelling through a cushion after rounding, very slow and very fast balls, extreme spins.
//
// Every shot is checked exactly, not only at samples: between two consecutive segment starts
// each ball moves on a parabola, so the smallest ball-ball distance on that window is the
// minimum of a quartic and the deepest cushion penetration the minimum of a quadratic.
#pragma once
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "carom/physics/evolve.h"
#include "carom/physics/model.h"
#include "carom/physics/state.h"
#include "carom/stress/invariants.h"

namespace carom {

// One shot of the suite: a model and the state right after the strike.
struct StressCase {
  std::string family;  // "random" or an adversarial family name
  int copy = 0;        // adversarial copy (0 = exact values, > 0 jittered)
  int index = 0;       // position in its family and copy (with the seed: reproduces the case)
  std::string label;   // what the case tries, e.g. "corner top-right, 3.2 m/s"
  Model model;
  State initial;  // t = 0, after the strike
  int strikeBall = 0;
};

// Counts of shots with each outcome (a shot may count in several rows).
struct StressCounts {
  long shots = 0;
  long events = 0;
  long overlaps = 0;    // overlap deeper than kStressOverlap
  long offTable = 0;    // a centre further than kStressOffTable past its nose line minus R
  long energyGain = 0;  // kinetic energy rose by more than kStressEnergy (relative)
  long notEnded = 0;    // event cap or time cap hit
  long nonFinite = 0;   // NaN or infinity
  long warnings = 0;    // any State::warnings counter non-zero
  long rejected = 0;    // simulate() threw
  double worstOverlap = 0.0, worstOffTable = 0.0, worstEnergyGain = 0.0;

  void add(const StressCase& c, const StressOutcome& o);
  void add(const StressCounts& other);
  long failures() const { return overlaps + offTable + energyGain + notEnded + nonFinite + warnings + rejected; }
};

struct StressFamilyCounts {
  std::string family;
  StressCounts counts;
};

struct StressOptions {
  long shots = 1000;          // random shots
  uint64_t seed = 1;          // seeds the random shots and the jitter of the adversarial ones
  bool adversarial = false;   // also run the adversarial set
  int adversarialRepeat = 1;  // how many jittered copies of the adversarial set
  EvolveOptions evolve;       // caps (defaults: 20 000 events, 600 s)
  int keepFailures = 20;      // how many failing cases to keep for the report
};

struct StressReport {
  StressCounts total;
  std::vector<StressFamilyCounts> families;  // "random" first, then the adversarial families
  std::vector<StressCase> failures;          // the first keepFailures failing cases
  std::vector<StressOutcome> failureOutcomes;
  double seconds = 0.0;  // wall time
};

// Random shot number k of the stream `seed` (both presets alternate).
StressCase randomStressCase(uint64_t seed, long k);

// The adversarial set; `seed` jitters speeds and angles, copy 0 is jitter-free where a family
// is defined by exact values (exact corner, exact nose line, exact tangency).
std::vector<StressCase> adversarialStressCases(uint64_t seed, int copy = 0);

// Names of the adversarial families, in report order.
const std::vector<std::string>& adversarialFamilies();

// Runs one case through simulate() and checks it exactly (checkShotExact, invariants.h).
StressOutcome runStressCase(const StressCase& c, const EvolveOptions& opt = {});

// Runs the suite.
StressReport runStress(const StressOptions& opt);

// The case as a scene file (explicit ball states, no shot) that `carom simulate` reproduces.
std::string stressCaseJson(const StressCase& c);

}  // namespace carom
