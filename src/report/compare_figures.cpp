// The comparison figures: the paths as draw lists (a render::Picture), the error against time as
// a plot::Figure (SVG and PNG from one description), both handed to the figure sink. The paths
// measure their text with the renderer's font and colour the balls as its shot drawings do, so
// this file is compiled with the renderer only; a build without it writes no comparison figures
// (the report says why).
#include "carom/report/compare_figures.h"

#ifdef CAROM_HAVE_RENDER
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/core/format.h"
#include "carom/render/camera.h"
#include "carom/render/draw_list.h"
#include "carom/render/label_placement.h"
#include "carom/render/picture.h"
#include "carom/render/renderer.h"
#include "carom/render/scale_bar.h"
#include "carom/render/shot_drawing.h"
#endif

namespace carom {
#ifdef CAROM_HAVE_RENDER
using namespace render;

namespace {
int indexOf(const std::vector<std::string>& ids, const std::string& id) {
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) return int(i);
  return 0;
}

// colours of the error plot, on white paper (a white line would vanish)
plot::Colour plotColour(const std::string& id, int index) {
  if (id == "white") return 0x5a5a5a;
  if (id == "yellow") return 0xd8a400;
  if (id == "red") return 0xd55e00;
  const Rgba c = pathColour(id, index);
  auto ch = [](float v) { return plot::Colour(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return (ch(c.r) << 16) | (ch(c.g) << 8) | ch(c.b);
}

// how the error figure draws samples
struct ErrorFigureTuning {
  // consecutive samples further apart than this are not joined: at a tracker's 25-60 Hz a
  // moving ball has a row every 17-40 ms, and a gap of 0.1 s means the ball sat still or was
  // lost, so a straight line would invent the error in between
  double maxJoinGap = 0.1;  // s
  // a ball with fewer samples than this is drawn as points only (a line through three samples
  // says nothing a reader can trust)
  int minSamplesForLine = 8;
  // a ball's line keeps at most two points (the smallest and the largest error) in each of
  // this many bins of its time span: 2 px per bin at the figure's width
  int maxBins = 700;
};
constexpr ErrorFigureTuning kErrorTune{};

// how paths.png draws a comparison
struct PathsFigureTuning {
  int width = 1600;            // px of the picture; the table fills it
  float simWidth = 2.2f;       // px: the simulated line, thinner than a sample dot so the dots
                               // stay visible where model and data agree
  float dotSize = 9.0f;        // px: a measured sample's ring (about 16 mm on a match table at
                               // 1600 px), 2 px thick: the line shows through its hole
  float insetDotSize = 13.0f;  // px: the same in the inset
  // measured samples are drawn as open rings (the simulated line shows through them) and
  // thinned: a ring only where the ball has moved dotSpacing ring diameters from the last one
  // drawn, so at 600 or 60 000 frames/s the rings stay apart and the line between them shows
  // (at 25-60 Hz and a moving ball every sample is drawn)
  float dotSpacing = 1.6f;
  // error ticks longer than this are cut here and end in an arrow head: a 1 m miss must not
  // paint a long black line across the table (the error figure gives the full value)
  double tickCapPx = 70.0;  // px
  float insetSimWidth = 3.0f;  // px
  // error ticks: one every tickStep of measurement time after the strike, the step doubled
  // (1-2-5) until a ball has at most maxTicks, so a long shot is not a hedge of ticks
  double tickStep = 0.5;  // s
  int maxTicks = 14;
  // the inset follows the diverging ball from the event blamed until its error reaches
  // zoomErrorFactor thresholds (then the miss is some 10-20 px in the inset), at most
  // zoomLookahead after the error first passed the threshold
  double zoomErrorFactor = 4.0;
  double zoomLookahead = 0.4;  // s
  // ... but at least this many samples after it, so a fast ball (5 cm between 60 Hz samples)
  // still shows the direction of its miss and not one dot
  int zoomMinSamples = 4;
  double zoomMinSpan = 0.08;                // m: a few ball diameters, so the inset never zooms into noise
  double zoomMaxSpan = 0.6;                 // m: past this the inset would barely magnify
  int insetWidth = 620, insetHeight = 380;  // px
  double insetTickMargin = 0.2;             // s: the inset's ticks run this long before and after its window
  double zoomPad = 0.15;                    // fraction of the span added around the points shown
};
constexpr PathsFigureTuning kPathsTune{};

const Rgba kInk = Rgba::hex(0x1a1a1a);
constexpr int kInsetTitle = 32;                 // px above the inset for its title
const Rgba kTick = Rgba::hex(0x000000);         // error ticks
const Rgba kFrame = Rgba::hex(0x111111);        // the inset's frame, on the table and round the inset
const Rgba kDivergence = Rgba::hex(0xff2bd6);   // cross and ring
const Rgba kEdge = Rgba::hex(0x0b1a2a, 0.55f);  // dark edge of light lines and dots

Polyline pixelLine(std::vector<Vec2> pts, Rgba colour, float width, float dash = 0.0f, float gap = 0.0f) {
  Polyline l;
  l.points = std::move(pts);
  l.space = Space::Pixel;
  l.stroke.colour = colour;
  l.stroke.width = width;
  l.stroke.dash = dash;
  l.stroke.gap = gap;
  return l;
}

// a dot with a dark edge; the divergence's cross and ring
Marker crossAt(const Vec2& p, float size, Space space = Space::Table) {
  return makeMarker(MarkerShape::Cross, p, size, kDivergence, space, Rgba::hex(0x000000, 0.6f), 1.0f);
}
Marker ringAt(const Vec2& p, float size, Space space = Space::Table) {
  return makeMarker(MarkerShape::Ring, p, size, kDivergence, space);
}

// a measured sample: an open ring in the ball's hue with a dark edge (a line, the simulated
// path, is the model; a ring is the data, whatever the colour)
Marker sampleRing(const Vec2& p, float size, const Rgba& col, Space space = Space::Table) {
  return makeMarker(MarkerShape::Ring, p, size, col, space, Rgba::hex(0x0b1a2a, 0.85f), 1.0f);
}

}  // namespace

std::vector<size_t> thinnedSamples(const Track& tr, double spacing) {
  std::vector<size_t> keep;
  for (size_t i = 0; i < tr.samples.size(); ++i)
    if (keep.empty() || (tr.samples[i].p - tr.samples[keep.back()].p).norm() >= spacing) keep.push_back(i);
  if (!tr.samples.empty() && keep.back() + 1 != tr.samples.size() &&
      (tr.samples.back().p - tr.samples[keep.back()].p).norm() >= 0.5 * spacing)
    keep.push_back(tr.samples.size() - 1);
  return keep;
}

namespace {

// the measured samples of a track as rings at least `spacing` (m) apart; returns how many
size_t addSampleDots(DrawList& dl, const Track& tr, float size, const Rgba& col, double spacing) {
  const std::vector<size_t> keep = thinnedSamples(tr, spacing);
  for (size_t i : keep) dl.add(sampleRing(tr.samples[i].p, size, col));
  return keep.size();
}

const BallErrors* errorsOf(const Comparison& c, const std::string& ball) {
  for (const BallErrors& be : c.balls)
    if (be.ball == ball) return &be;
  return nullptr;
}

// the simulated path of ball b on the measurement clock up to the end of the comparison
Polyline simulatedLine(const ReportInput& in, const BallErrors& be, int b, float width) {
  const Model& model = *in.model;
  const Simulation& shot = *in.shot;
  Polyline sim;
  const double tEnd = std::max(shot.restTime, be.t.empty() ? 0.0 : be.t.back() - in.comparison->timeOffset);
  for (double t = 0.0; t <= tEnd + 1e-9; t += 0.004) sim.points.push_back(shot.stateAt(model, b, t).p);
  sim.stroke = {pathColour(be.ball, b), width, 0.0f, 0.0f, kEdge, 1.0f};
  return sim;
}

// an error tick from a measured sample towards the simulated position at the same time, cut at
// `cap` (m) with an arrow head when longer
void addTick(DrawList& dl, const Vec2& measured, const Vec2& simulated, float width, double cap) {
  Polyline l;
  l.stroke.colour = kTick;
  l.stroke.width = width;
  const Vec2 d = simulated - measured;
  const double len = d.norm();
  if (!(len > cap)) {
    l.points = {measured, simulated};
    dl.add(l);
    return;
  }
  const Vec2 u = d / len, n(-u.y(), u.x());
  const Vec2 end = measured + cap * u;
  l.points = {measured, end};
  dl.add(l);
  Polyline head = l;
  head.points = {end - 0.18 * cap * u + 0.1 * cap * n, end, end - 0.18 * cap * u - 0.1 * cap * n};
  dl.add(head);
}

// the tick step: 0.5 s, doubled 1-2-5 until no ball needs more than maxTicks
double tickStepFor(const Comparison& c) {
  double span = 0.0;
  for (const BallErrors& be : c.balls)
    if (!be.t.empty()) span = std::max(span, be.t.back() - c.timeOffset);
  double step = kPathsTune.tickStep;
  for (int k = 0; span / step > kPathsTune.maxTicks && k < 30; ++k) step *= (k % 3 == 1) ? 2.5 : 2.0;
  return step;
}

std::optional<ZoomRegion> zoomRegion(const ReportInput& in, double aspect) {
  const Comparison& c = *in.comparison;
  if (!c.firstDivergence) return std::nullopt;
  const Divergence& d = *c.firstDivergence;
  if (d.ball < 0 || size_t(d.ball) >= c.ids.size()) return std::nullopt;
  const BallErrors* be = errorsOf(c, c.ids[size_t(d.ball)]);
  const Track* tr = in.measurement->find(c.ids[size_t(d.ball)]);
  if (!be || !tr || tr->empty() || be->t.empty()) return std::nullopt;
  // from the event blamed until the error has grown to a few thresholds
  const double tA = std::min(d.eventTime, d.t);
  double tB = d.t;
  int after = 0;
  for (size_t i = 0; i < be->t.size(); ++i) {
    if (be->t[i] < d.t) continue;
    tB = be->t[i];
    const bool grown =
        be->err[i] >= kPathsTune.zoomErrorFactor * c.threshold || be->t[i] >= d.t + kPathsTune.zoomLookahead;
    if (++after >= kPathsTune.zoomMinSamples && grown) break;
  }
  Vec2 lo(1e9, 1e9), hi(-1e9, -1e9);
  auto take = [&](const Vec2& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); };
  for (size_t i = 0; i < be->t.size(); ++i)
    if (be->t[i] >= tA - 1e-9 && be->t[i] <= tB + 1e-9) take(tr->positionAt(be->t[i])), take(be->sim[i]);
  const Vec2 q = tr->positionAt(d.t);
  take(q);
  take(tr->positionAt(d.eventTime));
  // padded, at least zoomMinSpan, at most zoomMaxSpan (then centred on where the threshold
  // was passed), and the inset's aspect ratio
  Vec2 span = (hi - lo) * (1.0 + 2.0 * kPathsTune.zoomPad);
  Vec2 mid = 0.5 * (lo + hi);
  span = span.cwiseMax(Vec2(kPathsTune.zoomMinSpan, kPathsTune.zoomMinSpan));
  if (span.x() > kPathsTune.zoomMaxSpan || span.y() > kPathsTune.zoomMaxSpan) {
    span = span.cwiseMin(Vec2(kPathsTune.zoomMaxSpan, kPathsTune.zoomMaxSpan));
    mid = q;
  }
  if (span.x() < aspect * span.y()) span.x() = aspect * span.y();
  else span.y() = span.x() / aspect;
  ZoomRegion z;
  z.lo = mid - 0.5 * span;
  z.hi = mid + 0.5 * span;
  z.ball = d.ball;
  z.t0 = tA;
  z.t1 = tB;
  return z;
}

// an orthographic camera showing [lo, hi] of the table exactly in a w x h image, y up
Camera zoomCamera(const Vec2& lo, const Vec2& hi, int w, int h) {
  Camera cam;
  cam.width = w;
  cam.height = h;
  cam.kind = "top";
  const double s = w / (hi.x() - lo.x());
  cam.P << s, 0, 0, -0.5 - s * lo.x(),  //
      0, -s, 0, -0.5 + s * hi.y(),      //
      0, 0, 0, 1;
  return cam;
}

// the inset: the zoomed region with every sample as a dot and, for the diverging ball, a tick
// at every sample, the divergence marks, a frame and a scale bar
DrawList insetDrawList(const ReportInput& in, const ZoomRegion& z, const Camera& cam) {
  const Comparison& c = *in.comparison;
  DrawList dl = tableDrawList(*in.model);
  dl.clear = Rgba::hex(0xffffff);
  const std::string& ball = c.ids[size_t(z.ball)];
  const double ppm = pixelsPerMetre(cam, z.lo);
  const double spacing = kPathsTune.dotSpacing * kPathsTune.insetDotSize / ppm;
  for (const BallErrors& be : c.balls) {
    const int b = indexOf(in.shot->ids, be.ball);
    dl.add(simulatedLine(in, be, b, kPathsTune.insetSimWidth));
    const Track* tr = in.measurement->find(be.ball);
    if (!tr) continue;
    // a tick at every sample drawn of the diverging ball while the inset follows it (later
    // passes of the ball through the region would hatch it with long ticks)
    if (be.ball == ball) {
      Vec2 last(INFINITY, INFINITY);
      for (size_t i = 0; i < be.t.size(); ++i) {
        if (be.t[i] < z.t0 - kPathsTune.insetTickMargin || be.t[i] > z.t1 + kPathsTune.insetTickMargin) continue;
        const Vec2 p = tr->positionAt(be.t[i]);
        if ((p - last).norm() < spacing) continue;
        last = p;
        addTick(dl, p, be.sim[i], 1.6f, kPathsTune.tickCapPx / ppm);
      }
    }
    addSampleDots(dl, *tr, kPathsTune.insetDotSize, pathColour(be.ball, b), spacing);
  }
  const Divergence& d = *c.firstDivergence;
  const Track* tr = in.measurement->find(ball);
  dl.add(crossAt(tr->positionAt(d.eventTime), 30.0f));
  dl.add(ringAt(tr->positionAt(d.t), 24.0f));
  // the frame, the magnification and what is shown, the scale
  const double W = cam.width, H = cam.height;
  dl.overlayLines.push_back(pixelLine(
      {Vec2(1.5, 1.5), Vec2(W - 1.5, 1.5), Vec2(W - 1.5, H - 1.5), Vec2(1.5, H - 1.5), Vec2(1.5, 1.5)}, kFrame, 3.0f));
  addScaleBar(dl, cam, z.lo, Vec2(16, H - 16), 0.3 * W, Rgba::hex(0xffffff), Rgba::hex(0x000000, 0.85f), 15.0f);
  return dl;
}

// one legend row after another beneath the table; symbols sit on pieces of cloth where they are
// light (a white dot vanishes on the page)
class PathsLegend {
 public:
  PathsLegend(DrawList& dl, const Vec2& topLeft, const TableStyle& table)
      : dl_(dl), x0_(topLeft.x()), y_(topLeft.y()), x_(x0_), table_(table) {}
  void newRow() { x_ = x0_, y_ += kRow; }
  // a piece of cloth w px wide at the pen
  void cloth(double w) {
    Polyline bg = pixelLine({Vec2(x_ + 9, y_), Vec2(x_ + w - 9, y_)}, table_.cloth, 18.0f);
    dl_.overlayLines.push_back(bg);
  }
  void dots(const Rgba& c) {
    cloth(52);
    for (int k = 0; k < 3; ++k)
      dl_.overlayMarkers.push_back(sampleRing(Vec2(x_ + 12 + 14 * k, y_), kPathsTune.dotSize, c, Space::Pixel));
    x_ += 60;
  }
  void line(const Rgba& c) {
    cloth(52);
    Polyline l = pixelLine({Vec2(x_ + 8, y_), Vec2(x_ + 44, y_)}, c, kPathsTune.simWidth);
    l.stroke.halo = kEdge;
    l.stroke.haloWidth = 1.0f;
    dl_.overlayLines.push_back(l);
    x_ += 60;
  }
  void tickSample(const Rgba& c) {
    cloth(52);
    Polyline l = pixelLine({Vec2(x_ + 8, y_ + 4), Vec2(x_ + 44, y_ + 4)}, c, kPathsTune.simWidth);
    l.stroke.halo = kEdge;
    l.stroke.haloWidth = 1.0f;
    dl_.overlayLines.push_back(l);
    dl_.overlayLines.push_back(pixelLine({Vec2(x_ + 26, y_ - 5), Vec2(x_ + 26, y_ + 4)}, kTick, 1.8f));
    dl_.overlayMarkers.push_back(sampleRing(Vec2(x_ + 26, y_ - 5), kPathsTune.dotSize, c, Space::Pixel));
    x_ += 60;
  }
  void ghost(const Rgba& c) {
    cloth(30);
    dl_.overlayMarkers.push_back(makeMarker(MarkerShape::Circle, Vec2(x_ + 15, y_), 16.0f, c.withAlpha(kGhostAlpha),
                                            Space::Pixel, Rgba{0, 0, 0, 0}, 1.0f));
    dl_.overlayMarkers.push_back(makeMarker(MarkerShape::Ring, Vec2(x_ + 15, y_), 16.0f, c, Space::Pixel));
    x_ += 38;
  }
  void marker(const Marker& m) {
    Marker p = m;
    p.p = Vec2(x_ + 12, y_);
    p.space = Space::Pixel;
    dl_.overlayMarkers.push_back(p);
    x_ += 30;
  }
  void frame() {
    dl_.overlayLines.push_back(pixelLine({Vec2(x_ + 2, y_ - 8), Vec2(x_ + 34, y_ - 8), Vec2(x_ + 34, y_ + 8),
                                          Vec2(x_ + 2, y_ + 8), Vec2(x_ + 2, y_ - 8)},
                                         kFrame, 2.0f));
    x_ += 44;
  }
  void text(const std::string& s) {
    dl_.add(pixelLabel(s, Vec2(x_, y_), kSize, kInk, Align::Start, Align::Centre));
    x_ += textWidth(s, kSize) + 22;
  }
  double bottom() const { return y_ + 0.5 * kRow; }

  static constexpr float kSize = 15.0f;  // text, px
  static constexpr double kRow = 28.0;   // px between rows

 private:
  DrawList& dl_;
  double x0_, y_, x_;
  TableStyle table_;
};

// the legend beneath the table; returns its bottom, px
double addPathsLegend(DrawList& dl, const ReportInput& in, const Vec2& topLeft, double tickStep, bool inset,
                      double ppm) {
  const double spacing = kPathsTune.dotSpacing * kPathsTune.dotSize / ppm;
  const Comparison& c = *in.comparison;
  const Simulation& shot = *in.shot;
  PathsLegend lg(dl, topLeft + Vec2(0, 0.5 * PathsLegend::kRow), TableStyle{});
  for (const BallErrors& be : c.balls) {
    const Rgba col = pathColour(be.ball, indexOf(shot.ids, be.ball));
    lg.dots(col);
    const Track* tr = in.measurement->find(be.ball);
    const size_t n = tr ? tr->samples.size() : 0;
    lg.text(be.ball + " measured (rings; " + (n <= 1 ? std::to_string(n) + " sample)" : "samples at least " + fmt("%.0f", 1e3 * spacing) + " mm apart)"));
    lg.line(col);
    lg.text(be.ball + " simulated");
    lg.newRow();
  }
  lg.tickSample(pathColour(c.balls.empty() ? std::string("white") : c.balls.front().ball, 0));
  lg.text("error tick: a measured sample to the simulated position at the same time, every " + fmt("%g", tickStep) +
          " s (where the error is above the noise floor)");
  lg.newRow();
  lg.text("a tick with an arrow head is longer than " + fmt("%.0f", 1e3 * kPathsTune.tickCapPx / ppm) +
          " mm and cut there (error.png gives its length)");
  lg.newRow();
  lg.ghost(ballColour(shot.ids.empty() ? std::string("white") : shot.ids.front()));
  lg.text("faded disc: start position");
  lg.newRow();
  if (c.firstDivergence) {
    lg.marker(crossAt(Vec2::Zero(), 18.0f));
    lg.text("event after which the model leaves the data");
    lg.marker(ringAt(Vec2::Zero(), 16.0f));
    lg.text("error passes the threshold (" + fmt("%.1f", c.threshold * 1e3) + " mm)");
    lg.newRow();
  }
  if (inset) {
    lg.frame();
    lg.text("framed: the region of the zoomed inset");
    lg.newRow();
  }
  lg.text("RMSE " + fmt("%.1f", c.rmse * 1e3) + " mm, noise floor " + fmt("%.2f", c.noiseFloor * 1e3) +
          " mm, clock offset " + fmt("%.3f", c.timeOffset) + " s");
  return lg.bottom();
}

// the table with every ball's simulated line, measured dots, error ticks and start positions,
// the divergence marked and the inset's region framed
DrawList mainDrawList(const ReportInput& in, const std::optional<ZoomRegion>& zoom, double tickStep, double ppm) {
  const Model& model = *in.model;
  const double spacing = kPathsTune.dotSpacing * kPathsTune.dotSize / ppm;
  const Comparison& c = *in.comparison;
  const Simulation& shot = *in.shot;
  DrawList dl = tableDrawList(model);
  dl.clear = Rgba::hex(0xffffff);
  std::vector<BallState> start;
  for (const auto& segs : shot.paths) start.push_back(segs.front().s);
  addBalls(dl, model, shot.ids, start, kGhostAlpha);
  for (const BallErrors& be : c.balls) {
    const int b = indexOf(shot.ids, be.ball);
    const Rgba col = pathColour(be.ball, b);
    dl.add(simulatedLine(in, be, b, kPathsTune.simWidth));
    const Track* tr = in.measurement->find(be.ball);
    if (!tr) continue;
    // error ticks: the sample nearest each multiple of the step after the strike
    for (double tk = c.timeOffset + tickStep; !be.t.empty() && tk <= be.t.back() + 0.5 * tickStep; tk += tickStep) {
      size_t best = 0;
      for (size_t i = 1; i < be.t.size(); ++i)
        if (std::abs(be.t[i] - tk) < std::abs(be.t[best] - tk)) best = i;
      if (std::abs(be.t[best] - tk) > 0.5 * tickStep || be.err[best] <= c.noiseFloor) continue;
      const Vec2 p = tr->positionAt(be.t[best]);
      addTick(dl, p, be.sim[best], 2.0f, kPathsTune.tickCapPx / ppm);
      dl.add(sampleRing(p, kPathsTune.dotSize, col));  // the tick's own sample, thinned or not
    }
    addSampleDots(dl, *tr, kPathsTune.dotSize, col, spacing);
  }
  // divergence: a cross where the measured ball was at the event blamed, a ring where it was
  // when the error passed the threshold
  if (c.firstDivergence) {
    const Divergence& d = *c.firstDivergence;
    const Track* tr = in.measurement->find(c.ids[size_t(d.ball)]);
    if (tr && !tr->empty()) {
      const Vec2 p = tr->positionAt(d.eventTime);
      dl.add(crossAt(p, 26.0f));
      dl.add(ringAt(tr->positionAt(d.t), 18.0f));
      Label l;
      l.text = "diverges after: " + d.event;
      l.p = p;
      l.offset = Vec2(16, -14);
      l.size = 17.0f;
      l.bold = true;
      l.colour = Rgba::hex(0xffffff);
      l.halo = Rgba::hex(0x000000, 0.8f);
      l.movable = true;
      dl.add(l);
    }
  }
  if (zoom) {
    Polyline f;
    f.points = {zoom->lo, Vec2(zoom->hi.x(), zoom->lo.y()), zoom->hi, Vec2(zoom->lo.x(), zoom->hi.y()), zoom->lo};
    f.stroke = {kFrame, 2.0f, 0.0f, 0.0f, Rgba::hex(0xffffff, 0.9f), 1.0f};
    dl.add(f);
  }
  return dl;
}

}  // namespace

PathsFigure pathsFigure(const ReportInput& in) {
  PathsFigure f;
  const Table& table = in.model->table;
  const int w = kPathsTune.width;
  const TableStyle style;
  const double border = style.border() + 0.02;
  const int th = int(std::ceil(w * (table.width + 2 * border) / (table.length + 2 * border)));
  f.tickStep = tickStepFor(*in.comparison);
  const int iw = kPathsTune.insetWidth, ih = kPathsTune.insetHeight;
  f.zoom = zoomRegion(in, double(iw) / ih);
  // beneath the table: the legend on the left, the inset on the right
  const double legendLeft = 20, legendTop = th + 6;
  DrawList probe;
  const double ppm = double(w) / (table.length + 2 * border);  // the table fills the width
  const double legendBottom = addPathsLegend(probe, in, Vec2(legendLeft, legendTop), f.tickStep, bool(f.zoom), ppm);
  const int panel = std::max(int(std::ceil(legendBottom - th)) + 10, f.zoom ? ih + kInsetTitle + 14 : 0);
  f.camera = topDownCamera(table, border, w, th + panel, 0, 0, w, th);
  f.sampleSpacing = kPathsTune.dotSpacing * kPathsTune.dotSize / ppm;
  f.tickCap = kPathsTune.tickCapPx / ppm;
  f.main = mainDrawList(in, f.zoom, f.tickStep, ppm);
  addPathsLegend(f.main, in, Vec2(legendLeft, legendTop), f.tickStep, bool(f.zoom), ppm);
  placeLabels(f.main, f.camera);
  if (f.zoom) {
    f.insetCamera = zoomCamera(f.zoom->lo, f.zoom->hi, iw, ih);
    f.inset = insetDrawList(in, *f.zoom, f.insetCamera);
    f.insetX = w - iw - 16;
    f.insetY = th + kInsetTitle;
    // its title on the page above it: the magnification and what it shows
    const Comparison& c = *in.comparison;
    const double zoom = pixelsPerMetre(f.insetCamera, f.zoom->lo) / pixelsPerMetre(f.camera, f.zoom->lo);
    f.main.add(pixelLabel("zoom \u00d7" + fmt("%.0f", zoom) + " on the first divergence: " +
                              c.ids[size_t(f.zoom->ball)] + " after " + c.firstDivergence->event,
                          Vec2(f.insetX, f.insetY - 8), 15.0f, kInk, Align::Start, Align::End));
  }
  return f;
}

namespace {
Picture toPicture(PathsFigure f) {
  Picture p{f.camera, std::move(f.main), {}};
  if (f.zoom) p.insets.push_back({f.insetCamera, std::move(f.inset), f.insetX, f.insetY});
  return p;
}
}  // namespace

std::optional<Picture> pathsPicture(const ReportInput& in) { return toPicture(pathsFigure(in)); }

Image drawPathsFigure(Renderer& r, const PathsFigure& f) { return renderPicture(r, toPicture(f)); }

plot::Figure errorFigure(const Comparison& c) {
  plot::Figure f;
  f.width = 1400;
  f.height = 620;
  f.fontSize = 15.0;
  f.x.label = "measurement time (s)";
  f.y.label = "position error |simulated - measured| (mm, log scale)";
  f.y.scale = plot::AxisScale::Log;
  f.legend = plot::LegendPlace::Auto;
  // the errors, broken where the samples are far apart in time
  for (const BallErrors& b : c.balls) {
    plot::Series s;
    s.label = b.ball + ": RMSE " + fmt("%.1f", b.rmse * 1e3) + " mm";
    s.colour = plotColour(b.ball, indexOf(c.ids, b.ball));
    s.width = 2.0;
    s.markerSize = 6.0;
    const bool sparse = int(b.t.size()) < kErrorTune.minSamplesForLine;
    s.style = sparse ? plot::SeriesStyle::Points : plot::SeriesStyle::Line;
    // a dense track keeps, per bin of maxPointsPerBall in the span, its smallest and largest
    // error: the line looks the same at any frame rate (an SVG of 700 000 points would not)
    const double binWidth = b.t.empty() ? 0.0 : (b.t.back() - b.t.front()) / kErrorTune.maxBins;
    for (size_t i = 0; i < b.t.size();) {
      if (!sparse && i > 0 && b.t[i] - b.t[i - 1] > kErrorTune.maxJoinGap) s.x.push_back(NAN), s.y.push_back(NAN);
      size_t j = i + 1;  // [i, j): one bin, unbroken by a gap
      while (!sparse && binWidth > 0.0 && j < b.t.size() && b.t[j] - b.t[i] < binWidth &&
             b.t[j] - b.t[j - 1] <= kErrorTune.maxJoinGap)
        ++j;
      size_t lo = i, hi = i;
      for (size_t k = i; k < j; ++k) {
        if (b.err[k] < b.err[lo]) lo = k;
        if (b.err[k] > b.err[hi]) hi = k;
      }
      for (size_t k : {std::min(lo, hi), std::max(lo, hi)}) {
        s.x.push_back(b.t[k]);
        s.y.push_back(b.err[k] * 1e3);
        if (lo == hi) break;
      }
      i = j;
    }
    f.series.push_back(std::move(s));
  }
  // the time axis spans the data (and the events shown), not a round number before them
  double tLo = INFINITY, tHi = -INFINITY;
  for (const BallErrors& b : c.balls)
    if (!b.t.empty()) tLo = std::min(tLo, b.t.front()), tHi = std::max(tHi, b.t.back());
  // the noise floor and the divergence threshold
  f.refs.push_back({plot::RefDirection::Horizontal, c.noiseFloor * 1e3,
                    "noise floor " + fmt("%.2f", c.noiseFloor * 1e3) + " mm", 0x1a7a1f, true, 2.0});
  f.refs.push_back({plot::RefDirection::Horizontal, c.threshold * 1e3,
                    "divergence threshold " + fmt("%.1f", c.threshold * 1e3) + " mm", 0xa04f00, true, 1.5});
  // every event, labelled; the one blamed for the divergence in magenta
  // (the event blamed is labelled once, as the divergence: it may be its match or, when the data
  // or the model alone has it, an unmatched event of the same label)
  const Divergence* dv = c.firstDivergence ? &*c.firstDivergence : nullptr;
  for (size_t k = 0; k < c.events.size(); ++k) {
    const EventMatch& e = c.events[k];
    const double t = e.measured ? e.measured->t : e.simulated->t + c.timeOffset;
    if (dv && (dv->match == int(k) || (e.label == dv->event && std::abs(t - dv->eventTime) < 1e-6))) continue;
    const bool both = e.measured && e.simulated;
    const std::string side = both ? "" : e.measured ? " (data only)" : " (model only)";
    f.refs.push_back({plot::RefDirection::Vertical, t, e.label + side, both ? 0x888888u : 0xe0569au, true, 1.0});
  }
  if (dv)
    f.refs.push_back(
        {plot::RefDirection::Vertical, dv->eventTime, "diverges after: " + dv->event, 0xc0009c, false, 2.5});
  for (const plot::RefLine& r : f.refs)
    if (r.direction == plot::RefDirection::Vertical) tLo = std::min(tLo, r.value), tHi = std::max(tHi, r.value);
  if (std::isfinite(tLo) && tHi > tLo) {
    const double pad = 0.02 * (tHi - tLo);
    f.x.min = tLo - pad;
    f.x.max = tHi + pad;
  }
  return f;
}

std::vector<Figure> writeCompareFigures(FigureSink& sink, const std::string& dir, const ReportInput& in) {
  std::vector<Figure> out;
  if (sink.picture(*pathsPicture(in), dir + "/paths.png"))
    out.push_back({"paths.png",
                   "measured samples (rings) and simulated paths (lines) in each ball's colour, error ticks "
                   "joining them at equal times, faded discs at the start positions, the divergence marked "
                   "and zoomed in an inset"});
  sink.chart(errorFigure(*in.comparison), dir + "/error.svg");
  out.push_back({"error.png",
                 "error against time per ball (log scale), every event labelled, the noise floor and "
                 "the divergence threshold (also error.svg)"});
  return out;
}
#else
std::optional<render::Picture> pathsPicture(const ReportInput&) { return std::nullopt; }
std::vector<Figure> writeCompareFigures(FigureSink&, const std::string&, const ReportInput&) { return {}; }
#endif

FigureWriter comparisonFigures(FigureSink& sink) {
  return [&sink](const std::string& dir, const ReportInput& in) { return writeCompareFigures(sink, dir, in); };
}

}  // namespace carom
