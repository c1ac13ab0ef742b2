// A validation battery for the diagnosis: many synthetic shots, each with a known hidden truth
// (nothing, one effect or two), and a scorer that says whether a diagnosis named that truth.
//
// Cases. Case `index` of seed `seed` is generated from those two numbers alone (a portable
// random stream, no std distributions), so a case can be regenerated anywhere and a run resumed.
// Each case is a random three-ball layout on the `han2005` or `match` preset, a random strike
// (speed, aim, tip offset within 0.5 R), a hidden truth drawn from `batteryEffects()` and a
// random sampling (frame rate, noise, drops; a third of the cases as a camera tracker gives
// them). A draw is kept only when the shot it gives is non-trivial (the
// cue ball meets a cushion and another ball, the truth comes to rest within `maxShotSeconds`,
// no simulation warnings) and each hidden effect alone moves the balls visibly against the
// preset's physics with the same strike; otherwise the case draws again.
//
// Mix. Cases come in blocks of 12 (3 controls, 7 single effects, 2 pairs: `batteryKind`); the
// singles cycle through every effect, the pairs through every (motion, impact) combination.
// With 60 cases: 15 controls, 35 singles (each of the 9 effects 3-4 times), 10 pairs.
//
// Scoring. The verdict's named set against the hidden set: right (equal), partial (they
// overlap but differ, e.g. one of a pair), wrong (disjoint, something named), false positive
// (a control with something named), missed (something hidden, "no missing effect"), no
// candidate ("no candidate explains the error ..."). For right answers, the relative error of
// every hidden parameter's value fitted in the last rung of the ladder.
#pragma once
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "carom/diagnose/diagnose.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"

namespace carom {

// One effect the battery can hide, with a realistic range for its value.
struct BatteryEffect {
  const char* name;   // the name a right verdict gives: the law name, or the baseline parameter
  const char* law;    // law turned on, or "" for a baseline parameter
  const char* param;  // parameter set; for table_slope "slope_x" and/or "slope_y" are drawn
  double lo, hi;      // range of the hidden value (table_slope: of |slope| per axis), its unit
  double margin;      // a baseline parameter's value stays this far from the preset's default
                      // (its unit; 0 for laws, which the preset does not have)
  bool motion;        // a motion or cloth effect (else an impact): pairs take one of each
};

// The effects, in the order singles cycle through them.
std::span<const BatteryEffect> batteryEffects();

enum class BatteryKind { Control, Single, Pair };
const char* batteryKindName(BatteryKind k);  // "control", "single", "pair"

// The kind of case `index` (blocks of 12: 3 controls, 7 singles, 2 pairs).
BatteryKind batteryKind(int index);

struct BatteryOptions {
  std::uint64_t seed = 1;
  // a third of the cases (index % 3 == 2) sampled as a tracker gives them: 50 Hz, positions
  // rounded to 1 mm, a row only when the ball moved 2 mm (docs/diagnosis.md); the other cases are the
  // same with or without it
  bool trackingLike = true;
  double maxShotSeconds = 10.0;  // the hidden truth's shot comes to rest within this, s
  double maxFps = 600.0;         // frame rates above this are not drawn, 1/s (the cost of a
                                 // diagnosis grows with the samples)
  int maxDraws = 500;            // draws per case before giving up (throws)
};

struct BatteryCase {
  int index = 0;
  std::uint64_t seed = 0;
  BatteryKind kind = BatteryKind::Control;
  std::string sceneJson;              // the scene as the analysis gets it (preset physics)
  Scene scene;                        // sceneJson parsed
  std::vector<HiddenEffect> hidden;   // the truth (empty for a control)
  std::vector<std::string> expected;  // names a right verdict gives, in hidden's order
  SynthOptions sampling;              // frame rate, noise, drops, seed of the measurement
  bool tracking = false;              // tracking-like sampling (round 1 mm, min move 2 mm)
  double shotSeconds = 0.0;           // time from the strike to rest of the true shot, s
  double visibility = 0.0;            // smallest RMS displacement one hidden effect alone
                                      // causes with the same strike, m (0 for a control)
  int draws = 0;                      // draws made to find a non-trivial shot
  Measurement measured;               // the synthetic measurement

  // "table_slope:slope_x=0.0003;e_ball=0.91" (the hidden truth as `carom synth --effect` specs)
  std::string hiddenSpec() const;
  // the case as `carom diagnose` reads it (the scene's model, its state before the strike)
  FitCase fitCase() const;
};

// Generates case `index`. Throws std::runtime_error when no draw passes within maxDraws.
BatteryCase makeBatteryCase(int index, const BatteryOptions& opt = {});

enum class BatteryOutcome { Right, Partial, Wrong, FalsePositive, Missed, NoCandidate };
const char* batteryOutcomeName(BatteryOutcome o);  // "right", "partial", "wrong", ...

// A hidden parameter against its value in the last rung of the ladder.
struct ParamRecovery {
  std::string name;       // parameter name ("slope_x", "e_ball")
  double hidden = 0.0;    // its unit
  double fitted = 0.0;    // NaN when the last rung does not hold it
  double relError = 0.0;  // |fitted - hidden| / |hidden|
};

struct CaseScore {
  int index = 0;
  BatteryKind kind = BatteryKind::Control;
  std::vector<std::string> expected;  // hidden names
  std::vector<std::string> named;     // names in the verdict
  std::string verdict;
  BatteryOutcome outcome = BatteryOutcome::Wrong;
  std::vector<ParamRecovery> recovery;                           // right answers only
  double noiseFloor = 0.0, baselineRmse = 0.0, finalRmse = 0.0;  // m
  double seconds = 0.0;                                          // of the diagnosis, s
};

// Scores one diagnosis of one case (`verdict`, the last rung's params and RMSEs).
CaseScore scoreCase(const BatteryCase& c, const Diagnosis& d);
// The same from the verdict's data (its kind and the set it names) and the last rung's values.
CaseScore scoreVerdict(const BatteryCase& c, const Verdict& verdict,
                       const std::vector<std::pair<std::string, double>>& lastRungParams);

struct BatterySummary {
  struct Share {
    int cases = 0, right = 0;
    double share() const { return cases ? double(right) / cases : 0.0; }
  };
  Share singles, pairs, controls;
  int falsePositives = 0;  // controls with something named
  std::map<BatteryOutcome, int> outcomes;
  // hidden label ("none", "e_ball", "e_ball+table_slope") -> named label ("none",
  // "no candidate", "rail_constant", ...) -> cases; a label's names are sorted
  std::map<std::string, std::map<std::string, int>> confusion;
  int recovered = 0;            // hidden parameters of right answers
  int within = 0;               // ... within `tolerance`
  double tolerance = 0.15;      // relative
  double medianRelError = 0.0;  // of those parameters
  double falsePositiveRate() const { return controls.cases ? double(falsePositives) / controls.cases : 0.0; }
};

// Joins names with '+', "none" when empty.
std::string batteryLabel(const std::vector<std::string>& names);
BatterySummary summarizeBattery(const std::vector<CaseScore>& scores, double tolerance = 0.15);

}  // namespace carom
