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

struct ReadOptions {
  MeasureFormat format = MeasureFormat::Auto;
  // pixel tracks: nose corners in pixels (lower-left, lower-right, upper-right, upper-left);
  // when absent, a "# corners_px: u0 v0 u1 v1 u2 v2 u3 v3" line in the file is used
  std::optional<std::array<Vec2, 4>> cornersPx;
  double tableLength = 2.84;  // L of the table the pixel corners span, m
  double tableWidth = 1.42;   // W, m
  std::string shotId;         // mywebsport: PathTrackingId to pick from a match file ("" = first)
};

// Picks the format from the file name and the first bytes (JSON with PathTracking -> mywebsport,
// "#multi:" or a Tracker header -> tracker, t,ball,u,v -> pixel, t,ball,x,y -> carom,
// a "Time" column with X/Y columns -> kinovea). Throws InputError when nothing fits.
MeasureFormat detectMeasureFormat(const std::string& text, const std::string& source);

// Reads a measurement from text or a file in the given (or detected) format.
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
