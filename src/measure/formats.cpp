// Format dispatch, carom's own measurement CSV and pixel tracks (docs/measurements.md).
#include "carom/measure/formats.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "carom/core/error.h"
#include "carom/core/format.h"
#include "carom/core/params.h"
#include "measure/text_table.h"

namespace carom {
using namespace measure_detail;

namespace {
constexpr const char* kFormatNames[] = {"auto", "carom", "pixel", "tracker", "kinovea", "mywebsport"};

// rows of a "t,ball,<a>,<b>" CSV (carom and pixel); `a`, `b` are the coordinate column names
std::vector<RawSample> readBallCsv(const std::string& text, const std::string& source, const char* a, const char* b) {
  const auto lines = splitLines(text);
  size_t k = 0;
  while (k < lines.size() && (trim(lines[k]).empty() || trim(lines[k])[0] == '#')) ++k;
  if (k == lines.size()) throw InputError(source, "no header line (expected t,ball," + std::string(a) + "," + b + ")");
  const char delim = guessDelimiter(lines[k]);
  const auto header = splitFields(lines[k], delim);
  int ct = -1, cb = -1, ca = -1, cc = -1;
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string h = lower(header[i]);
    if (h == "t" || h == "time") ct = int(i);
    else if (h == "ball" || h == "id") cb = int(i);
    else if (h == a) ca = int(i);
    else if (h == b) cc = int(i);
  }
  const std::string where = source + ":" + std::to_string(k + 1);
  if (ct < 0 || cb < 0 || ca < 0 || cc < 0)
    throw InputError(
        where, "header must name the columns t, ball, " + std::string(a) + ", " + b + " (got \"" + lines[k] + "\")");
  const int need = std::max({ct, cb, ca, cc}) + 1;
  std::vector<RawSample> rows;
  for (size_t i = k + 1; i < lines.size(); ++i) {
    const std::string l = trim(lines[i]);
    if (l.empty() || l[0] == '#') continue;
    const auto f = splitFields(lines[i], delim);
    const std::string at = source + ":" + std::to_string(i + 1);
    if (int(f.size()) < need)
      throw InputError(at, "expected at least " + std::to_string(need) + " fields, got " + std::to_string(f.size()));
    RawSample r;
    r.line = int(i + 1);
    r.ball = f[size_t(cb)];
    if (!parseCell(f[size_t(ct)], r.t)) throw InputError(at, "time \"" + f[size_t(ct)] + "\" is not a number");
    if (!parseCell(f[size_t(ca)], r.x))
      throw InputError(at, std::string(a) + " \"" + f[size_t(ca)] + "\" is not a number");
    if (!parseCell(f[size_t(cc)], r.y))
      throw InputError(at, std::string(b) + " \"" + f[size_t(cc)] + "\" is not a number");
    if (!std::isfinite(r.x) || !std::isfinite(r.y)) r.x = r.y = NAN;
    rows.push_back(r);
  }
  return rows;
}

// "# corners_px: u0 v0 u1 v1 u2 v2 u3 v3" (commas allowed) in the file, if any
std::optional<std::array<Vec2, 4>> cornersFromFile(const std::string& text, const std::string& source) {
  const auto lines = splitLines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string l = lower(trim(lines[i]));
    if (l.rfind("#", 0) != 0 || l.find("corners_px") == std::string::npos) continue;
    std::string rest =
        lines[i].substr(lines[i].find(':') == std::string::npos ? lines[i].size() : lines[i].find(':') + 1);
    for (char& c : rest)
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    std::istringstream s(rest);
    std::array<Vec2, 4> c;
    for (int k = 0; k < 4; ++k)
      if (!(s >> c[size_t(k)].x() >> c[size_t(k)].y()))
        throw InputError(source + ":" + std::to_string(i + 1),
                         "corners_px needs 8 numbers: u v of the lower-left, "
                         "lower-right, upper-right and upper-left nose corners");
    return c;
  }
  return std::nullopt;
}

void writeRows(std::ostream& out, const Measurement& m, const std::function<Vec2(const Vec2&)>& map) {
  for (const Track& t : m.tracks) {
    std::vector<std::pair<double, const TrackSample*>> rows;
    for (const TrackSample& s : t.samples) rows.push_back({s.t, &s});
    for (double g : t.gapTimes) rows.push_back({g, nullptr});
    std::stable_sort(rows.begin(), rows.end(), [](auto& x, auto& y) { return x.first < y.first; });
    for (auto& [time, s] : rows) {
      if (s) {
        const Vec2 q = map(s->p);
        out << fmtFixed(time, 6) << "," << t.ball << "," << fmtFixed(q.x(), 6) << "," << fmtFixed(q.y(), 6) << "\n";
      } else {
        out << fmtFixed(time, 6) << "," << t.ball << ",,\n";
      }
    }
  }
}
}  // namespace

const char* measureFormatName(MeasureFormat f) { return kFormatNames[int(f)]; }

MeasureFormat measureFormatFromName(const std::string& name) {
  for (int i = 0; i < 6; ++i)
    if (lower(name) == kFormatNames[i]) return MeasureFormat(i);
  throw InputError("--format",
                   "unknown measurement format \"" + name +
                       "\" (known: auto, carom, pixel, tracker, "
                       "kinovea, mywebsport; did you mean \"" +
                       closestName(name, {"auto", "carom", "pixel", "tracker", "kinovea", "mywebsport"}) + "\"?)");
}

MeasureFormat detectMeasureFormat(const std::string& text, const std::string& source) {
  const std::string ext = lower(std::filesystem::path(source).extension().string());
  size_t first = text.find_first_not_of(" \t\r\n\xef\xbb\xbf");
  if (ext == ".json" || (first != std::string::npos && (text[first] == '{' || text[first] == '['))) {
    if (text.find("PathTracking") != std::string::npos || text.find("DataSets") != std::string::npos ||
        text.find("DeltaT_500us") != std::string::npos)
      return MeasureFormat::MyWebSport;
    throw InputError(source, "a JSON file without PathTracking/DataSets: not a MyWebSport telemetry file");
  }
  const auto lines = splitLines(text);
  std::vector<std::string> content;  // first few lines that are neither empty nor comments
  for (const auto& l0 : lines) {
    const std::string l = trim(l0);
    if (lower(l).rfind("#multi", 0) == 0) return MeasureFormat::Tracker;
    if (l.empty() || l[0] == '#') continue;
    content.push_back(l0);
    if (content.size() == 3) break;
  }
  for (size_t i = 0; i < content.size(); ++i) {
    const auto f = splitFields(content[i], guessDelimiter(content[i]));
    std::vector<std::string> h;
    for (const auto& x : f) h.push_back(lower(x));
    auto has = [&](const char* n) { return std::find(h.begin(), h.end(), n) != h.end(); };
    if ((has("t") || has("time")) && has("ball") && has("u") && has("v")) return MeasureFormat::Pixel;
    if ((has("t") || has("time")) && has("ball") && has("x") && has("y")) return MeasureFormat::Carom;
    bool timeCol = false, xCol = false;
    for (const auto& x : h) {
      timeCol = timeCol || x.rfind("time", 0) == 0;
      xCol = xCol || x == "x" || x.rfind("x (", 0) == 0 || x.find(" x") != std::string::npos ||
          x.find("/x") != std::string::npos;
    }
    // a t,x,y header as the first line: carom's format without its ball column (a Tracker
    // export would name its track on the line above)
    if (i == 0 && (has("t") || has("time")) && has("x") && has("y") && !has("ball"))
      throw InputError(source,
                       "the header \"" + trim(content[i]) +
                           "\" has no ball column: add one (t,ball,x,y with "
                           "the scene's ball ids), or give --format tracker for a one-ball Tracker export");
    if (timeCol && xCol) return MeasureFormat::Kinovea;
    if (!h.empty() && (h[0] == "t" || h[0].rfind("t (", 0) == 0) && has("x")) return MeasureFormat::Tracker;
  }
  throw InputError(source,
                   "cannot tell the measurement format (expected a t,ball,x,y or t,ball,u,v header, a "
                   "Tracker or Kinovea export or MyWebSport JSON); give --format");
}

namespace {
Measurement parseFormat(const std::string& text, const std::string& source, const ReadOptions& opt) {
  MeasureFormat f = opt.format == MeasureFormat::Auto ? detectMeasureFormat(text, source) : opt.format;
  switch (f) {
    case MeasureFormat::Carom: return parseCaromCsv(text, source);
    case MeasureFormat::Pixel: return parsePixelCsv(text, source, opt);
    case MeasureFormat::Tracker: return parseTrackerText(text, source);
    case MeasureFormat::Kinovea: return parseKinoveaCsv(text, source);
    case MeasureFormat::MyWebSport: return parseMyWebSportJson(text, source, opt);
    case MeasureFormat::Auto: break;
  }
  throw InternalError("parseMeasurement: no format");
}
}  // namespace

Measurement parseMeasurement(const std::string& text, const std::string& source, const ReadOptions& opt) {
  Measurement m = parseFormat(text, source, opt);
  thinMeasurement(m, opt.minSampleInterval);
  return m;
}

Measurement readMeasurement(const std::string& path, const ReadOptions& opt) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a folder, not a measurement file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open measurement file");
  // the size first, so a file too large is refused before it fills the memory
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size > 0 && double(size) > kMaxMeasurementBytes)
    throw InputError(path, fmt("%.0f", double(size) / (1024 * 1024)) + " MB, more than the " +
                               fmt("%.0f", kMaxMeasurementBytes / (1024 * 1024)) +
                               " MB a measurement file may have (docs/bad-inputs.md): split it into shots");
  std::string text;
  if (size > 0) {
    text.resize(size_t(size));
    in.seekg(0);
    in.read(text.data(), size);
    if (in.gcount() != size) throw InputError(path, "could not read the whole file");
  } else {  // a pipe or a special file: no size known
    in.clear();
    in.seekg(0);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  return parseMeasurement(text, path, opt);
}

Measurement parseCaromCsv(const std::string& text, const std::string& source) {
  return buildMeasurement(readBallCsv(text, source, "x", "y"), source, "carom");
}

Measurement parsePixelCsv(const std::string& text, const std::string& source, const ReadOptions& opt) {
  auto corners = opt.cornersPx ? opt.cornersPx : cornersFromFile(text, source);
  if (!corners)
    throw InputError(source,
                     "pixel tracks need the four cushion-nose corners in pixels (--corners u0,v0,u1,v1,u2,v2,u3,v3 "
                     "or a \"# corners_px: ...\" line)");
  const Homography h = homographyFromCorners(*corners, opt.tableLength, opt.tableWidth, source + ": corners");
  auto rows = readBallCsv(text, source, "u", "v");
  for (RawSample& r : rows) {
    if (!std::isfinite(r.x)) continue;
    const Vec2 p = h.apply({r.x, r.y});
    r.x = p.x();
    r.y = p.y();
  }
  Measurement m = buildMeasurement(std::move(rows), source, "pixel");
  m.notes.push_back("pixels mapped to the table by the homography of the four nose corners (" +
                    fmtFixed(opt.tableLength, 3) + " x " + fmtFixed(opt.tableWidth, 3) + " m)");
  return m;
}

void writeCaromCsv(std::ostream& out, const Measurement& m) {
  out << "t,ball,x,y\n";
  writeRows(out, m, [](const Vec2& p) { return p; });
}

void writePixelCsv(std::ostream& out, const Measurement& m, const Homography& h) {
  out << "t,ball,u,v\n";
  writeRows(out, m, [&](const Vec2& p) { return h.inverse(p); });
}

}  // namespace carom
