// SVG of a figure: a well-formed document holding every series, label and reference line, the
// series clipped to the panel, and the layout keeping labels off each other and off the data.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <regex>

#include "carom/plot/figure.h"
#include "carom/plot/layout.h"

using namespace carom::plot;

namespace {
Figure sample() {
  Figure f;
  f.title = "error against time";
  f.x.label = "time (s)";
  f.y.label = "error (mm)";
  f.y.scale = AxisScale::Log;
  Series a;
  a.label = "white & red";
  for (int i = 0; i <= 50; ++i) a.x.push_back(0.1 * i), a.y.push_back(0.5 * std::exp(0.08 * i));
  Series b;
  b.label = "yellow";
  b.style = SeriesStyle::Points;
  b.x = {0.5, 4.5};
  b.y = {0.8, 30.0};
  b.yErr = {0.2, 5.0};
  f.series = {a, b};
  f.refs.push_back({RefDirection::Horizontal, 0.6, "noise floor 0.60 mm", 0x1a7a1f, true, 1.5});
  f.refs.push_back({RefDirection::Vertical, 1.2, "1st cushion of white (top)", 0x888888, true, 1.0});
  f.refs.push_back({RefDirection::Vertical, 1.3, "white hits red", 0x888888, true, 1.0});
  return f;
}

// every element opened is closed, in order (the SVG carries no comments or CDATA)
bool wellFormed(const std::string& s) {
  std::vector<std::string> open;
  const std::regex tag("<(/?)([a-zA-Z]+)[^>]*?(/?)>");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    if (m.str(0).rfind("<?", 0) == 0) continue;
    if (m[1] == "/") {
      if (open.empty() || open.back() != m.str(2)) return false;
      open.pop_back();
    } else if (m[3] != "/") {
      open.push_back(m.str(2));
    }
  }
  return open.empty();
}

struct Box {
  double x0, y0, x1, y1;
};
Box boxOf(const LaidText& t) {
  const double w = estimateTextWidth(t.text, t.size, t.bold);
  const double x0 = t.h == HAlign::Start ? t.anchor.x : t.h == HAlign::Middle ? t.anchor.x - 0.5 * w : t.anchor.x - w;
  double base = t.anchor.y + (t.v == VAlign::Top ? 0.76 * t.size : t.v == VAlign::Middle ? 0.36 * t.size : 0.0);
  return {x0, base - 0.8 * t.size, x0 + w, base + 0.25 * t.size};
}
bool overlap(const Box& a, const Box& b) { return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1; }
}  // namespace

TEST_CASE("SVG of a figure is well formed and holds its series and labels", "[plot]") {
  const Figure f = sample();
  const std::string svg = toSvg(f);
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(svg.find("<svg xmlns='http://www.w3.org/2000/svg' width='800' height='500'") != std::string::npos);
  CHECK(wellFormed(svg));
  // text escaped, every label present
  CHECK(svg.find("white &amp; red") != std::string::npos);
  CHECK(svg.find("white & red") == std::string::npos);
  for (const char* s : {"yellow", "time (s)", "error (mm)", "noise floor 0.60 mm", "1st cushion of white (top)",
                        "white hits red", "error against time"})
    CHECK(svg.find(s) != std::string::npos);
  // the line series is a polyline in its palette colour, the points series circles
  CHECK(svg.find("stroke='#0072b2'") != std::string::npos);
  CHECK(std::count(svg.begin(), svg.end(), 'c') > 0);
  size_t circles = 0;
  for (size_t p = svg.find("<circle"); p != std::string::npos; p = svg.find("<circle", p + 1)) ++circles;
  CHECK(circles >= 2);  // two samples (and the legend's sample marker)
}

TEST_CASE("layout clips series to the panel and keeps labels apart", "[plot]") {
  Figure f = sample();
  f.y.min = 1.0;  // cuts the start of the line and the first error bar
  f.y.max = 20.0;
  const FigureLayout L = layoutFigure(f);
  CHECK(L.yTicks.lo == 1.0);
  CHECK(L.yTicks.hi == 20.0);
  for (const LaidLine& l : L.dataLines)
    for (const Px& p : l.points) {
      CHECK(p.x >= L.x0 - 1e-9);
      CHECK(p.x <= L.x1 + 1e-9);
      CHECK(p.y >= L.y0 - 1e-9);
      CHECK(p.y <= L.y1 + 1e-9);
    }
  for (const LaidMarker& m : L.dataMarkers) CHECK((m.centre.y >= L.y0 && m.centre.y <= L.y1));
  // the two event labels are close in time: they must not overlap; no label overlaps another
  const FigureLayout L2 = layoutFigure(sample());
  std::vector<Box> boxes;
  for (const LaidText& t : L2.texts)
    if (t.text.find("cushion") != std::string::npos || t.text.find("hits") != std::string::npos ||
        t.text.find("noise") != std::string::npos)
      boxes.push_back(boxOf(t));
  REQUIRE(boxes.size() == 3);
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j) CHECK_FALSE(overlap(boxes[i], boxes[j]));
  // event labels sit above the data area
  for (const LaidText& t : L2.texts)
    if (t.text.find("hits") != std::string::npos) CHECK(boxOf(t).y1 <= L2.y0);
}

TEST_CASE("a horizontal reference label avoids the data", "[plot]") {
  // a rising line crossing the floor near the left: the label goes where the line is not
  Figure f;
  Series s;
  s.x = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  s.y = {1, 1, 1, 1, 1, 1, 3, 6, 9, 12, 15};
  f.series = {s};
  f.refs.push_back({RefDirection::Horizontal, 1.5, "noise floor", 0x1a7a1f, true, 1.5});
  const FigureLayout L = layoutFigure(f);
  const auto it =
      std::find_if(L.texts.begin(), L.texts.end(), [](const LaidText& t) { return t.text == "noise floor"; });
  REQUIRE(it != L.texts.end());
  const Box b = boxOf(*it);
  // no data point of the line inside the label
  const double yFloor = L.y1 + (1.5 - L.yTicks.lo) / (L.yTicks.hi - L.yTicks.lo) * (L.y0 - L.y1);
  CHECK(std::abs(0.5 * (b.y0 + b.y1) - yFloor) < 20);
  for (const LaidLine& l : L.dataLines)
    if (l.colour == paletteColour(0))
      for (size_t i = 1; i < l.points.size(); ++i)
        for (double u = 0; u <= 1.0; u += 0.05) {
          const double x = l.points[i - 1].x + u * (l.points[i].x - l.points[i - 1].x);
          const double y = l.points[i - 1].y + u * (l.points[i].y - l.points[i - 1].y);
          CHECK_FALSE((x > b.x0 && x < b.x1 && y > b.y0 && y < b.y1));
        }
}

TEST_CASE("a figure with a single point or nothing still lays out", "[plot]") {
  Figure f;
  Series s;
  s.x = {2.0};
  s.y = {3.0};
  f.series = {s};
  const FigureLayout L = layoutFigure(f);
  CHECK(L.xTicks.lo < 2.0);
  CHECK(L.xTicks.hi > 2.0);
  CHECK(L.dataMarkers.size() == 1);  // a lone point of a line series is marked
  Figure empty;
  const std::string svg = toSvg(empty);
  CHECK(wellFormed(svg));
  // values <= 0 on a log axis are counted, not drawn
  Figure lg;
  lg.y.scale = AxisScale::Log;
  Series t;
  t.x = {0, 1, 2, 3};
  t.y = {-1, 0, 2, 4};
  lg.series = {t};
  CHECK(layoutFigure(lg).dropped == 2);
}

TEST_CASE("a grid of panels puts each panel in its cell", "[plot]") {
  FigureGrid g;
  g.title = "sweep";
  g.columns = 2;
  for (int k = 0; k < 4; ++k) {
    Figure f = sample();
    f.width = 300;
    f.height = 200;
    g.panels.push_back(f);
  }
  const FigureLayout L = layoutFigure(g);
  CHECK(L.width == 600);
  CHECK(L.height > 400);
  CHECK(L.x0 > 300);  // the last panel is in the second column
  CHECK(L.y0 > 200);  // ... and the second row
  CHECK(wellFormed(toSvg(g)));
}

TEST_CASE("many close events are all labelled, apart, and leave room for the data", "[plot]") {
  Figure f = sample();
  f.refs.clear();
  for (int k = 0; k < 12; ++k)
    f.refs.push_back({RefDirection::Vertical, 0.5 + 0.05 * k, std::to_string(k + 1) + "th cushion of white (top)",
                      0x888888, true, 1.0});
  const FigureLayout L = layoutFigure(f);
  std::vector<Box> boxes;
  for (const LaidText& t : L.texts)
    if (t.text.find("cushion") != std::string::npos) boxes.push_back(boxOf(t));
  REQUIRE(boxes.size() == 12);
  int apart = 0;
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j) apart += !overlap(boxes[i], boxes[j]);
  // the strip holds at most a third of the height: labels may share rows only when it is full
  CHECK(L.y1 - L.y0 > f.height / 3.0);
  CHECK(apart >= 66 - 12);
  // with fewer events than rows, none overlaps
  f.refs.resize(5);
  const FigureLayout L5 = layoutFigure(f);
  boxes.clear();
  for (const LaidText& t : L5.texts)
    if (t.text.find("cushion") != std::string::npos) boxes.push_back(boxOf(t));
  REQUIRE(boxes.size() == 5);
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j) CHECK_FALSE(overlap(boxes[i], boxes[j]));
}
