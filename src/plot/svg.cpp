// SVG of a laid-out figure: one element per primitive, in the layout's drawing order.
#include <cstdio>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/core/format.h"
#include "carom/plot/figure.h"
#include "carom/plot/layout.h"

namespace carom::plot {
namespace {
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
  o << "<polyline fill='none' stroke='" << hex(l.colour) << "' stroke-width='" << fmtTrimmed(l.width, 2)
    << "' stroke-linejoin='round' stroke-linecap='round'";
  if (!l.dash.empty()) {
    o << " stroke-dasharray='";
    for (size_t i = 0; i < l.dash.size(); ++i) o << (i ? "," : "") << fmtTrimmed(l.dash[i], 2);
    o << "'";
  }
  o << " points='";
  for (size_t i = 0; i < l.points.size(); ++i)
    o << (i ? " " : "") << fmtTrimmed(l.points[i].x, 2) << ',' << fmtTrimmed(l.points[i].y, 2);
  o << "'/>\n";
}

void marker(std::ostream& o, const LaidMarker& m) {
  o << "<circle cx='" << fmtTrimmed(m.centre.x, 2) << "' cy='" << fmtTrimmed(m.centre.y, 2) << "' r='"
    << fmtTrimmed(0.5 * m.size, 2) << "' fill='" << hex(m.colour) << "' stroke='white' stroke-width='0.8'/>\n";
}

std::string svgOf(const FigureLayout& L) {
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << L.width << "' height='" << L.height << "' viewBox='0 0 "
    << L.width << ' ' << L.height << "' font-family='DejaVu Sans, Verdana, sans-serif'>\n";
  o << "<rect width='100%' height='100%' fill='" << hex(L.background) << "'/>\n";
  for (const LaidLine& l : L.dataLines) line(o, l);
  for (const LaidMarker& m : L.dataMarkers) marker(o, m);
  for (const LaidRect& r : L.boxes)
    o << "<rect x='" << fmtTrimmed(r.x0, 2) << "' y='" << fmtTrimmed(r.y0, 2) << "' width='"
      << fmtTrimmed(r.x1 - r.x0, 2) << "' height='" << fmtTrimmed(r.y1 - r.y0, 2) << "' fill='" << hex(r.fill)
      << "' fill-opacity='0.92' stroke='" << hex(r.stroke) << "' stroke-width='" << fmtTrimmed(r.strokeWidth, 2)
      << "' rx='3'/>\n";
  for (const LaidLine& l : L.overLines) line(o, l);
  for (const LaidMarker& m : L.overMarkers) marker(o, m);
  for (const LaidText& t : L.texts) {
    // baselines: the layout's text box puts them 0.76 em below a top anchor, 0.36 em below a middle one
    double y = t.anchor.y;
    if (t.v == VAlign::Top) y += 0.76 * t.size;
    if (t.v == VAlign::Middle) y += 0.36 * t.size;
    const char* anchor = t.h == HAlign::Start ? "start" : t.h == HAlign::Middle ? "middle" : "end";
    o << "<text x='" << fmtTrimmed(t.anchor.x, 2) << "' y='" << fmtTrimmed(y, 2) << "' font-size='"
      << fmtTrimmed(t.size * kSvgEmPerSize, 2) << "' text-anchor='" << anchor << "' fill='" << hex(t.colour) << "'";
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
