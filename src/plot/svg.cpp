// SVG of a laid-out figure: one element per primitive, in the layout's drawing order.
#include <cstdio>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/plot/figure.h"
#include "carom/plot/layout.h"

namespace carom::plot {
namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  std::string s = b;
  // 12.50 -> 12.5, 3.00 -> 3
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string hex(Colour c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%06x", unsigned(c & 0xffffff));
  return b;
}

std::string escape(const std::string& t) {
  std::string s;
  for (char c : t) {
    if (c == '&') s += "&amp;";
    else if (c == '<') s += "&lt;";
    else if (c == '>') s += "&gt;";
    else if (c == '"') s += "&quot;";
    else if (c == '\'') s += "&apos;";
    else s += c;
  }
  return s;
}

void line(std::ostream& o, const LaidLine& l) {
  o << "<polyline fill='none' stroke='" << hex(l.colour) << "' stroke-width='" << num(l.width)
    << "' stroke-linejoin='round' stroke-linecap='round'";
  if (!l.dash.empty()) {
    o << " stroke-dasharray='";
    for (size_t i = 0; i < l.dash.size(); ++i) o << (i ? "," : "") << num(l.dash[i]);
    o << "'";
  }
  o << " points='";
  for (size_t i = 0; i < l.points.size(); ++i) o << (i ? " " : "") << num(l.points[i].x) << ',' << num(l.points[i].y);
  o << "'/>\n";
}

void marker(std::ostream& o, const LaidMarker& m) {
  o << "<circle cx='" << num(m.centre.x) << "' cy='" << num(m.centre.y) << "' r='" << num(0.5 * m.size)
    << "' fill='" << hex(m.colour) << "' stroke='white' stroke-width='0.8'/>\n";
}

std::string svgOf(const FigureLayout& L) {
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << L.width << "' height='" << L.height << "' viewBox='0 0 "
    << L.width << ' ' << L.height << "' font-family='DejaVu Sans, Verdana, sans-serif'>\n";
  o << "<rect width='100%' height='100%' fill='" << hex(L.background) << "'/>\n";
  for (const LaidLine& l : L.dataLines) line(o, l);
  for (const LaidMarker& m : L.dataMarkers) marker(o, m);
  for (const LaidRect& r : L.boxes)
    o << "<rect x='" << num(r.x0) << "' y='" << num(r.y0) << "' width='" << num(r.x1 - r.x0) << "' height='"
      << num(r.y1 - r.y0) << "' fill='" << hex(r.fill) << "' fill-opacity='0.92' stroke='" << hex(r.stroke)
      << "' stroke-width='" << num(r.strokeWidth) << "' rx='3'/>\n";
  for (const LaidLine& l : L.overLines) line(o, l);
  for (const LaidMarker& m : L.overMarkers) marker(o, m);
  for (const LaidText& t : L.texts) {
    // baselines: the layout's text box puts them 0.76 em below a top anchor, 0.36 em below a middle one
    double y = t.anchor.y;
    if (t.v == VAlign::Top) y += 0.76 * t.size;
    if (t.v == VAlign::Middle) y += 0.36 * t.size;
    const char* anchor = t.h == HAlign::Start ? "start" : t.h == HAlign::Middle ? "middle" : "end";
    o << "<text x='" << num(t.anchor.x) << "' y='" << num(y) << "' font-size='" << num(t.size * kSvgEmPerSize) << "' text-anchor='"
      << anchor << "' fill='" << hex(t.colour) << "'";
    if (t.bold) o << " font-weight='bold'";
    if (t.halo) o << " stroke='white' stroke-width='3' stroke-linejoin='round' paint-order='stroke'";
    o << ">" << escape(t.text) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}
}  // namespace

std::string toSvg(const Figure& fig) { return svgOf(layoutFigure(fig)); }
std::string toSvg(const FigureGrid& grid) { return svgOf(layoutFigure(grid)); }

void writeSvg(const Figure& fig, const std::string& path) {
  const std::string s = toSvg(fig);
  writeFileAtomic(path, [&](std::ostream& o) { o << s; });
}
void writeSvg(const FigureGrid& grid, const std::string& path) {
  const std::string s = toSvg(grid);
  writeFileAtomic(path, [&](std::ostream& o) { o << s; });
}

}  // namespace carom::plot
