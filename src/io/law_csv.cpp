#include "carom/io/law_csv.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <ostream>
#include <sstream>

#include "carom/core/error.h"
#include "carom/core/format.h"
#include "carom/core/parse_number.h"
#include "carom/table/table.h"

namespace carom {
namespace {
// shortest text that reads back as the same double
std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

}  // namespace

void writeSweepCsv(std::ostream& out, LawKind kind, const std::vector<SweepRow>& rows) {
  if (kind == LawKind::CushionImpact) {
    out << "law,speed,side,top,incidence_deg,rebound_deg,rebound_speed,vx,vy,wx,wy,wz\n";
    for (const SweepRow& r : rows)
      out << r.law << ',' << fmtShortest(r.speed) << ',' << fmtShortest(r.side) << ',' << fmtShortest(r.top) << ','
          << fmtShortest(r.angleDeg) << ',' << fmtShortest(r.outAngleDeg) << ',' << fmtShortest(r.outSpeed) << ','
          << fmtShortest(r.b1.v.x()) << ',' << fmtShortest(r.b1.v.y()) << ',' << fmtShortest(r.b1.w.x()) << ','
          << fmtShortest(r.b1.w.y()) << ',' << fmtShortest(r.b1.w.z()) << '\n';
  } else {
    out << "law,speed,side,top,cut_deg,throw_deg,object_speed,cue_deflection_deg,cue_speed\n";
    for (const SweepRow& r : rows)
      out << r.law << ',' << fmtShortest(r.speed) << ',' << fmtShortest(r.side) << ',' << fmtShortest(r.top) << ','
          << fmtShortest(r.angleDeg) << ',' << fmtShortest(r.outAngleDeg) << ',' << fmtShortest(r.outSpeed) << ','
          << fmtShortest(r.cueDeflectionDeg) << ',' << fmtShortest(r.cueSpeed) << '\n';
  }
}

std::string applyLawToStatesCsv(const ImpactLaw& law, const std::string& csv, const std::string& where) {
  const bool cushion = law.kind == LawKind::CushionImpact;
  const std::vector<std::string> cols = cushion
      ? std::vector<std::string>{"cushion", "vx", "vy", "wx", "wy", "wz"}
      : std::vector<std::string>{"vx1", "vy1", "wx1", "wy1", "wz1", "vx2", "vy2",
                                 "wx2", "wy2", "wz2", "x1",  "y1",  "x2",  "y2"};
  std::istringstream in(csv);
  std::string line, out;
  int lineNo = 0;
  std::vector<std::string> header;
  std::map<std::string, size_t> at;  // column name -> index

  while (std::getline(in, line)) {
    ++lineNo;
    const std::string here = where + ":" + std::to_string(lineNo);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    std::vector<std::string> cells = splitCells(line);

    // the header: every required column once
    if (header.empty()) {
      header = cells;
      for (size_t i = 0; i < header.size(); ++i) at[header[i]] = i;
      for (const std::string& c : cols)
        if (!at.count(c)) {
          std::string need;
          for (const auto& k : cols) need += (need.empty() ? "" : ",") + k;
          throw InputError(here,
                           "missing column \"" + c + "\" (a " + std::string(cushion ? "cushion" : "ball-ball") +
                               " law needs " + need + ")");
        }
      out += line + "\n";
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(here,
                       "expected " + std::to_string(header.size()) +
                           " cells as in the "
                           "header, got " +
                           std::to_string(cells.size()));
    auto get = [&](const std::string& c) { return parseFiniteNumber(cells[at[c]], here, "column " + c); };

    if (cushion) {
      const std::string& name = cells[at["cushion"]];
      auto c = cushionFromName(name);
      if (!c) throw InputError(here, "unknown cushion \"" + name + "\" (known: bottom, right, top, left)");
      BallState b;
      b.v = Vec2(get("vx"), get("vy"));
      b.w = Vec3(get("wx"), get("wy"), get("wz"));
      law.cushion(cushionNormal(*c), b);
      cells[at["vx"]] = fmtShortest(b.v.x()), cells[at["vy"]] = fmtShortest(b.v.y());
      cells[at["wx"]] = fmtShortest(b.w.x()), cells[at["wy"]] = fmtShortest(b.w.y()),
      cells[at["wz"]] = fmtShortest(b.w.z());
    } else {
      BallState b[2];
      for (int k = 0; k < 2; ++k) {
        const std::string s = std::to_string(k + 1);
        b[k].p = Vec2(get("x" + s), get("y" + s));
        b[k].v = Vec2(get("vx" + s), get("vy" + s));
        b[k].w = Vec3(get("wx" + s), get("wy" + s), get("wz" + s));
      }
      if (!((b[1].p - b[0].p).norm() > 0.0))
        throw InputError(here, "the two ball centres coincide: no line of centres");
      law.ballBall(b[0], b[1]);
      for (int k = 0; k < 2; ++k) {
        const std::string s = std::to_string(k + 1);
        cells[at["vx" + s]] = fmtShortest(b[k].v.x()), cells[at["vy" + s]] = fmtShortest(b[k].v.y());
        cells[at["wx" + s]] = fmtShortest(b[k].w.x()), cells[at["wy" + s]] = fmtShortest(b[k].w.y());
        cells[at["wz" + s]] = fmtShortest(b[k].w.z());
      }
    }
    std::string row;
    for (size_t i = 0; i < cells.size(); ++i) row += (i ? "," : "") + cells[i];
    out += row + "\n";
  }
  if (header.empty()) throw InputError(where, "empty file: no header");
  return out;
}

}  // namespace carom
