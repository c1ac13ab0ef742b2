// Laying a figure out in pixels: margins from the tick labels, the two axis mappings, clipped
// series, then the labels that must not hide the data.
//
// Order of the work: x ticks and the left / right margins; the labels of vertical reference
// lines (event times) stacked in rows in a strip above the data area, so they never hide data;
// the top margin (title, legend above, y-axis label, that strip) and the y mapping; grid,
// reference lines and series; legend; last the labels of horizontal reference lines, each where
// it covers the fewest data points, never on another label or the legend. Data points are
// counted on the drawn lines (every few pixels along each segment) and at each marker.
#include "carom/plot/layout.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace carom::plot {
namespace {
// proportions of a panel, in px or as multiples of the tick text size
struct LayoutTuning {
  double tick = 5.0;         // major tick length, px (minor: 3): visible at print size, short
                             // enough not to read as data
  double pad = 8.0;          // tick label to tick, px: the labels do not touch the frame
  double edge = 10.0;        // outer margin, px: nothing is cut when the figure is cropped
  double titleScale = 1.25;  // title size / tick size: a title reads as a heading
  double labelScale = 1.08;  // axis label size / tick size: a touch above the numbers
  double refScale = 0.92;    // reference-line label size / tick size: many event labels fit
                             // and stay secondary to the data
  double rowScale = 1.45;    // text row height / text size: rows of labels do not touch
  double swatch = 26.0;      // legend sample line, px: long enough to show a dash pattern
  double sampleStep = 3.0;   // spacing of the points counted along a line, px: below a text
                             // height, so a line crossing a label is always seen
  double minorTick = 3.0;    // minor tick length, px
  double yTickGap = 4.0;     // y tick label to its tick, px
  double xTickGap = 3.0;     // x tick label below its tick, px
  double minRight = 16.0;    // right margin at least, px: the last x label's half fits
  double minArea = 40.0;     // data area at least this wide and high, px, however crowded
  // a data point counts as covered within this of a box, px (a line's own width, and some air);
  // labels and the legend keep this far apart, px
  double coverMargin = 4.0, labelGap = 2.0;
  // event labels (vertical reference lines): this far right (or left) of their line, px; kept
  // this far inside the figure's right edge, px; the strip takes at most 1 / stripParts of the
  // figure's height; labels in one row keep rowGap apart and a leader leaderGap from a label, px;
  // the baseline sits stripLift text sizes above its row line; the strip stands stripGap above
  // the data area, px, and a leader ends leaderLift text sizes below its label's baseline
  double refOffset = 3.0, refEdge = 4.0, stripParts = 3.0, rowGap = 6.0, leaderGap = 2.0;
  double stripLift = 0.3, stripGap = 4.0, leaderLift = 0.2;
  // legend: swatch to text and entry to entry in a row, px; the rows above the panel stand this
  // far above the next item, px; a boxed legend pads its entries by legendPadX / legendPadY and
  // stands legendInset inside the data area, px
  double swatchGap = 6.0, entryGap = 18.0, legendGap = 4.0;
  double legendPadX = 8.0, legendPadY = 4.0, legendInset = 8.0;
  Colour legendFill = 0xffffff, legendEdge = 0xbbbbbb;
  // a corner that covers a label is never taken (this many data points' worth)
  int cornerPenalty = 1000000;
  // horizontal reference-line labels: this far from the line and the area's ends, px; the score
  // of a place: pointCost per covered point plus orderCost per place tried before it (ties go to
  // the right end, then the left), plus hidePenalty on a label or the legend, outsidePenalty
  // outside the data area
  double hOffset = 3.0, hInset = 6.0, pointCost = 10.0, orderCost = 0.01, hidePenalty = 1e6, outsidePenalty = 1e5;
  // dash patterns, px: series dashed by default, reference lines
  std::array<double, 2> seriesDash = {7.0, 4.0}, refDash = {6.0, 4.0};
  // a point with no joined neighbour gets a marker of loneScale line widths, at least loneMin px
  double loneMin = 4.0, loneScale = 2.5;
  // error bars: line width and half the cap's width, px
  double errorWidth = 1.2, capHalf = 3.0;
  // the y-axis label starts this far right of the outer margin, px
  double yLabelNudge = 2.0;
  // frame and ink near black, grid light, so grid lines never compete with data lines
  Colour frame = 0x444444, grid = 0xe4e4e4, minorGrid = 0xf2f2f2, ink = 0x1a1a1a;
};
constexpr LayoutTuning kTune{};

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o, double gap = 0.0) const {
    return x0 < o.x1 + gap && o.x0 < x1 + gap && y0 < o.y1 + gap && o.y0 < y1 + gap;
  }
  bool contains(const Px& p) const { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
};

// where a text lands, from its anchor and alignment: the baseline 0.76 em below a top anchor,
// 0.36 em below a middle one (as the renderer puts it); ascent 0.8 em, descent 0.25 em
Box textBox(const LaidText& t, const TextMeasure& measure) {
  const double w = measure(t.text, t.size, t.bold);
  const double x0 = t.h == HAlign::Start ? t.anchor.x : t.h == HAlign::Middle ? t.anchor.x - 0.5 * w : t.anchor.x - w;
  double base = t.anchor.y;
  if (t.v == VAlign::Top) base += 0.76 * t.size;
  if (t.v == VAlign::Middle) base += 0.36 * t.size;
  return {x0, base - 0.8 * t.size, x0 + w, base + 0.25 * t.size};
}

// axis units -> px along one axis
struct Mapping {
  double lo = 0, hi = 1;  // axis units
  double p0 = 0, p1 = 1;  // px of lo and hi
  bool log = false;
  double f(double v) const { return log ? std::log10(v) : v; }
  bool valid(double v) const { return std::isfinite(v) && (!log || v > 0); }
  double operator()(double v) const { return p0 + (f(v) - f(lo)) / (f(hi) - f(lo)) * (p1 - p0); }
};

// Liang-Barsky: clips a-b to the box; false when nothing is left
bool clipSegment(Px& a, Px& b, const Box& r) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - r.x0, r.x1 - a.x, a.y - r.y0, r.y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const Px a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

std::vector<double> dashOf(const Series& s) {
  if (s.style != SeriesStyle::Dashed) return {};
  return s.dash.empty() ? std::vector<double>(kTune.seriesDash.begin(), kTune.seriesDash.end()) : s.dash;
}

// a vertical reference line's label in the strip above the data area
struct VLabel {
  const RefLine* ref;
  LaidText t;
  Box box;
  int row;  // 0: nearest the data
  double x;  // the line, px
};

// One panel laid out, step by step (run() lists the steps); each step reads what the earlier
// ones decided (ticks, mappings, margins) from the members below.
struct Panel {
  Panel(const Figure& f, const TextMeasure& m, double x, double y, FigureLayout& o)
      : fig(f), measure(m), ox(x), oy(y), out(o) {}
  const Figure& fig;
  const TextMeasure& measure;
  double ox, oy;  // top-left corner of the panel in the figure, px
  FigureLayout& out;
  std::vector<Box> placed;  // labels and the legend, which nothing may cover
  std::vector<Px> points;   // data points, px, which labels should not cover

  // what the steps decide
  AxisTicks xt, yt;
  Mapping mx, my;
  Box area{};                // the data area, px
  double yLabelW = 0.0;      // widest y tick label, px
  double refFs = 0.0, refRow = 0.0, titleFs = 0.0, labelFs = 0.0;  // text sizes and a ref-label row, px
  std::vector<VLabel> vlabels;
  int stripRows = 0;  // rows of event labels above the data area
  LegendPlace place = LegendPlace::None;
  std::vector<size_t> entries;                  // legend entries
  std::vector<std::vector<size_t>> aboveRows;  // ... in rows above the panel
  double legendTop = 0.0;                       // px
  double top = 0.0;  // top of the data area, px

  double fs() const { return fig.fontSize; }

  void text(LaidText t, bool obstacle = false) {
    if (obstacle) placed.push_back(textBox(t, measure));
    out.texts.push_back(std::move(t));
  }
  // data points inside the box or within coverMargin of it
  int covered(const Box& b) const {
    const double m = kTune.coverMargin;
    const Box g{b.x0 - m, b.y0 - m, b.x1 + m, b.y1 + m};
    int n = 0;
    for (const Px& p : points) n += g.contains(p);
    return n;
  }
  bool onPlaced(const Box& b) const {
    for (const Box& o : placed)
      if (b.overlaps(o, kTune.labelGap)) return true;
    return false;
  }

  // legend entries: series with a label
  std::vector<size_t> legendEntries() const {
    std::vector<size_t> e;
    for (size_t i = 0; i < fig.series.size(); ++i)
      if (!fig.series[i].label.empty()) e.push_back(i);
    return e;
  }
  double entryWidth(size_t i) const { return kTune.swatch + kTune.swatchGap + measure(fig.series[i].label, fs(), false); }
  double rowH(double size) const { return kTune.rowScale * size; }

  // rows of a legend flowing across `width` px: the entries of each row
  std::vector<std::vector<size_t>> flowRows(double width) const {
    std::vector<std::vector<size_t>> rows;
    double x = 0.0;
    for (size_t i : legendEntries()) {
      const double w = entryWidth(i) + kTune.entryGap;
      if (rows.empty() || (x + w > width && !rows.back().empty())) rows.emplace_back(), x = 0.0;
      rows.back().push_back(i);
      x += w;
    }
    return rows;
  }

  void run(LegendPlace legendPlace, const std::vector<Colour>& colours);
  void ticksAndSideMargins();
  void stackEventLabels();
  void topMargin();
  void yMapping();
  void gridAndReferenceLines();
  void drawSeries(const Series& s, Colour c);
  void frameAndTicks();
  void drawEventLabels();
  bool drawLegend(const std::vector<Colour>& colours);
  void placeHorizontalLabels();
  void drawLegendEntry(size_t i, double x, double y, Colour c);
};

void Panel::drawLegendEntry(size_t i, double x, double y, Colour c) {
  const Series& s = fig.series[i];
  if (s.style != SeriesStyle::Points)
    out.overLines.push_back({{{x, y}, {x + kTune.swatch, y}}, c, std::max(s.width, 2.0), dashOf(s)});
  if (s.style == SeriesStyle::Points || s.style == SeriesStyle::LinePoints)
    out.overMarkers.push_back({{x + 0.5 * kTune.swatch, y}, c, s.markerSize});
  text({s.label, {x + kTune.swatch + kTune.swatchGap, y}, fs(), kTune.ink, HAlign::Start, VAlign::Middle});
}

// Ranges, ticks and the left and right margins: the values that set the ranges are the series
// (with their error bars) and the reference lines; the margins make room for the y tick labels
// and half the last x tick label.
void Panel::ticksAndSideMargins() {
  const Figure& f = fig;
  const double W = f.width;
  const bool xlog = f.x.scale == AxisScale::Log, ylog = f.y.scale == AxisScale::Log;
  std::vector<double> xs, ys;
  for (const Series& s : f.series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if ((xlog && s.x[i] <= 0) || (ylog && s.y[i] <= 0)) {
        ++out.dropped;
        continue;
      }
      xs.push_back(s.x[i]);
      ys.push_back(s.y[i]);
      if (i < s.yErr.size() && std::isfinite(s.yErr[i])) {
        ys.push_back(s.y[i] + std::abs(s.yErr[i]));
        if (!ylog || s.y[i] - std::abs(s.yErr[i]) > 0) ys.push_back(s.y[i] - std::abs(s.yErr[i]));
      }
    }
  }
  for (const RefLine& r : f.refs) (r.direction == RefDirection::Horizontal ? ys : xs).push_back(r.value);
  xt = axisTicks(f.x, xs), yt = axisTicks(f.y, ys);
  out.xTicks = xt, out.yTicks = yt;

  for (const std::string& l : yt.labels) yLabelW = std::max(yLabelW, measure(l, fs(), false));
  const double lastX = xt.labels.empty() ? 0.0 : measure(xt.labels.back(), fs(), false);
  mx = Mapping{xt.lo, xt.hi, ox + kTune.edge + yLabelW + kTune.pad + kTune.tick, 0, xlog};
  mx.p1 = ox + W - std::max(kTune.minRight, 0.5 * lastX + kTune.edge);
  if (mx.p1 < mx.p0 + kTune.minArea) mx.p1 = mx.p0 + kTune.minArea;
}

// Event labels: rows in a strip above the data area, row 0 nearest to it. A label never
// overlaps another in its row, its leader never crosses a label nearer the data, and no
// leader from further up crosses it. Placing from the right, with labels to the right of
// their lines, a free row always exists; a label that would leave the figure goes to the
// left of its line. The strip takes at most a third of the figure's height.
void Panel::stackEventLabels() {
  const Figure& f = fig;
  const double W = f.width, H = f.height;
  refFs = kTune.refScale * fs(), refRow = rowH(refFs);
  const int maxRows = std::max(1, int(H / kTune.stripParts / refRow));
  std::vector<const RefLine*> vr;
  for (const RefLine& r : f.refs)
    if (r.direction == RefDirection::Vertical && !r.label.empty() && mx.valid(r.value) && r.value >= xt.lo &&
        r.value <= xt.hi)
      vr.push_back(&r);
  std::stable_sort(vr.begin(), vr.end(), [](const RefLine* a, const RefLine* b) { return a->value > b->value; });
  for (const RefLine* r : vr) {
    const double x = mx(r->value);
    LaidText t{r->label, {x + kTune.refOffset, 0.0}, refFs, r->colour, HAlign::Start, VAlign::Baseline, false, false};
    const double w = measure(t.text, refFs, false);
    if (x + kTune.refOffset + w > ox + W - kTune.refEdge) t.h = HAlign::End, t.anchor.x = x - kTune.refOffset;
    // conflicts of the label in `row`: overlapping labels and crossing leaders
    auto conflicts = [&](int row) {
      LaidText u = t;
      u.anchor.y = -double(row) * refRow - kTune.stripLift * refFs;
      const Box b = textBox(u, measure);
      int n = 0;
      for (const VLabel& o : vlabels) {
        if (o.row == row && b.overlaps(o.box, kTune.rowGap)) ++n;
        if (o.row < row && x >= o.box.x0 - kTune.leaderGap && x <= o.box.x1 + kTune.leaderGap) ++n;
        if (o.row > row && o.x >= b.x0 - kTune.leaderGap && o.x <= b.x1 + kTune.leaderGap) ++n;
      }
      return std::make_pair(n, std::make_pair(u, b));
    };
    int bestRow = 0, bestN = -1;
    for (int row = 0; row < maxRows; ++row) {
      const int n = conflicts(row).first;
      if (bestN < 0 || n < bestN) bestN = n, bestRow = row;
      if (n == 0) break;
    }
    const auto [n, placed_] = conflicts(bestRow);
    vlabels.push_back({r, placed_.first, placed_.second, bestRow, x});
  }
  for (const VLabel& v : vlabels) stripRows = std::max(stripRows, v.row + 1);
}

// The top margin, top down: title, legend above, y-axis label, event strip, half a tick label.
void Panel::topMargin() {
  const Figure& f = fig;
  const double W = f.width;
  top = oy + kTune.edge;
  titleFs = kTune.titleScale * fs(), labelFs = kTune.labelScale * fs();
  if (!f.title.empty()) {
    text({f.title, {ox + 0.5 * W, top}, titleFs, kTune.ink, HAlign::Middle, VAlign::Top, true});
    top += rowH(titleFs);
  }
  entries = legendEntries();
  if (entries.empty()) place = LegendPlace::None;
  if (place == LegendPlace::Above) {
    aboveRows = flowRows(mx.p1 - mx.p0);
    top += double(aboveRows.size()) * rowH(fs()) + kTune.legendGap;
  }
  legendTop = top - double(aboveRows.size()) * rowH(fs()) - (aboveRows.empty() ? 0.0 : kTune.legendGap);
  if (!f.y.label.empty()) {
    text({f.y.label,
          {mx.p0 - kTune.tick - yLabelW - kTune.pad + kTune.yLabelNudge, top + 0.8 * labelFs},
          labelFs,
          kTune.ink,
          HAlign::Start,
          VAlign::Baseline});
    top += rowH(labelFs);
  }
  top += double(stripRows) * refRow + (stripRows ? kTune.stripGap : 0.0);
  top += 0.5 * fs();  // room for the top tick label's upper half
}

// The bottom margin (x tick labels and the x-axis label), the y mapping and the data area.
void Panel::yMapping() {
  const Figure& f = fig;
  const double H = f.height;
  const double bottomY = oy + H - kTune.edge - (f.x.label.empty() ? 0.0 : rowH(labelFs)) - rowH(fs()) - kTune.tick;
  my = Mapping{yt.lo, yt.hi, std::max(bottomY, top + kTune.minArea), top, f.y.scale == AxisScale::Log};
  area = Box{mx.p0, my.p1, mx.p1, my.p0};
  out.x0 = area.x0, out.y0 = area.y0, out.x1 = area.x1, out.y1 = area.y1;
}

// Grid (minor then major lines) and the reference lines, beneath the series.
void Panel::gridAndReferenceLines() {
  for (double v : yt.minor) out.dataLines.push_back({{{area.x0, my(v)}, {area.x1, my(v)}}, kTune.minorGrid, 1.0, {}});
  for (double v : xt.minor) out.dataLines.push_back({{{mx(v), area.y0}, {mx(v), area.y1}}, kTune.minorGrid, 1.0, {}});
  for (double v : yt.major) out.dataLines.push_back({{{area.x0, my(v)}, {area.x1, my(v)}}, kTune.grid, 1.0, {}});
  for (double v : xt.major) out.dataLines.push_back({{{mx(v), area.y0}, {mx(v), area.y1}}, kTune.grid, 1.0, {}});

  for (const RefLine& r : fig.refs) {
    const bool hz = r.direction == RefDirection::Horizontal;
    const Mapping& m = hz ? my : mx;
    if (!m.valid(r.value)) continue;
    const double p = m(r.value);
    if (p < std::min(m.p0, m.p1) - 0.5 || p > std::max(m.p0, m.p1) + 0.5) continue;
    const std::vector<double> dash =
        r.dashed ? std::vector<double>(kTune.refDash.begin(), kTune.refDash.end()) : std::vector<double>{};
    if (hz) out.dataLines.push_back({{{area.x0, p}, {area.x1, p}}, r.colour, r.width, dash});
    else out.dataLines.push_back({{{p, area.y0}, {p, area.y1}}, r.colour, r.width, dash});
  }
}

// One series: lines broken at gaps and clipped to the area, error bars, markers; the points the
// labels must not cover are collected on the way.
void Panel::drawSeries(const Series& s, Colour c) {
  const bool ylog = fig.y.scale == AxisScale::Log;
  const size_t n = std::min(s.x.size(), s.y.size());
  auto ok = [&](size_t i) { return mx.valid(s.x[i]) && my.valid(s.y[i]); };
  auto at = [&](size_t i) { return Px{mx(s.x[i]), my(s.y[i])}; };
  const bool joined = s.style != SeriesStyle::Points;
  const bool marked = s.style == SeriesStyle::Points || s.style == SeriesStyle::LinePoints;
  if (joined) {
    std::vector<Px> runPts;
    auto flush = [&] {
      if (runPts.size() >= 2) out.dataLines.push_back({runPts, c, s.width, dashOf(s)});
      runPts.clear();
    };
    for (size_t i = 0; i < n; ++i) {
      if (!ok(i)) {
        flush();
        continue;
      }
      // a point with no joined neighbour is marked, or a line style would hide it
      const bool prevOk = i > 0 && ok(i - 1), nextOk = i + 1 < n && ok(i + 1);
      if (!prevOk && !nextOk && !marked && area.contains(at(i)))
        out.dataMarkers.push_back({at(i), c, std::max(kTune.loneMin, kTune.loneScale * s.width)});
      if (!prevOk) continue;
      Px a = at(i - 1), b = at(i);
      const Px a0 = a, b0 = b;
      if (!clipSegment(a, b, area)) {
        flush();
        continue;
      }
      if (runPts.empty() || a.x != a0.x || a.y != a0.y) {
        flush();
        runPts.push_back(a);
      }
      runPts.push_back(b);
      // the data points along the segment, for placing labels
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      for (double d = 0.0; d < len; d += kTune.sampleStep)
        points.push_back({a.x + (b.x - a.x) * d / len, a.y + (b.y - a.y) * d / len});
      points.push_back(b);
      if (b.x != b0.x || b.y != b0.y) flush();
    }
    flush();
  }
  for (size_t i = 0; i < n && i < s.yErr.size(); ++i) {
    if (!ok(i) || !std::isfinite(s.yErr[i])) continue;
    const double e = std::abs(s.yErr[i]);
    const double yLo = ylog && s.y[i] - e <= 0 ? my.lo : s.y[i] - e;
    Px a{mx(s.x[i]), my(yLo)}, b{mx(s.x[i]), my(s.y[i] + e)};
    if (!clipSegment(a, b, area)) continue;
    out.dataLines.push_back({{a, b}, c, kTune.errorWidth, {}});
    for (const Px& q : {a, b})
      if ((q.y == my(yLo) || q.y == my(s.y[i] + e)) && q.y > area.y0 && q.y < area.y1)
        out.dataLines.push_back({{{q.x - kTune.capHalf, q.y}, {q.x + kTune.capHalf, q.y}}, c, kTune.errorWidth, {}});
  }
  if (marked)
    for (size_t i = 0; i < n; ++i)
      if (ok(i) && area.contains(at(i))) {
        out.dataMarkers.push_back({at(i), c, s.markerSize});
        points.push_back(at(i));
      }
}

// Frame, ticks with their labels, the x-axis label.
void Panel::frameAndTicks() {
  out.overLines.push_back(
      {{{area.x0, area.y0}, {area.x1, area.y0}, {area.x1, area.y1}, {area.x0, area.y1}, {area.x0, area.y0}},
       kTune.frame,
       1.0,
       {}});
  for (double v : yt.minor)
    out.overLines.push_back({{{area.x0 - kTune.minorTick, my(v)}, {area.x0, my(v)}}, kTune.frame, 1.0, {}});
  for (double v : xt.minor)
    out.overLines.push_back({{{mx(v), area.y1}, {mx(v), area.y1 + kTune.minorTick}}, kTune.frame, 1.0, {}});
  for (size_t k = 0; k < yt.major.size(); ++k) {
    const double y = my(yt.major[k]);
    out.overLines.push_back({{{area.x0 - kTune.tick, y}, {area.x0, y}}, kTune.frame, 1.0, {}});
    text({yt.labels[k], {area.x0 - kTune.tick - kTune.yTickGap, y}, fs(), kTune.ink, HAlign::End, VAlign::Middle});
  }
  for (size_t k = 0; k < xt.major.size(); ++k) {
    const double x = mx(xt.major[k]);
    out.overLines.push_back({{{x, area.y1}, {x, area.y1 + kTune.tick}}, kTune.frame, 1.0, {}});
    text({xt.labels[k], {x, area.y1 + kTune.tick + kTune.xTickGap}, fs(), kTune.ink, HAlign::Middle, VAlign::Top});
  }
  if (!fig.x.label.empty())
    text({fig.x.label,
          {0.5 * (area.x0 + area.x1), oy + fig.height - kTune.edge},
          labelFs,
          kTune.ink,
          HAlign::Middle,
          VAlign::Baseline});
}

// Event labels in their strip, each with a leader from the data area up to it.
void Panel::drawEventLabels() {
  for (VLabel& v : vlabels) {
    v.t.anchor.y += area.y0 - kTune.stripGap;
    const double x = mx(v.ref->value);
    out.overLines.push_back(
        {{{x, area.y0}, {x, area.y0 - kTune.stripGap - double(v.row) * refRow - kTune.leaderLift * refFs}},
         v.ref->colour,
         1.0,
         {}});
    text(v.t, true);
  }
}

// The legend: in rows above the panel, or boxed in a corner of the data area (Auto: the corner
// that hides the fewest data points and no label). When every corner hides data the panel is
// laid out again with the legend above; false then (`out` holds that layout, nothing is left to do).
bool Panel::drawLegend(const std::vector<Colour>& colours) {
  if (place == LegendPlace::Above) {
    double y = legendTop + 0.5 * rowH(fs());
    for (const auto& row : aboveRows) {
      double x = area.x0;
      for (size_t i : row) {
        drawLegendEntry(i, x, y, colours[i]);
        x += entryWidth(i) + kTune.entryGap;
      }
      y += rowH(fs());
    }
  } else if (place != LegendPlace::None) {
    double tw = 0.0;
    for (size_t i : entries) tw = std::max(tw, entryWidth(i));
    const double bw = tw + 2.0 * kTune.legendPadX, bh = double(entries.size()) * rowH(fs()) + 2.0 * kTune.legendPadY,
                 inset = kTune.legendInset;
    auto corner = [&](LegendPlace p) {
      const bool right = p == LegendPlace::TopRight || p == LegendPlace::BottomRight;
      const bool upper = p == LegendPlace::TopRight || p == LegendPlace::TopLeft;
      const double x0 = right ? area.x1 - inset - bw : area.x0 + inset;
      const double y0 = upper ? area.y0 + inset : area.y1 - inset - bh;
      return Box{x0, y0, x0 + bw, y0 + bh};
    };
    Box b = corner(place == LegendPlace::Auto ? LegendPlace::TopRight : place);
    if (place == LegendPlace::Auto) {
      int best = -1;
      for (LegendPlace p :
           {LegendPlace::TopRight, LegendPlace::TopLeft, LegendPlace::BottomRight, LegendPlace::BottomLeft}) {
        const Box c = corner(p);
        const int n = covered(c) + (onPlaced(c) ? kTune.cornerPenalty : 0);
        if (best < 0 || n < best) best = n, b = c;
      }
      if (best > 0 || b.x0 < area.x0) {
        // every corner hides data: start again with the legend above the panel
        FigureLayout again;
        Panel p(fig, measure, ox, oy, again);
        p.run(LegendPlace::Above, colours);
        out = std::move(again);
        return false;
      }
    }
    out.boxes.push_back({b.x0, b.y0, b.x1, b.y1, kTune.legendFill, kTune.legendEdge, 1.0});
    placed.push_back(b);
    double y = b.y0 + kTune.legendPadY + 0.5 * rowH(fs());
    for (size_t i : entries) {
      drawLegendEntry(i, b.x0 + kTune.legendPadX, y, colours[i]);
      y += rowH(fs());
    }
  }
  return true;
}

// Labels of horizontal reference lines: above or below the line, at its right end, left end or
// a quarter of the way; the place that covers the fewest data points and no label.
void Panel::placeHorizontalLabels() {
  for (const RefLine& r : fig.refs) {
    if (r.direction != RefDirection::Horizontal || r.label.empty() || !my.valid(r.value)) continue;
    const double y = my(r.value);
    if (y < area.y0 - 0.5 || y > area.y1 + 0.5) continue;
    LaidText best;
    double bestScore = INFINITY;
    const double xs_[] = {area.x1 - kTune.hInset, area.x0 + kTune.hInset, area.x0 + 0.75 * (area.x1 - area.x0),
                          area.x0 + 0.5 * (area.x1 - area.x0), area.x0 + 0.25 * (area.x1 - area.x0)};
    const HAlign hs[] = {HAlign::End, HAlign::Start, HAlign::Middle, HAlign::Middle, HAlign::Middle};
    int order = 0;
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < 5; ++k, ++order) {
        LaidText t{r.label, {xs_[k], side == 0 ? y - kTune.hOffset : y + kTune.hOffset}, refFs, r.colour,
                   hs[k],   side == 0 ? VAlign::Baseline : VAlign::Top, false, true};
        const Box b = textBox(t, measure);
        double score = kTune.pointCost * covered(b) + kTune.orderCost * order;
        if (onPlaced(b)) score += kTune.hidePenalty;
        if (b.y0 < area.y0 || b.y1 > area.y1 || b.x0 < area.x0 || b.x1 > area.x1) score += kTune.outsidePenalty;
        if (score < bestScore) bestScore = score, best = t;
      }
    text(best, true);
  }
}

// The steps in the order of the file's opening comment.
void Panel::run(LegendPlace legendPlace, const std::vector<Colour>& colours) {
  place = legendPlace;
  ticksAndSideMargins();
  stackEventLabels();
  topMargin();
  yMapping();
  gridAndReferenceLines();
  for (size_t si = 0; si < fig.series.size(); ++si) drawSeries(fig.series[si], colours[si]);
  frameAndTicks();
  drawEventLabels();
  if (!drawLegend(colours)) return;
  placeHorizontalLabels();
}
}  // namespace

double estimateTextWidth(const std::string& text, double size, bool bold) {
  // advance widths of DejaVu Sans in em, by character class
  double em = 0.0;
  for (unsigned char c : text) {
    if ((c & 0xc0) == 0x80) continue;  // UTF-8 continuation byte
    if (c >= 0x80) em += 0.62;
    else if (c == ' ') em += 0.318;
    else if (std::string_view("il.,:;!'|").find(char(c)) != std::string_view::npos) em += 0.28;
    else if (std::string_view("ftrjI()[]-").find(char(c)) != std::string_view::npos) em += 0.39;
    else if (c == 'm' || c == 'w') em += 0.93;
    else if (c == 'M' || c == 'W') em += 0.99;
    else if (c >= '0' && c <= '9') em += 0.636;
    else if (c >= 'A' && c <= 'Z') em += 0.72;
    else em += 0.61;
  }
  return em * size * kSvgEmPerSize * (bold ? 1.125 : 1.0);
}

Colour paletteColour(size_t index) {
  static const Colour kPalette[] = {0x0072b2, 0xd55e00, 0x009e73, 0xe69f00, 0xcc79a7,
                                    0x56b4e9, 0x000000, 0x999999, 0x8c564b, 0x7f3c8d};
  return kPalette[index % (sizeof kPalette / sizeof kPalette[0])];
}

FigureLayout layoutFigure(const Figure& fig, const TextMeasure& measure) {
  FigureGrid g;
  g.panels.push_back(fig);
  return layoutFigure(g, measure);
}

FigureLayout layoutFigure(const FigureGrid& grid, const TextMeasure& measure) {
  FigureLayout out;
  const int cols = std::max(1, grid.columns);
  const int rows = int((grid.panels.size() + size_t(cols) - 1) / size_t(cols));
  int pw = 1, ph = 1;
  double fs = 13.0;
  for (const Figure& f : grid.panels) pw = std::max(pw, f.width), ph = std::max(ph, f.height), fs = f.fontSize;
  const double titleH = grid.title.empty() ? 0.0 : kTune.rowScale * kTune.titleScale * fs + kTune.edge;
  out.width = cols * pw;
  out.height = int(std::ceil(titleH)) + std::max(rows, 1) * ph;
  for (size_t k = 0; k < grid.panels.size(); ++k) {
    const Figure& f = grid.panels[k];
    // colours: given ones kept, the rest from the palette in order
    std::vector<Colour> colours;
    size_t next = 0;
    for (const Series& s : f.series) colours.push_back(s.colour ? *s.colour : paletteColour(next++));
    FigureLayout part;
    Panel p(f, measure, double(int(k) % cols) * pw, titleH + double(int(k) / cols) * ph, part);
    p.run(f.legend, colours);
    // append the panel to the figure
    auto add = [](auto& to, auto& from) { to.insert(to.end(), from.begin(), from.end()); };
    add(out.dataLines, part.dataLines);
    add(out.dataMarkers, part.dataMarkers);
    add(out.boxes, part.boxes);
    add(out.overLines, part.overLines);
    add(out.overMarkers, part.overMarkers);
    add(out.texts, part.texts);
    out.dropped += part.dropped;
    out.x0 = part.x0, out.y0 = part.y0, out.x1 = part.x1, out.y1 = part.y1;
    out.xTicks = part.xTicks, out.yTicks = part.yTicks;
  }
  if (!grid.title.empty())
    out.texts.push_back({grid.title,
                         {0.5 * out.width, kTune.edge},
                         kTune.titleScale * fs,
                         kTune.ink,
                         HAlign::Middle,
                         VAlign::Top,
                         true,
                         false});
  return out;
}

}  // namespace carom::plot
