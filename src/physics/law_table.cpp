#include "carom/physics/law_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <ostream>
#include <sstream>

#include "carom/core/error.h"
#include "carom/physics/impact.h"
#include "carom/table/table.h"

namespace carom {
namespace {
constexpr double kDeg = M_PI / 180.0;

// shortest text that reads back as the same double
std::string num(double x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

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

// a finite number, or InputError naming the place
double parseFinite(const std::string& text, const std::string& where, const std::string& what) {
  const char* b = text.c_str();
  char* e = nullptr;
  const double x = std::strtod(b, &e);
  if (text.empty() || e == b || *e != '\0')
    throw InputError(where, what + ": not a number: \"" + text + "\"");
  if (!std::isfinite(x)) throw InputError(where, what + ": not a finite number: \"" + text + "\"");
  return x;
}

std::string knownNames() {
  std::string s;
  for (const auto& n : impactLawNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// resolving and applying a law

void ImpactLaw::cushion(const Vec2& n, BallState& b) const {
  if (law) law->cushion(ball, base, params.data(), n, b);
  else hanCushionImpact(ball, base.eps, base.e_rail, base.mu_rail, b.v, b.w, n);
  // docs/conventions.md §3: a centre still moving into the cushion keeps no normal speed
  if (b.v.dot(n) > 0.0) b.v -= b.v.dot(n) * n;
}

void ImpactLaw::ballBall(BallState& b1, BallState& b2) const {
  if (law) law->ballBall(ball, base, params.data(), b1, b2);
  else hanBallBallImpact(base.e_ball, b1.p, b1.v, b2.p, b2.v);
}

std::vector<std::string> impactLawNames() {
  std::vector<std::string> names{"han2005", "han2005_ball"};
  for (const Law* l : registeredLaws())
    if (l->kind == LawKind::CushionImpact || l->kind == LawKind::BallImpact)
      names.push_back(l->name);
  return names;
}

ImpactLaw makeImpactLaw(const std::string& name,
                        const std::vector<std::pair<std::string, double>>& overrides,
                        const std::string& preset) {
  ImpactLaw out;
  out.name = name;
  out.ball = ballPreset(preset, "--table");
  out.base = physicsPreset(preset, "--table");
  if (name == "han2005") {
    out.kind = LawKind::CushionImpact;
  } else if (name == "han2005_ball") {
    out.kind = LawKind::BallImpact;
  } else {
    out.law = findLaw(name);
    if (!out.law)
      throw InputError("", "unknown impact law \"" + name + "\" (did you mean \"" +
                               closestName(name, impactLawNames()) + "\"? known: " + knownNames() +
                               ")");
    if (out.law->kind != LawKind::CushionImpact && out.law->kind != LawKind::BallImpact)
      throw InputError("", "\"" + name + "\" is a " + lawKindName(out.law->kind) +
                               " law, not an impact law (impact laws: " + knownNames() + ")");
    out.kind = out.law->kind;
    for (const ParamSpec& s : out.law->params) out.params.push_back(s.defaultValue);
  }

  // overrides: the law's own parameters first, then the baseline's
  for (const auto& [key, value] : overrides) {
    const std::string where = "--param " + key;
    const ParamSpec* spec = nullptr;
    double* slot = nullptr;
    if (out.law) {
      for (size_t i = 0; i < out.law->params.size(); ++i)
        if (key == out.law->params[i].name) spec = &out.law->params[i], slot = &out.params[i];
    }
    if (!slot) {
      for (const ParamSpec& s : baselineParamSpecs())
        if (key == s.name) spec = &s, slot = paramByName(out.base, key);
    }
    if (!slot) {
      std::vector<std::string> known;
      if (out.law)
        for (const ParamSpec& s : out.law->params) known.push_back(s.name);
      for (const ParamSpec& s : baselineParamSpecs()) known.push_back(s.name);
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(where, "unknown parameter for " + name + " (did you mean \"" +
                                  closestName(key, known) + "\"? known: " + list + ")");
    }
    if (!std::isfinite(value) || value < spec->lo || value > spec->hi)
      throw InputError(where, "value " + num(value) + " outside the bounds [" + num(spec->lo) +
                                  ", " + num(spec->hi) + "] " + spec->unit);
    *slot = value;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// sweeps

namespace {
// spin of a ball moving at v: top (z x v)/R plus side spin -side V/R about z (SweepGrid)
Vec3 sweepSpin(const Vec2& v, double side, double top, double R) {
  return top * Vec3(-v.y(), v.x(), 0.0) / R + Vec3(0.0, 0.0, -side * v.norm() / R);
}
}  // namespace

std::vector<SweepRow> sweepLaws(const std::vector<ImpactLaw>& laws, const SweepGrid& grid) {
  std::vector<SweepRow> rows;
  if (laws.empty()) return rows;
  for (const ImpactLaw& l : laws)
    if (l.kind != laws.front().kind)
      throw InputError("", "cannot sweep " + laws.front().name + " and " + l.name +
                               " together: one is a cushion law, the other a ball-ball law");
  for (const ImpactLaw& l : laws)
    for (double V : grid.speeds)
      for (double top : grid.tops)
        for (double side : grid.sides)
          for (double aDeg : grid.anglesDeg) {
            SweepRow r;
            r.law = l.name, r.speed = V, r.side = side, r.top = top, r.angleDeg = aDeg;
            const double a = aDeg * kDeg;
            const Vec2 v0 = V * Vec2(std::cos(a), std::sin(a));
            const double R = l.ball.R;
            if (l.kind == LawKind::CushionImpact) {
              // the right cushion, n = +x
              r.b1.p = Vec2(1.0, 0.6);
              r.b1.v = v0;
              r.b1.w = sweepSpin(v0, side, top, R);
              l.cushion(Vec2(1.0, 0.0), r.b1);
              r.outAngleDeg = std::atan2(r.b1.v.y(), -r.b1.v.x()) / kDeg;
              r.outSpeed = r.b1.v.norm();
            } else {
              r.b1.p = Vec2(1.0, 0.6);
              r.b2.p = r.b1.p + Vec2(2.0 * R, 0.0);
              r.b1.v = v0;
              r.b1.w = sweepSpin(v0, side, top, R);
              l.ballBall(r.b1, r.b2);
              r.outAngleDeg = std::atan2(r.b2.v.y(), r.b2.v.x()) / kDeg;
              r.outSpeed = r.b2.v.norm();
              const Vec2& u = r.b1.v;
              r.cueDeflectionDeg =
                  std::atan2(v0.x() * u.y() - v0.y() * u.x(), v0.dot(u)) / kDeg;
              r.cueSpeed = u.norm();
            }
            rows.push_back(r);
          }
  return rows;
}

void writeSweepCsv(std::ostream& out, LawKind kind, const std::vector<SweepRow>& rows) {
  if (kind == LawKind::CushionImpact) {
    out << "law,speed,side,top,incidence_deg,rebound_deg,rebound_speed,vx,vy,wx,wy,wz\n";
    for (const SweepRow& r : rows)
      out << r.law << ',' << num(r.speed) << ',' << num(r.side) << ',' << num(r.top) << ','
          << num(r.angleDeg) << ',' << num(r.outAngleDeg) << ',' << num(r.outSpeed) << ','
          << num(r.b1.v.x()) << ',' << num(r.b1.v.y()) << ',' << num(r.b1.w.x()) << ','
          << num(r.b1.w.y()) << ',' << num(r.b1.w.z()) << '\n';
  } else {
    out << "law,speed,side,top,cut_deg,throw_deg,object_speed,cue_deflection_deg,cue_speed\n";
    for (const SweepRow& r : rows)
      out << r.law << ',' << num(r.speed) << ',' << num(r.side) << ',' << num(r.top) << ','
          << num(r.angleDeg) << ',' << num(r.outAngleDeg) << ',' << num(r.outSpeed) << ','
          << num(r.cueDeflectionDeg) << ',' << num(r.cueSpeed) << '\n';
  }
}

namespace {
// a "nice" axis range and tick step covering [lo, hi]
struct Axis {
  double lo, hi, step;
};
Axis niceAxis(double lo, double hi) {
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;
  const double raw = (hi - lo) / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (f * mag >= raw) { step = f * mag; break; }
  return {std::floor(lo / step) * step, std::ceil(hi / step) * step, step};
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(x) < 1e-12 ? 0.0 : x);
  return buf;
}
}  // namespace

void writeSweepSvg(std::ostream& out, LawKind kind, const std::vector<SweepRow>& rows) {
  const bool cushion = kind == LawKind::CushionImpact;
  // series: laws (dash), spin pairs (colour), speeds (panel rows)
  std::vector<std::string> laws;
  std::vector<std::pair<double, double>> spins;  // (side, top)
  std::vector<double> speeds;
  for (const SweepRow& r : rows) {
    if (std::find(laws.begin(), laws.end(), r.law) == laws.end()) laws.push_back(r.law);
    if (std::find(spins.begin(), spins.end(), std::make_pair(r.side, r.top)) == spins.end())
      spins.push_back({r.side, r.top});
    if (std::find(speeds.begin(), speeds.end(), r.speed) == speeds.end()) speeds.push_back(r.speed);
  }
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                           "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  const char* dashes[] = {"", "7,4", "2,3", "10,3,2,3"};
  const std::string xLabel = cushion ? "incidence angle from the normal (deg)" : "cut angle (deg)";
  const std::string yLabel[2] = {cushion ? "rebound angle from the normal (deg)"
                                         : "object ball throw angle (deg)",
                                 cushion ? "rebound speed (m/s)" : "cue ball deflection (deg)"};
  auto value = [cushion](const SweepRow& r, int q) {
    return q == 0 ? r.outAngleDeg : (cushion ? r.outSpeed : r.cueDeflectionDeg);
  };

  // shared scales per quantity
  double xlo = 1e300, xhi = -1e300, ylo[2] = {1e300, 1e300}, yhi[2] = {-1e300, -1e300};
  for (const SweepRow& r : rows) {
    xlo = std::min(xlo, r.angleDeg), xhi = std::max(xhi, r.angleDeg);
    for (int q = 0; q < 2; ++q) ylo[q] = std::min(ylo[q], value(r, q)), yhi[q] = std::max(yhi[q], value(r, q));
  }
  if (rows.empty()) xlo = 0, xhi = 90, ylo[0] = ylo[1] = 0, yhi[0] = yhi[1] = 1;
  const Axis ax = niceAxis(xlo, xhi);
  const Axis ay[2] = {niceAxis(ylo[0], yhi[0]), niceAxis(ylo[1], yhi[1])};

  const double pw = 380, ph = 240, ml = 70, mt = 40, gapX = 90, gapY = 70;
  const double legendH = 24.0 * double(std::max(laws.size(), spins.size())) + 20;
  const double W = ml + 2 * pw + gapX + 40;
  const double H = legendH + mt + double(speeds.size()) * (ph + gapY) + 10;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";

  // legend: laws by dash, spins by colour
  for (size_t i = 0; i < laws.size(); ++i) {
    const double y = 20 + 24.0 * double(i);
    out << "<line x1=\"" << ml << "\" y1=\"" << y << "\" x2=\"" << ml + 40 << "\" y2=\"" << y
        << "\" stroke=\"black\" stroke-width=\"2\" stroke-dasharray=\"" << dashes[i % 4]
        << "\"/><text x=\"" << ml + 48 << "\" y=\"" << y + 4 << "\">" << laws[i] << "</text>\n";
  }
  for (size_t i = 0; i < spins.size(); ++i) {
    const double y = 20 + 24.0 * double(i), x = ml + pw + gapX;
    out << "<line x1=\"" << x << "\" y1=\"" << y << "\" x2=\"" << x + 40 << "\" y2=\"" << y
        << "\" stroke=\"" << colours[i % 10] << "\" stroke-width=\"2\"/><text x=\"" << x + 48
        << "\" y=\"" << y + 4 << "\">side " << fmt(spins[i].first) << ", top "
        << fmt(spins[i].second) << " (units of V/R)</text>\n";
  }

  for (size_t si = 0; si < speeds.size(); ++si)
    for (int q = 0; q < 2; ++q) {
      const double x0 = ml + q * (pw + gapX), y0 = legendH + mt + double(si) * (ph + gapY);
      auto X = [&](double x) { return x0 + (x - ax.lo) / (ax.hi - ax.lo) * pw; };
      auto Y = [&](double y) { return y0 + ph - (y - ay[q].lo) / (ay[q].hi - ay[q].lo) * ph; };
      // frame, grid and ticks
      out << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << pw << "\" height=\"" << ph
          << "\" fill=\"none\" stroke=\"black\"/>\n";
      for (double t = ax.lo; t <= ax.hi + 1e-9 * ax.step; t += ax.step)
        out << "<line x1=\"" << X(t) << "\" y1=\"" << y0 << "\" x2=\"" << X(t) << "\" y2=\""
            << y0 + ph << "\" stroke=\"#ddd\"/><text x=\"" << X(t) << "\" y=\"" << y0 + ph + 15
            << "\" text-anchor=\"middle\">" << fmt(t) << "</text>\n";
      for (double t = ay[q].lo; t <= ay[q].hi + 1e-9 * ay[q].step; t += ay[q].step)
        out << "<line x1=\"" << x0 << "\" y1=\"" << Y(t) << "\" x2=\"" << x0 + pw << "\" y2=\""
            << Y(t) << "\" stroke=\"#ddd\"/><text x=\"" << x0 - 5 << "\" y=\"" << Y(t) + 4
            << "\" text-anchor=\"end\">" << fmt(t) << "</text>\n";
      out << "<text x=\"" << x0 + pw / 2 << "\" y=\"" << y0 + ph + 32
          << "\" text-anchor=\"middle\">" << xLabel << "</text>\n"
          << "<text x=\"" << x0 + pw / 2 << "\" y=\"" << y0 - 8
          << "\" text-anchor=\"middle\" font-weight=\"bold\">" << yLabel[q] << ", V = "
          << fmt(speeds[si]) << " m/s</text>\n";
      // one polyline per law and spin
      for (size_t li = 0; li < laws.size(); ++li)
        for (size_t ci = 0; ci < spins.size(); ++ci) {
          std::string pts;
          for (const SweepRow& r : rows)
            if (r.law == laws[li] && r.speed == speeds[si] && r.side == spins[ci].first &&
                r.top == spins[ci].second)
              pts += fmt(X(r.angleDeg)) + "," + fmt(Y(value(r, q))) + " ";
          if (pts.empty()) continue;
          out << "<polyline fill=\"none\" stroke=\"" << colours[ci % 10]
              << "\" stroke-width=\"1.8\" stroke-dasharray=\"" << dashes[li % 4] << "\" points=\""
              << pts << "\"/>\n";
        }
    }
  out << "</svg>\n";
}

std::vector<double> parseNumberList(const std::string& text, const std::string& what) {
  std::vector<double> out;
  const std::string t = trim(text);
  if (t.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream s(t);
    while (std::getline(s, part, ':')) parts.push_back(trim(part));
    if (parts.size() != 3)
      throw InputError(what, "expected start:stop:step, got \"" + text + "\"");
    const double a = parseFinite(parts[0], what, "start"), b = parseFinite(parts[1], what, "stop"),
                 st = parseFinite(parts[2], what, "step");
    if (!(st > 0.0) || b < a)
      throw InputError(what, "need stop >= start and step > 0 in \"" + text + "\"");
    const long n = std::lround(std::floor((b - a) / st + 1e-9));
    if (n > 100000) throw InputError(what, "too many values in \"" + text + "\"");
    for (long i = 0; i <= n; ++i) out.push_back(a + double(i) * st);
    return out;
  }
  for (const std::string& c : splitCells(t)) out.push_back(parseFinite(c, what, "value"));
  if (out.empty()) throw InputError(what, "empty list");
  return out;
}

// ---------------------------------------------------------------------------------------------
// pre-impact states

std::string applyLawToStatesCsv(const ImpactLaw& law, const std::string& csv,
                                const std::string& where) {
  const bool cushion = law.kind == LawKind::CushionImpact;
  const std::vector<std::string> cols =
      cushion ? std::vector<std::string>{"cushion", "vx", "vy", "wx", "wy", "wz"}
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
          throw InputError(here, "missing column \"" + c + "\" (a " +
                                     std::string(cushion ? "cushion" : "ball-ball") +
                                     " law needs " + need + ")");
        }
      out += line + "\n";
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(here, "expected " + std::to_string(header.size()) + " cells as in the "
                             "header, got " + std::to_string(cells.size()));
    auto get = [&](const std::string& c) { return parseFinite(cells[at[c]], here, "column " + c); };

    if (cushion) {
      const std::string& name = cells[at["cushion"]];
      auto c = cushionFromName(name);
      if (!c)
        throw InputError(here, "unknown cushion \"" + name + "\" (known: bottom, right, top, left)");
      BallState b;
      b.v = Vec2(get("vx"), get("vy"));
      b.w = Vec3(get("wx"), get("wy"), get("wz"));
      law.cushion(cushionNormal(*c), b);
      cells[at["vx"]] = num(b.v.x()), cells[at["vy"]] = num(b.v.y());
      cells[at["wx"]] = num(b.w.x()), cells[at["wy"]] = num(b.w.y()), cells[at["wz"]] = num(b.w.z());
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
        cells[at["vx" + s]] = num(b[k].v.x()), cells[at["vy" + s]] = num(b[k].v.y());
        cells[at["wx" + s]] = num(b[k].w.x()), cells[at["wy" + s]] = num(b[k].w.y());
        cells[at["wz" + s]] = num(b[k].w.z());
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
