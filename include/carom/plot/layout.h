// A figure laid out in pixels: the drawing both writers (SVG here, PNG in render/figure_png.h)
// turn into their own primitives, so they show the same ticks, clipping and label places.
//
// Pixels are counted from the top-left corner, y down. Series are clipped to the panel. Labels
// of reference lines are put where they cover the fewest data points and no other label;
// labels of vertical lines (events) are stacked in rows at the top of the panel so that each
// one is readable. With LegendPlace::Auto the legend takes the inside corner that covers the
// fewest data points, or goes above the panel when every corner covers some.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "carom/plot/figure.h"
#include "carom/plot/ticks.h"

namespace carom::plot {

struct Px {
  double x = 0.0, y = 0.0;  // px from the top-left, y down
};

struct LaidLine {
  std::vector<Px> points;
  Colour colour = 0;
  double width = 1.0;        // px
  std::vector<double> dash;  // px drawn, skipped, ... (empty: solid)
};

struct LaidMarker {
  Px centre;
  Colour colour = 0;
  double size = 6.0;  // diameter, px
};

struct LaidRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // px
  Colour fill = 0xffffff;
  Colour stroke = 0xbbbbbb;
  double strokeWidth = 1.0;  // px (0: none)
};

enum class HAlign { Start, Middle, End };
enum class VAlign { Top, Middle, Baseline };

// Text sizes are the renderer's: the font's height from descent to ascent, in px. For DejaVu
// Sans that is 1.164 em, so the SVG asks for font-size = size * kSvgEmPerSize and both look alike.
constexpr double kSvgEmPerSize = 1.0 / 1.164;

struct LaidText {
  std::string text;
  Px anchor;
  double size = 13.0;  // px from descent to ascent (the renderer's text size)
  Colour colour = 0x1a1a1a;
  HAlign h = HAlign::Start;
  VAlign v = VAlign::Baseline;
  bool bold = false;
  bool halo = false;  // a white outline, for text over data
};

// Drawing order: background, dataLines, dataMarkers, boxes, overLines, overMarkers, texts.
struct FigureLayout {
  int width = 0, height = 0;  // px
  Colour background = 0xffffff;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the last panel's data area, px
  std::vector<LaidLine> dataLines;        // grid, reference lines, series (clipped to the panel)
  std::vector<LaidMarker> dataMarkers;
  std::vector<LaidRect> boxes;      // legend background
  std::vector<LaidLine> overLines;  // frame, ticks, legend swatches
  std::vector<LaidMarker> overMarkers;
  std::vector<LaidText> texts;
  int dropped = 0;           // data points not drawn: <= 0 on a log axis
  AxisTicks xTicks, yTicks;  // the last panel's ticks
};

// Width of `text` at text size `size` px (see LaidText), px.
using TextMeasure = std::function<double(const std::string& text, double size, bool bold)>;

// An estimate for DejaVu Sans (what the SVG asks for and the renderer uses), px; within about
// 10 % of the renderer's own measure.
double estimateTextWidth(const std::string& text, double size, bool bold);

FigureLayout layoutFigure(const Figure& fig, const TextMeasure& measure = estimateTextWidth);
FigureLayout layoutFigure(const FigureGrid& grid, const TextMeasure& measure = estimateTextWidth);

}  // namespace carom::plot
