// A figure for a paper: one panel of x-y data with axes, series, reference lines and a legend,
// described once and written by one plotting layer, as SVG (toSvg, here) or as PNG through the
// renderer (render/figure_png.h). Nothing here knows about GL or files.
//
// Coordinates of series and reference lines are in the units the axis labels state. Ticks are
// computed by plot/ticks.h (1-2-5 steps on a linear axis, decades with minor ticks on a log
// axis); both writers draw the same layout (plot/layout.h), so SVG and PNG agree.
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace carom::plot {

// sRGB colour as 0xRRGGBB.
using Colour = uint32_t;

enum class AxisScale { Linear, Log };

// A tick placed by hand (categories such as the rungs of a ladder), in axis units.
struct Tick {
  double value = 0.0;
  std::string label;
};

struct Axis {
  std::string label;                    // quantity and unit, e.g. "error (mm)"
  AxisScale scale = AxisScale::Linear;  // Log: values <= 0 are dropped and counted
  double min = std::nan("");            // fixed lower end, axis units (NaN: from the data)
  double max = std::nan("");            // fixed upper end, axis units (NaN: from the data)
  std::vector<Tick> ticks;              // empty: nice ticks; else exactly these, no others
};

enum class SeriesStyle {
  Line,        // solid line through the points in order (a NaN breaks it)
  Dashed,      // dashed line through the points
  Points,      // a marker at each point, nothing joined (sparse samples)
  LinePoints,  // solid line and a marker at each point
};

struct Series {
  std::string label;      // legend text; empty: not in the legend
  std::vector<double> x;  // axis units (n)
  std::vector<double> y;  // axis units (n)
  SeriesStyle style = SeriesStyle::Line;
  std::optional<Colour> colour;  // none: the next colour of the palette
  std::vector<double> yErr;      // empty, or (n): half-length of a vertical error bar, y units
  double width = 1.8;            // line width, px
  double markerSize = 6.0;       // marker diameter, px
  std::vector<double> dash;      // Dashed: lengths drawn, skipped, ... px (empty: 7, 4)
};

enum class RefDirection { Horizontal, Vertical };

// A reference line across the whole panel: a noise floor (Horizontal, at y = value) or an event
// time (Vertical, at x = value), with its label written beside it.
struct RefLine {
  RefDirection direction = RefDirection::Horizontal;
  double value = 0.0;  // y (Horizontal) or x (Vertical), axis units
  std::string label;   // empty: no label
  Colour colour = 0x666666;
  bool dashed = true;
  double width = 1.2;  // px
};

// Auto: the inside corner covering the fewest data points, above the panel when all cover some.
enum class LegendPlace { Auto, TopRight, TopLeft, BottomRight, BottomLeft, Above, None };

struct Figure {
  std::string title;  // above the panel (empty: none)
  Axis x, y;
  std::vector<Series> series;  // drawn in order, later on top
  std::vector<RefLine> refs;   // drawn beneath the series
  LegendPlace legend = LegendPlace::Auto;
  int width = 800;         // px (the SVG's user units and the PNG's pixels)
  int height = 500;        // px
  double fontSize = 13.0;  // tick labels, px; titles and labels scale from it
};

// Several panels side by side and row by row (a sweep per speed, say), sharing one title.
// Each panel keeps its own axes and legend; the size is `columns` x rows panels of their size.
struct FigureGrid {
  std::string title;
  int columns = 1;
  std::vector<Figure> panels;
};

// The colours given to series without one, in order (colour-blind safe: Okabe-Ito first).
Colour paletteColour(size_t index);

// A standalone SVG document of the figure (or grid).
std::string toSvg(const Figure& fig);
std::string toSvg(const FigureGrid& grid);

// Writes toSvg(...) to `path` under a temporary name, then renames it.
void writeSvg(const Figure& fig, const std::string& path);
void writeSvg(const FigureGrid& grid, const std::string& path);

}  // namespace carom::plot
