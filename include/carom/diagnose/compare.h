// Model versus measurement: errors per ball, per segment, per event; the first divergence.
//
// The simulation is evaluated exactly (Simulation::stateAt) at every measured time, shifted by the
// clock offset (measurement time of simulated t = 0, the strike). Before the strike every ball
// sits where the initial state puts it.
//
// First divergence: for each ball the running RMS of its error over three samples is compared
// with a threshold (factor x noise floor, at least minThreshold). The first time it stays above
// for three samples in a row is where the model has left the data; the event blamed is the last
// event of that ball (strike, cushion or ball contact) at or before the last time the error was
// still within 1.5 noise floors — errors grow from the event that caused them. The sentence
// then says how the motion right after that event differs (rebound angle, direction, speed).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "carom/diagnose/fit_initial.h"
#include "carom/io/scene_json.h"
#include "carom/measure/track.h"
#include "carom/physics/evolve.h"
#include "carom/physics/three_cushion.h"

namespace carom {

struct CompareOptions {
  double timeOffset = 0.0;        // measurement time of simulated t = 0, s
  double divergenceFactor = 3.0;  // divergence threshold in noise floors
  double minThreshold = 0.002;    // ... but never below this, m
  double matchWindow = 0.5;       // largest time difference of a matched event pair, s
  int cueBall = -1;               // struck ball for the three-cushion reading (-1: first mover)
};

struct BallErrors {
  std::string ball;
  int samples = 0;
  double rmse = 0.0;        // RMS of |p_sim - p_meas| over the samples, m
  double max = 0.0;         // largest error, m
  double maxAt = 0.0;       // measurement time of the largest error, s
  double restError = 0.0;   // |simulated rest position - last measured position|, m
  double noise = 0.0;       // this ball's own noise estimate (2-D RMS), m (0 when too few samples)
  std::vector<double> t;    // measurement times of the samples, s
  std::vector<double> err;  // error at each, m
  std::vector<Vec2> sim;    // simulated centre at each, m
};

// One piece of a ball's path between two of its simulated impacts (or the strike and rest).
struct SegmentErrors {
  int ball = -1;
  double t0 = 0.0, t1 = 0.0;  // measurement times, s
  std::string from, to;       // labels of the bounding events ("strike", "1st cushion (top)", "rest")
  int samples = 0;
  double rmse = 0.0;  // m (0 when no samples)
};

// A measured event and the simulated one matched to it (either may be missing).
struct EventMatch {
  std::optional<Event> measured;   // times on the measurement clock
  std::optional<Event> simulated;  // times on the simulation clock
  std::string label;               // "2nd cushion of white (top)", "white hits red"
  double dt = 0.0;                 // simulated - measured time (both on the measurement clock), s
  double dDiamond = 0.0;           // simulated - measured diamond position (cushions)
  double dPos = 0.0;               // distance between the contact points, m
  double angleErrorDeg = NAN;      // outgoing direction, simulated - measured (cushion: angle
                                   // from the normal, + = too wide; ball contact: + = CCW)
  double speedRatio = NAN;         // outgoing speed, simulated / measured
};

struct Divergence {
  double t = 0.0;  // measurement time at which the error left the noise floor, s
  int ball = -1;
  std::string event;       // label of the event blamed ("2nd cushion of white (top)")
  double eventTime = 0.0;  // its measurement time, s
  int match = -1;          // index into Comparison::events, -1 for the strike
  std::string sentence;    // "the model follows the data until ...; from there ..."
};

struct Comparison {
  std::vector<std::string> ids;
  double timeOffset = 0.0;
  double noiseFloor = 0.0;  // 2-D RMS noise estimated from the data, m
  double noiseSigma = 0.0;  // per-axis, m
  double threshold = 0.0;   // divergence threshold, m
  int samples = 0;
  double rmse = 0.0;              // over all balls and samples, m
  std::vector<BallErrors> balls;  // one per measured track
  std::vector<SegmentErrors> segments;
  std::vector<Event> measuredEvents;  // detected in the data (measurement clock)
  std::vector<EventMatch> events;     // matched pairs and the unmatched, in time order
  std::optional<Divergence> firstDivergence;
  int cueBall = -1;
  ThreeCushionReading measuredReading, simulatedReading;
  bool sequenceMatches = false;  // cue-ball cushion sequence identical
  std::string summary;           // one paragraph in words
};

// Compares a simulated shot with a measurement whose tracks all name balls of shot.ids
// (checkAgainstScene). Never throws on a poor match.
Comparison compareShot(const Model& model, const Simulation& shot, const Measurement& m,
                       const CompareOptions& opt = {});

// The whole comparison of a scene with a measurement, as `carom compare` runs it:
//  1. the scene's own state after its strike is simulated and aligned in time (alignTime());
//  2. with fitInitial, fitInitialState() replaces the struck ball's velocity and spin (and the
//     clock offset) by the strike that best explains the data; the scene's own state is kept
//     when the fit fails (no ball moves) or explains the data worse;
//  3. the chosen initial state is simulated and compared (compareShot()).
// `m` must have passed checkAgainstScene(). Never throws on a poor match.
struct CompareRunOptions {
  bool fitInitial = false;
  InitialFitOptions fit;             // used when fitInitial (fit.ball: -1 = first mover)
  std::optional<double> timeOffset;  // measurement time of the strike, s (else estimated)
  CompareOptions compare;            // timeOffset and cueBall are filled in by the run
};

struct CompareRun {
  State initial;    // state right after the strike, what was simulated
  Simulation shot;  // that simulation (times from the strike, t = 0)
  Comparison comparison;
  std::optional<InitialFit> fit;  // when fitInitial
  double rmseScene = NAN;         // RMSE with the scene's own initial state, m
  bool usedFit = false;           // the fitted state was the one compared
};

CompareRun compareScene(const Scene& scene, const Measurement& m, const CompareRunOptions& opt = {});

// Refuses (InputError naming the scene) a comparison that would hold balls at rest against a
// measured strike: a scene without a strike and without a moving ball, compared without
// fitInitial, with a measurement in which estimateStrike finds a strike.
void checkSceneMoves(const Scene& scene, const Measurement& m, bool fitInitial);

// The measured samples flattened for fast repeated error evaluation (fits).
struct SampleSet {
  std::vector<int> ball;      // scene ball index per sample
  std::vector<double> t;      // measurement time, s (sorted within each ball)
  std::vector<Vec2> p;        // measured centre, m
  std::vector<size_t> begin;  // per scene ball: first sample index (size ids + 1)
};
SampleSet flattenSamples(const Measurement& m, const std::vector<std::string>& ids, double tMax = INFINITY);

// Position errors of every sample of `s` against `shot` (offset as in CompareOptions), written
// as 2 residuals per sample (x, y) into r; ballWeight (per scene ball, empty = all 1) scales them.
void positionResiduals(const Model& model, const Simulation& shot, const SampleSet& s, double timeOffset,
                       Eigen::VectorXd& r, const std::vector<double>& ballWeight = {});

// The residuals of an optimiser trial that no physics allows (a rail_formula value outside
// [0, 1] at an impact, FormulaRangeError::excess() = `excess`): `n` residuals, each the table's
// length plus width times (1 + excess), more than any feasible trial can reach (a position error
// is at most the table's diagonal), and growing with the excess so a search is led back.
void infeasibleResiduals(const Model& model, Eigen::Index n, double excess, Eigen::VectorXd& r);

// Label helpers: "1st", "2nd", ...; an event in words.
std::string ordinal(int n);

}  // namespace carom
