// Measured ball tracks: what a tracker saw, in the table frame (docs/conventions.md §6).
//
// A Measurement holds one Track per ball: time-sorted samples (t, x, y) plus the times at which
// the tracker reported a gap (an empty or NaN cell, a sample dropped as off the table). Readers
// of every supported format (formats.h) build it through buildMeasurement(), which sorts the
// rows, rejects contradictory duplicates and writes a note for everything it had to repair, so
// a comparison report can say what was done to the data.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "carom/core/vec.h"
#include "carom/physics/model.h"

namespace carom {

// One measured position of a ball centre.
struct TrackSample {
  double t = 0.0;         // s, in the measurement's own clock
  Vec2 p = Vec2::Zero();  // ball centre in the table frame, m
};

// All samples of one ball, sorted by time, no two at the same time.
struct Track {
  std::string ball;                  // ball id (matches a scene ball after checkAgainstScene)
  std::vector<TrackSample> samples;  // time-sorted
  std::vector<double> gapTimes;      // times of rows that had no usable position, s

  bool empty() const { return samples.empty(); }
  double t0() const { return samples.front().t; }
  double t1() const { return samples.back().t; }
  // linear interpolation of the measured centre at t (clamped to the first/last sample)
  Vec2 positionAt(double t) const;
};

// Median time between consecutive samples of a track, s, at least 1e-4 s (0.02 s, a 50 Hz
// tracker's spacing, when the track has fewer than two samples).
double medianSpacing(const Track& tr);

struct Measurement {
  std::string source;              // file name (or "<string>") for messages
  std::string format;              // reader that produced it: "carom", "pixel", "tracker", ...
  std::vector<Track> tracks;       // one per ball, in order of first appearance
  std::vector<std::string> notes;  // repairs and assumptions, one sentence each
  size_t thinned = 0;              // samples dropped by thinMeasurement (its note says why)

  const Track* find(const std::string& ball) const;  // nullptr when absent
  Track* find(const std::string& ball);
  double t0() const;  // earliest sample over all tracks, s (0 when empty)
  double t1() const;  // latest sample, s
  size_t sampleCount() const;
};

// One row as a reader found it; x or y NaN marks a gap. `line` is the 1-based line (or record
// number) in the source, for messages.
inline constexpr double kMaxSameTimeDistance = 0.25;  // m: a fast ball within one 50 Hz frame
// s: the longest span of times a measurement may have. A shot lasts under a minute (longer ones
// get a warning); an hour is past any shot and catches times in ms or µs (or a stray 1e300)
// before an alignment or an event search walks them.
inline constexpr double kMaxMeasurementSpan = 3600.0;

struct RawSample {
  double t = 0.0;
  std::string ball;
  double x = 0.0, y = 0.0;
  int line = 0;
};

// Sorts rows per ball by time, turns NaN positions into gaps, drops exact duplicates (noted),
// averages two different positions of one ball at one time when they are at most
// kMaxSameTimeDistance apart (noted: a clock snapped to a coarse grid does that) and throws
// InputError when they are further apart, for a non-finite time, or for times spanning more
// than kMaxMeasurementSpan.
Measurement buildMeasurement(std::vector<RawSample> rows, const std::string& source, const std::string& format);

// Checks a measurement against the balls of a scene: every track must name a known ball
// (InputError listing the known ids otherwise). Samples whose centre lies more than `tolerance`
// (m) outside the playing surface become gaps (noted); a track with more than half its samples
// outside is an InputError (wrong units, wrong table or a mirrored axis).
void checkAgainstScene(Measurement& m, const Model& model, const std::vector<std::string>& ids,
                       double tolerance = 0.02);

// Keeps, per ball, the first sample, then each sample at least `minInterval` s after the last one
// kept, and always the last sample; gap times stay. A measurement denser than the comparison
// needs (a 60 kHz synthetic track, a high-speed camera) so costs memory and time in proportion
// to what a model comparison can use, not to the file. Adds a note saying what was thinned
// (rows before and after, the densest rate found) and returns the number of samples dropped;
// minInterval <= 0 keeps everything.
size_t thinMeasurement(Measurement& m, double minInterval);

// Renames tracks: `map` from the name in the file to the scene's ball id.
void renameBalls(Measurement& m, const std::map<std::string, std::string>& map);
// Mirrors y -> W - y (for trackers whose y axis points the other way).
void mirrorY(Measurement& m, double W);

}  // namespace carom
