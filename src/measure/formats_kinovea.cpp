// Kinovea trajectory CSV export (docs/measurements.md).
//
// Kinovea's export layout has changed between versions, so the reader accepts both shapes it
// has used, with units taken from the column headers:
//  - blocks: a title line naming the trajectory (a single cell, optionally "Trajectory: name" or
//    "# name"), a header "Time (ms);X (cm);Y (cm)", rows, a blank line before the next block;
//  - wide:   one header "Time (ms),white X (cm),white Y (cm),yellow X (cm),..." (or "white/X").
// Time: "(ms)", "(s)" or a timecode h:mm:ss.xx / mm:ss.xx in the cells; no unit means seconds.
// Length: "(mm)", "(cm)", "(m)"; no unit means metres; "(px)" is refused (use the pixel format).
// Separators ',', ';' or tab; a decimal comma is accepted when the separator is not a comma.
// The calibrated coordinate system must have its origin at the lower-left nose corner, x along
// the long rail and y up (Kinovea's default for calibrated coordinates).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "carom/core/error.h"
#include "carom/measure/formats.h"
#include "measure/text_table.h"

namespace carom {
using namespace measure_detail;

namespace {
struct Column {
  enum Kind { Time, X, Y, Other } kind = Other;
  std::string name;    // trajectory name ("" when the header has none)
  double scale = 1.0;  // to SI
  bool timecode = false;
};

// unit in parentheses at the end of a header cell, lower case, "" when none
std::string unitOf(const std::string& h) {
  auto a = h.rfind('('), b = h.rfind(')');
  if (a == std::string::npos || b == std::string::npos || b < a) return "";
  return lower(trim(h.substr(a + 1, b - a - 1)));
}

std::string stripUnit(const std::string& h) {
  auto a = h.rfind('(');
  return trim(a == std::string::npos ? h : h.substr(0, a));
}

Column classify(const std::string& cell, const std::string& where) {
  Column c;
  const std::string base = stripUnit(cell), unit = unitOf(cell), l = lower(base);
  if (l == "time" || l == "t" || l.rfind("time", 0) == 0) {
    c.kind = Column::Time;
    if (unit == "ms") c.scale = 1e-3;
    else if (unit == "s" || unit.empty()) c.scale = 1.0;
    else if (unit == "timecode" || unit == "hh:mm:ss") c.timecode = true;
    else throw InputError(where, "unknown time unit \"" + unit + "\" in column \"" + cell + "\"");
    return c;
  }
  // "<name> X", "<name>/X", "<name>.X", "X"
  char axis = 0;
  std::string name;
  if (l == "x" || l == "y") axis = l[0];
  else if (l.size() >= 2 && (l.back() == 'x' || l.back() == 'y') &&
           (l[l.size() - 2] == ' ' || l[l.size() - 2] == '/' || l[l.size() - 2] == '.' || l[l.size() - 2] == '_')) {
    axis = l.back();
    name = trim(base.substr(0, base.size() - 2));
  }
  if (!axis) return c;
  c.kind = axis == 'x' ? Column::X : Column::Y;
  c.name = name;
  if (unit == "m" || unit.empty()) c.scale = 1.0;
  else if (unit == "cm") c.scale = 1e-2;
  else if (unit == "mm") c.scale = 1e-3;
  else if (unit == "px" || unit == "pixels")
    throw InputError(where,
                     "Kinovea coordinates are in pixels: calibrate the table in Kinovea or export t,ball,u,v "
                     "and use --format pixel with --corners");
  else throw InputError(where, "unknown length unit \"" + unit + "\" in column \"" + cell + "\"");
  return c;
}

bool parseTime(const std::string& s, const Column& c, bool decimalComma, double& t) {
  if (c.timecode || s.find(':') != std::string::npos) {
    // h:mm:ss.xx or mm:ss.xx
    double parts[3] = {0, 0, 0};
    int n = 0;
    size_t start = 0;
    std::string str = trim(s);
    for (size_t k = 0; k <= str.size() && n < 3; ++k)
      if (k == str.size() || str[k] == ':') {
        if (!parseCell(str.substr(start, k - start), parts[n], decimalComma)) return false;
        ++n;
        start = k + 1;
      }
    if (n == 2) t = parts[0] * 60 + parts[1];
    else if (n == 3) t = parts[0] * 3600 + parts[1] * 60 + parts[2];
    else return false;
    return true;
  }
  if (!parseCell(s, t, decimalComma)) return false;
  t *= c.scale;
  return true;
}
}  // namespace

Measurement parseKinoveaCsv(const std::string& text, const std::string& source) {
  const auto lines = splitLines(text);
  const std::string stem = std::filesystem::path(source).stem().string();
  std::vector<RawSample> rows;
  std::string title;  // current block title
  std::set<std::string> names;
  size_t k = 0;
  int blocks = 0;
  while (k < lines.size()) {
    const std::string l = trim(lines[k]);
    if (l.empty()) {
      ++k;
      continue;
    }
    const char delim = guessDelimiter(lines[k]);
    auto f = splitFields(lines[k], delim);
    std::vector<Column> cols;
    bool isHeader = false;
    try {
      for (const auto& cell : f) cols.push_back(classify(cell, source + ":" + std::to_string(k + 1)));
      isHeader = !cols.empty() && cols[0].kind == Column::Time &&
          std::any_of(cols.begin(), cols.end(), [](const Column& c) { return c.kind == Column::X; });
    } catch (const InputError&) {
      if (f.size() > 1) throw;
    }
    if (!isHeader) {
      // a title line (trajectory name) or a comment
      std::string t = l;
      if (t[0] == '#') t = trim(t.substr(1));
      const std::string lt = lower(t);
      for (const char* p : {"trajectory:", "trajectory", "track:", "name:"})
        if (lt.rfind(p, 0) == 0) {
          t = trim(t.substr(std::string(p).size()));
          break;
        }
      if (f.size() == 1 || l[0] == '#') title = t;
      ++k;
      continue;
    }
    ++blocks;
    const bool decimalComma = delim != ',';
    // name every X/Y column
    for (Column& c : cols)
      if ((c.kind == Column::X || c.kind == Column::Y) && c.name.empty())
        c.name = !title.empty() ? title : (stem.empty() ? "trajectory" : stem);
    for (const Column& c : cols)
      if (c.kind == Column::X && !names.insert(c.name).second)
        throw InputError(source + ":" + std::to_string(k + 1), "trajectory \"" + c.name + "\" appears twice");
    const size_t headerLine = k;
    ++k;
    for (; k < lines.size() && !trim(lines[k]).empty(); ++k) {
      const auto v = splitFields(lines[k], delim);
      const std::string at = source + ":" + std::to_string(k + 1);
      if (!isNumber(v[0], decimalComma) && v[0].find(':') == std::string::npos) break;  // next title
      double t;
      if (!parseTime(v[0], cols[0], decimalComma, t))
        throw InputError(at, "time \"" + v[0] + "\" is not a number or timecode");
      for (size_t c = 0; c < cols.size(); ++c) {
        if (cols[c].kind != Column::X) continue;
        size_t cy = c + 1;
        while (cy < cols.size() && !(cols[cy].kind == Column::Y && cols[cy].name == cols[c].name)) ++cy;
        if (cy == cols.size())
          throw InputError(source + ":" + std::to_string(headerLine + 1),
                           "no Y column for trajectory \"" + cols[c].name + "\"");
        RawSample r;
        r.line = int(k + 1);
        r.t = t;
        r.ball = cols[c].name;
        const std::string sx = c < v.size() ? v[c] : "", sy = cy < v.size() ? v[cy] : "";
        if (!parseCell(sx, r.x, decimalComma)) throw InputError(at, "X \"" + sx + "\" is not a number");
        if (!parseCell(sy, r.y, decimalComma)) throw InputError(at, "Y \"" + sy + "\" is not a number");
        r.x *= cols[c].scale;
        r.y *= cols[cy].scale;
        rows.push_back(r);
      }
    }
    title.clear();
  }
  if (blocks == 0)
    throw InputError(source, "no Kinovea trajectory header (a \"Time\" column followed by X and Y columns)");
  return buildMeasurement(std::move(rows), source, "kinovea");
}

void writeKinoveaCsv(std::ostream& out, const Measurement& m) {
  char buf[96];
  for (const Track& t : m.tracks) {
    out << "Trajectory: " << t.ball << "\n";
    out << "Time (ms);X (mm);Y (mm)\n";
    for (const TrackSample& s : t.samples) {
      std::snprintf(buf, sizeof buf, "%.4f;%.4f;%.4f\n", s.t * 1e3, s.p.x() * 1e3, s.p.y() * 1e3);
      out << buf;
    }
    out << "\n";
  }
}

}  // namespace carom
