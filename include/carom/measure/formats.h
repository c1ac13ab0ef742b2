// Readers (and writers, for round trips and test data) of the measurement formats carom accepts.
// docs/measurements.md documents every mapping.
//
//   carom       t,ball,x,y (docs/conventions.md §6): table frame, SI, any row order, extra columns ignored
//   pixel       t,ball,u,v in pixels, mapped by the homography of the four nose corners
//   tracker     Open Source Physics Tracker "Export Data" text (one track or "#multi:")
//   kinovea     Kinovea trajectory CSV export (time column + X/Y per trajectory, units in headers)
//   mywebsport  MyWebSport / SS telemetry JSON: PathTracking.DataSets[].Coords[{DeltaT_500us,X,Y}]
#pragma once
#include <array>
#include <optional>
#include <ostream>
#include <string>

#include "carom/measure/homography.h"
#include "carom/measure/track.h"

namespace carom {

enum class MeasureFormat { Auto, Carom, Pixel, Tracker, Kinovea, MyWebSport };
const char* measureFormatName(MeasureFormat f);  // "auto", "carom", "pixel", ...
// Throws InputError for an unknown name (with the closest known one).
MeasureFormat measureFormatFromName(const std::string& name);

// Bytes of a measurement file, at most. A carom CSV row is about 33 bytes, so 256 MB are some
// 8 million rows: 45 minutes of three balls at 1000 frames/s, past any shot or match file of
// one shot. Reading costs about 6 bytes of memory per byte of file before the thinning, so the
// limit keeps a read under 2 GB; a larger file is refused before it is read.
inline constexpr double kMaxMeasurementBytes = 256.0 * 1024 * 1024;

struct ReadOptions {
  MeasureFormat format = MeasureFormat::Auto;
  // pixel tracks: nose corners in pixels (lower-left, lower-right, upper-right, upper-left);
  // when absent, a "# corners_px: u0 v0 u1 v1 u2 v2 u3 v3" line in the file is used
  std::optional<std::array<Vec2, 4>> cornersPx;
  double tableLength = 2.84;  // L of the table the pixel corners span, m
  double tableWidth = 1.42;   // W, m
  std::string shotId;         // mywebsport: PathTrackingId to pick from a match file ("" = first)
  // s: each ball's track is thinned to one sample per this interval (thinMeasurement, noted);
  // 0 keeps every row. 1 ms keeps a 1000 frames/s camera whole: a ball at 10 m/s moves 1 cm
  // between samples, finer than any rebound or contact the comparison reads, while a denser
  // track (a 60 kHz synthetic one: 2 million rows) would cost memory and time for nothing.
  double minSampleInterval = 1e-3;
};

// Picks the format from the file name and the first bytes (JSON with PathTracking -> mywebsport,
// "#multi:" or a Tracker header -> tracker, t,ball,u,v -> pixel, t,ball,x,y -> carom,
// a "Time" column with X/Y columns -> kinovea). Throws InputError when nothing fits.
MeasureFormat detectMeasureFormat(const std::string& text, const std::string& source);

// Reads a measurement from text or a file in the given (or detected) format, then thins it
// (ReadOptions::minSampleInterval). A file larger than kMaxMeasurementBytes is refused
// before it is read (InputError naming the file and the limit).
Measurement parseMeasurement(const std::string& text, const std::string& source, const ReadOptions& opt = {});
Measurement readMeasurement(const std::string& path, const ReadOptions& opt = {});

// The individual readers (InputError with file and line on bad input).
Measurement parseCaromCsv(const std::string& text, const std::string& source);
Measurement parsePixelCsv(const std::string& text, const std::string& source, const ReadOptions& opt);
Measurement parseTrackerText(const std::string& text, const std::string& source);
Measurement parseKinoveaCsv(const std::string& text, const std::string& source);
Measurement parseMyWebSportJson(const std::string& text, const std::string& source, const ReadOptions& opt);

// Writers: the same layouts, so every reader round-trips. Pixel output needs the homography;
// mywebsport output normalises by 2.84 x 1.42 m and gives BallColor 1/2/3 to white/yellow/red.
void writeCaromCsv(std::ostream& out, const Measurement& m);
void writePixelCsv(std::ostream& out, const Measurement& m, const Homography& h);
void writeTrackerText(std::ostream& out, const Measurement& m);
void writeKinoveaCsv(std::ostream& out, const Measurement& m);
void writeMyWebSportJson(std::ostream& out, const Measurement& m);

// The table the MyWebSport normalised coordinates refer to, m.
inline constexpr double kMyWebSportLength = 2.84;
inline constexpr double kMyWebSportWidth = 1.42;

}  // namespace carom
