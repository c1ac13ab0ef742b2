// The comparison figures: the paths through the renderer's draw list (render/draw_list.h), the
// error against time as a plot::Figure (SVG and PNG from one description).
#include "carom/render/compare_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/render/camera.h"
#include "carom/render/draw_list.h"
#include "carom/render/figure_png.h"
#include "carom/render/png.h"
#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"

namespace carom::render {

namespace {
std::string fmt(const char* spec, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, x);
  return buf;
}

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
};
constexpr ErrorFigureTuning kErrorTune{};

Label pixelLabel(const std::string& text, Vec2 p, float size, Rgba colour, Align h = Align::Start,
                 Align v = Align::End) {
  Label l;
  l.text = text;
  l.p = p;
  l.space = Space::Pixel;
  l.size = size;
  l.colour = colour;
  l.hAlign = h;
  l.vAlign = v;
  return l;
}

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

DrawList pathsDrawList(const ReportInput& in, const Camera& cam, int legendTop) {
  const Model& model = *in.model;
  const Comparison& c = *in.comparison;
  const Shot& shot = *in.shot;
  DrawList dl = tableDrawList(model);
  dl.clear = Rgba::hex(0xffffff);
  // start positions as ghosts
  std::vector<BallState> start;
  for (const auto& segs : shot.paths) start.push_back(segs.front().s);
  addBalls(dl, model, shot.ids, start, 0.45f);
  for (const BallErrors& be : c.balls) {
    const int b = indexOf(shot.ids, be.ball);
    const Rgba col = pathColour(be.ball, b);
    const Rgba halo = Rgba::hex(0x0b1a2a, 0.55f);
    // simulated: dashed, dense in time so curves stay smooth
    Polyline sim;
    const double tEnd = std::max(shot.restTime, be.t.back() - c.timeOffset);
    for (double t = 0.0; t <= tEnd + 1e-9; t += 0.004) sim.points.push_back(shot.stateAt(model, b, t).p);
    sim.stroke = {col, 2.4f, 10.0f, 6.0f, halo, 1.0f};
    dl.add(sim);
    // measured: thin solid line through the samples, a dot at each
    const Track* tr = in.measurement->find(be.ball);
    if (!tr) continue;
    Polyline meas;
    for (const TrackSample& s : tr->samples) meas.points.push_back(s.p);
    meas.stroke = {col.withAlpha(0.9f), 1.3f, 0.0f, 0.0f, halo, 0.8f};
    dl.add(meas);
    for (const TrackSample& s : tr->samples) {
      Marker mk;
      mk.p = s.p;
      mk.size = 3.6f;
      mk.fill = col;
      mk.outline = halo;
      mk.outlineWidth = 0.6f;
      dl.add(mk);
    }
  }
  // divergence: a cross where the measured ball was at the event blamed, and where it was when
  // the error passed the threshold
  if (c.firstDivergence) {
    const Divergence& d = *c.firstDivergence;
    const Track* tr = in.measurement->find(c.ids[size_t(d.ball)]);
    if (tr && !tr->empty()) {
      const Vec2 p = tr->positionAt(d.eventTime), q = tr->positionAt(d.t);
      Marker x;
      x.p = p;
      x.shape = MarkerShape::Cross;
      x.size = 26.0f;
      x.fill = Rgba::hex(0xff2bd6);
      x.outlineWidth = 4.0f;
      dl.add(x);
      Marker r;
      r.p = q;
      r.shape = MarkerShape::Ring;
      r.size = 18.0f;
      r.fill = Rgba::hex(0xff2bd6);
      r.outlineWidth = 2.5f;
      dl.add(r);
      Label l;
      l.text = "diverges after: " + d.event;
      l.p = p;
      l.offset = Vec2(16, -14);
      l.size = 17.0f;
      l.bold = true;
      l.colour = Rgba::hex(0xffffff);
      l.halo = Rgba::hex(0x000000, 0.8f);
      // keep the label on the picture
      const Vec2 px = cam.project(Vec3(p.x(), p.y(), model.ball.R));
      if (px.x() + 16 + textWidth(l.text, l.size, true) > cam.width - 10) {
        l.hAlign = Align::End;
        l.offset = Vec2(-16, -14);
      }
      dl.add(l);
    }
  }
  // legend beneath the table
  const Rgba ink = Rgba::hex(0x1a1a1a);
  double x = 20;
  const double y = legendTop + 16;
  for (const BallErrors& be : c.balls) {
    const int b = indexOf(shot.ids, be.ball);
    Polyline sw = pixelLine({Vec2(x, y), Vec2(x + 34, y)}, pathColour(be.ball, b), 4.0f);
    sw.stroke.halo = Rgba::hex(0x0b1a2a, 0.8f);
    sw.stroke.haloWidth = 1.2f;
    dl.overlayLines.push_back(sw);
    dl.add(pixelLabel(be.ball, Vec2(x + 42, y), 15.0f, ink, Align::Start, Align::Centre));
    x += 42 + textWidth(be.ball, 15.0f) + 24;
  }
  dl.overlayLines.push_back(pixelLine({Vec2(x, y), Vec2(x + 34, y)}, ink, 1.5f));
  dl.add(pixelLabel("measured (dots: samples)", Vec2(x + 42, y), 15.0f, ink, Align::Start, Align::Centre));
  x += 42 + textWidth("measured (dots: samples)", 15.0f) + 24;
  dl.overlayLines.push_back(pixelLine({Vec2(x, y), Vec2(x + 34, y)}, ink, 2.4f, 10.0f, 6.0f));
  dl.add(pixelLabel("simulated", Vec2(x + 42, y), 15.0f, ink, Align::Start, Align::Centre));
  x += 42 + textWidth("simulated", 15.0f) + 24;
  if (c.firstDivergence) {
    Marker mk;
    mk.p = Vec2(x + 10, y);
    mk.space = Space::Pixel;
    mk.shape = MarkerShape::Cross;
    mk.size = 16.0f;
    mk.fill = Rgba::hex(0xff2bd6);
    mk.outlineWidth = 3.0f;
    dl.overlayMarkers.push_back(mk);
    dl.add(pixelLabel("event after which the model leaves the data (ring: error passes the threshold)",
                      Vec2(x + 26, y), 15.0f, ink, Align::Start, Align::Centre));
  }
  const std::string rms = "RMSE " + fmt("%.1f", c.rmse * 1e3) + " mm, noise floor " + fmt("%.2f", c.noiseFloor * 1e3) +
                          " mm, clock offset " + fmt("%.3f", c.timeOffset) + " s";
  dl.add(pixelLabel(rms, Vec2(20, legendTop + 44), 15.0f, ink, Align::Start, Align::Centre));
  return dl;
}

}  // namespace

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
    for (size_t i = 0; i < b.t.size(); ++i) {
      if (!sparse && i > 0 && b.t[i] - b.t[i - 1] > kErrorTune.maxJoinGap) s.x.push_back(NAN), s.y.push_back(NAN);
      s.x.push_back(b.t[i]);
      s.y.push_back(b.err[i] * 1e3);
    }
    f.series.push_back(std::move(s));
  }
  // the noise floor and the divergence threshold
  f.refs.push_back({plot::RefDirection::Horizontal, c.noiseFloor * 1e3,
                    "noise floor " + fmt("%.2f", c.noiseFloor * 1e3) + " mm", 0x1a7a1f, true, 2.0});
  f.refs.push_back({plot::RefDirection::Horizontal, c.threshold * 1e3,
                    "divergence threshold " + fmt("%.1f", c.threshold * 1e3) + " mm", 0xa04f00, true, 1.5});
  // every event, labelled; the one blamed for the divergence in magenta
  const Divergence* dv = c.firstDivergence ? &*c.firstDivergence : nullptr;
  for (size_t k = 0; k < c.events.size(); ++k) {
    const EventMatch& e = c.events[k];
    const double t = e.measured ? e.measured->t : e.simulated->t + c.timeOffset;
    if (dv && dv->match == int(k)) continue;
    const bool both = e.measured && e.simulated;
    const std::string side = both ? "" : e.measured ? " (data only)" : " (model only)";
    f.refs.push_back({plot::RefDirection::Vertical, t, e.label + side, both ? 0x888888u : 0xe0569au, true, 1.0});
  }
  if (dv)
    f.refs.push_back({plot::RefDirection::Vertical, dv->eventTime, "diverges after: " + dv->event, 0xc0009c, false, 2.5});
  return f;
}

std::vector<carom::Figure> drawCompareFigures(const std::string& dir, const ReportInput& in) {
  Renderer r;
  std::vector<carom::Figure> out;
  {
    const Table& table = in.model->table;
    const int w = 1600, legend = 90;
    const TableStyle style;
    const double border = style.border() + 0.02;
    const int th = int(std::ceil(w * (table.width + 2 * border) / (table.length + 2 * border)));
    const Camera cam = topDownCamera(table, border, w, th + legend, 0, 0, w, th);
    const DrawList dl = pathsDrawList(in, cam, th);
    writePng(dir + "/paths.png", r.render(dl, cam));
    out.push_back({"paths.png", "measured (solid, dots at the samples) and simulated (dashed) paths"});
  }
  {
    const plot::Figure f = errorFigure(*in.comparison);
    writeFigurePng(r, f, dir + "/error.png");
    plot::writeSvg(f, dir + "/error.svg");
    out.push_back({"error.png", "error against time per ball (log scale), every event labelled, the noise floor and "
                                "the divergence threshold (also error.svg)"});
  }
  return out;
}

}  // namespace carom::render
