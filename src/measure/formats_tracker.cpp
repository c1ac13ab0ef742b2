// Open Source Physics Tracker "Export Data" text (docs/measurements.md).
//
// One track:            "<track name>" / "t<TAB>x<TAB>y..." / rows
// Several ("#multi:"):  "#multi:" / "<TAB>name A<TAB><TAB>name B..." / "t<TAB>x<TAB>y<TAB>x<TAB>y" / rows
// Every (x, y) column pair belongs to the track named above its x column (or the nearest name to
// its left). Other columns (v, a, ...) are ignored. World units must be metres with the origin at
// the lower-left nose corner and x along the long rail. Tab, semicolon or comma separated; a
// decimal comma is accepted when the separator is not a comma.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "carom/core/error.h"
#include "carom/measure/formats.h"
#include "measure/text_table.h"

namespace carom {
using namespace measure_detail;

Measurement parseTrackerText(const std::string& text, const std::string& source) {
  const auto lines = splitLines(text);
  size_t k = 0;
  auto skipBlank = [&] {
    while (k < lines.size() && trim(lines[k]).empty()) ++k;
  };
  skipBlank();
  if (k == lines.size()) throw InputError(source, "empty Tracker export");
  std::vector<std::string> names;  // per column index, "" where none
  bool multi = false;
  if (lower(trim(lines[k])).rfind("#multi", 0) == 0) {
    multi = true;
    ++k;
    skipBlank();
    if (k == lines.size()) throw InputError(source, "Tracker #multi export without a track-name line");
    names = splitFields(
        lines[k],
        guessDelimiter(lines[k]) == ',' && lines[k].find('\t') != std::string::npos ? '\t' : guessDelimiter(lines[k]));
    ++k;
  } else {
    // a single-field line before the header is the track name
    const auto f = splitFields(lines[k], guessDelimiter(lines[k]));
    const std::string first = lower(f[0]);
    if (f.size() == 1 && first != "t" && first.rfind("t (", 0) != 0) {
      names = {trim(lines[k])};
      ++k;
    }
  }
  skipBlank();
  if (k == lines.size()) throw InputError(source, "Tracker export without a header line");
  const char delim = guessDelimiter(lines[k]);
  const bool decimalComma = delim != ',';
  const auto header = splitFields(lines[k], delim);
  const size_t headerLine = k;
  if (header.empty() || (lower(header[0]) != "t" && lower(header[0]).rfind("t (", 0) != 0))
    throw InputError(source + ":" + std::to_string(k + 1),
                     "Tracker header must start with the time column \"t\" (got \"" + lines[k] + "\")");
  if (multi) names = splitFields(lines[headerLine - 1], delim);
  // (x, y) pairs and their track names
  struct Pair {
    size_t cx, cy;
    std::string name;
  };
  std::vector<Pair> pairs;
  const std::string stem = std::filesystem::path(source).stem().string();
  for (size_t c = 1; c < header.size(); ++c) {
    if (lower(header[c]) != "x" && lower(header[c]).rfind("x (", 0) != 0) continue;
    size_t cy = c + 1;
    while (cy < header.size() && lower(header[cy]) != "y" && lower(header[cy]).rfind("y (", 0) != 0 &&
           lower(header[cy]) != "x")
      ++cy;
    if (cy >= header.size() || lower(header[cy]) == "x")
      throw InputError(source + ":" + std::to_string(headerLine + 1),
                       "x column " + std::to_string(c + 1) + " has no matching y column");
    std::string name;
    if (multi) {
      for (size_t j = std::min(c, names.size() ? names.size() - 1 : 0) + 1; j-- > 0;)
        if (j < names.size() && !names[j].empty()) {
          name = names[j];
          break;
        }
    } else if (!names.empty()) {
      name = names[0];
    }
    if (name.empty()) name = stem.empty() ? "mass A" : stem;
    pairs.push_back({c, cy, name});
  }
  if (pairs.empty())
    throw InputError(source + ":" + std::to_string(headerLine + 1), "Tracker header has no x, y columns");
  std::set<std::string> seen;
  for (const Pair& p : pairs)
    if (!seen.insert(p.name).second)
      throw InputError(source + ":" + std::to_string(headerLine + 1),
                       "two column pairs belong to track \"" + p.name + "\"");
  std::vector<RawSample> rows;
  for (size_t i = headerLine + 1; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    const auto f = splitFields(lines[i], delim);
    const std::string at = source + ":" + std::to_string(i + 1);
    double t;
    if (!parseCell(f[0], t, decimalComma)) throw InputError(at, "time \"" + f[0] + "\" is not a number");
    if (!std::isfinite(t)) continue;  // a row without time carries nothing
    for (const Pair& p : pairs) {
      RawSample r;
      r.line = int(i + 1);
      r.t = t;
      r.ball = p.name;
      const std::string sx = p.cx < f.size() ? f[p.cx] : "", sy = p.cy < f.size() ? f[p.cy] : "";
      if (!parseCell(sx, r.x, decimalComma)) throw InputError(at, "x \"" + sx + "\" is not a number");
      if (!parseCell(sy, r.y, decimalComma)) throw InputError(at, "y \"" + sy + "\" is not a number");
      if (!std::isfinite(r.x) || !std::isfinite(r.y)) {
        // Tracker leaves both cells empty in frames where a track has no step: a gap only when
        // another track has a position in that row (otherwise the row is just padding)
        r.x = r.y = NAN;
      }
      rows.push_back(r);
    }
  }
  Measurement m = buildMeasurement(std::move(rows), source, "tracker");
  m.notes.push_back("Tracker world coordinates read as metres in the table frame");
  return m;
}

void writeTrackerText(std::ostream& out, const Measurement& m) {
  std::set<double> times;
  for (const Track& t : m.tracks) {
    for (const TrackSample& s : t.samples) times.insert(s.t);
    for (double g : t.gapTimes) times.insert(g);
  }
  out << "#multi:\n";
  for (const Track& t : m.tracks) out << "\t" << t.ball << "\t";
  out << "\nt";
  for (size_t i = 0; i < m.tracks.size(); ++i) out << "\tx\ty";
  out << "\n";
  char buf[64];
  for (double time : times) {
    std::snprintf(buf, sizeof buf, "%.6f", time);
    out << buf;
    for (const Track& t : m.tracks) {
      auto it = std::lower_bound(t.samples.begin(), t.samples.end(), time,
                                 [](const TrackSample& s, double x) { return s.t < x; });
      if (it != t.samples.end() && it->t == time) {
        std::snprintf(buf, sizeof buf, "\t%.6f\t%.6f", it->p.x(), it->p.y());
        out << buf;
      } else {
        out << "\t\t";
      }
    }
    out << "\n";
  }
}

}  // namespace carom
