// The comparison figures drawn through the renderer's draw list (render/draw_list.h):
//   paths.png  measured (solid, dots at the samples) and simulated (dashed) paths on the table,
//              the divergence point marked;
//   error.png  error versus time per ball, log scale, with the measured events, the noise floor
//              and the divergence threshold.
// Built only with the renderer; without it the report says that it has no figures.
#include "cli/compare_figures.h"

#ifdef CAROM_HAVE_RENDER
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/render/camera.h"
#include "carom/render/draw_list.h"
#include "carom/render/png.h"
#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"

namespace carom::cli {
using namespace carom::render;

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
Rgba plotColour(const std::string& id, int index) {
  if (id == "white") return Rgba::hex(0x5a5a5a);
  if (id == "yellow") return Rgba::hex(0xd8a400);
  if (id == "red") return Rgba::hex(0xd55e00);
  return pathColour(id, index);
}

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

DrawList errorDrawList(const ReportInput& in, int w, int h) {
  const Comparison& c = *in.comparison;
  const double left = 78, right = 24, top = 44, bottom = 58;
  double t0 = INFINITY, t1 = -INFINITY, emax = 1e-4;
  for (const BallErrors& b : c.balls) {
    if (b.t.empty()) continue;
    t0 = std::min(t0, b.t.front()), t1 = std::max(t1, b.t.back());
    for (double e : b.err) emax = std::max(emax, e);
  }
  if (!std::isfinite(t0)) t0 = 0.0, t1 = 1.0;
  if (!(t1 > t0)) t1 = t0 + 1.0;
  // log scale in mm, from a little below the noise floor to above the largest error
  const double floorMm = std::max(c.noiseFloor * 1e3, 0.01);
  const double lo = std::floor(std::log10(0.3 * floorMm));
  const double hi = std::max(std::log10(emax * 1e3 * 1.5), lo + 1.0);
  auto X = [&](double t) { return left + (t - t0) / (t1 - t0) * (w - left - right); };
  auto Y = [&](double e) {
    const double v = std::log10(std::max(e * 1e3, std::pow(10.0, lo)));
    return top + (hi - v) / (hi - lo) * (h - top - bottom);
  };
  DrawList dl;
  dl.clear = Rgba::hex(0xffffff);
  const Rgba ink = Rgba::hex(0x1a1a1a), grid = Rgba::hex(0xdddddd);
  // frame, decades, time ticks
  dl.add(pixelLine({Vec2(left, top), Vec2(w - right, top), Vec2(w - right, h - bottom), Vec2(left, h - bottom),
                    Vec2(left, top)},
                   Rgba::hex(0x888888), 1.0f));
  for (int d = int(std::ceil(lo)); d <= int(std::floor(hi)); ++d) {
    const double y = Y(std::pow(10.0, d) * 1e-3);
    dl.add(pixelLine({Vec2(left, y), Vec2(w - right, y)}, grid, 1.0f));
    const double v = std::pow(10.0, d);
    dl.add(pixelLabel(fmt(d >= 0 ? "%.0f" : d == -1 ? "%.1f" : "%.2f", v), Vec2(left - 8, y), 14.0f, ink, Align::End,
                      Align::Centre));
  }
  dl.add(pixelLabel("error (mm, log scale)", Vec2(left, top - 12), 14.0f, ink));
  const double span = t1 - t0;
  double step = std::pow(10.0, std::floor(std::log10(span / 4.0)));
  if (span / step > 12) step *= 2;
  if (span / step > 12) step *= 2.5;
  for (double t = std::ceil(t0 / step) * step; t <= t1 + 1e-9; t += step) {
    dl.add(pixelLine({Vec2(X(t), h - bottom), Vec2(X(t), h - bottom + 6)}, ink, 1.0f));
    dl.add(pixelLabel(fmt(step < 0.1 ? "%.2f" : step < 1 ? "%.1f" : "%.0f", t), Vec2(X(t), h - bottom + 9), 14.0f, ink,
                      Align::Centre, Align::Start));
  }
  dl.add(pixelLabel("measurement time (s)", Vec2(0.5 * (left + w - right), h - 12), 14.0f, ink, Align::Centre));
  // measured events: grey when the model has them too, pink when it does not
  for (const EventMatch& e : c.events) {
    const double t = e.measured ? e.measured->t : e.simulated->t + c.timeOffset;
    if (t < t0 || t > t1) continue;
    const Rgba col = e.measured && e.simulated ? Rgba::hex(0xaaaaaa) : Rgba::hex(0xff7ab6);
    dl.add(pixelLine({Vec2(X(t), top), Vec2(X(t), h - bottom)}, col, 1.0f, e.measured ? 4.0f : 1.5f, 4.0f));
  }
  // noise floor and threshold
  dl.add(pixelLine({Vec2(left, Y(c.noiseFloor)), Vec2(w - right, Y(c.noiseFloor))}, Rgba::hex(0x22a02a), 2.0f, 10.0f,
                   5.0f));
  dl.add(pixelLabel("noise floor " + fmt("%.2f", c.noiseFloor * 1e3) + " mm", Vec2(w - right - 6, Y(c.noiseFloor) - 4),
                    14.0f, Rgba::hex(0x1a7a1f), Align::End));
  dl.add(pixelLine({Vec2(left, Y(c.threshold)), Vec2(w - right, Y(c.threshold))}, Rgba::hex(0xcc6600), 1.5f, 3.0f, 4.0f));
  dl.add(pixelLabel("divergence threshold " + fmt("%.1f", c.threshold * 1e3) + " mm",
                    Vec2(w - right - 6, Y(c.threshold) - 4), 14.0f, Rgba::hex(0xa04f00), Align::End));
  // the errors
  int k = 0;
  double lx = left + 10;
  for (const BallErrors& b : c.balls) {
    const int bi = indexOf(c.ids, b.ball);
    std::vector<Vec2> pts;
    for (size_t i = 0; i < b.t.size(); ++i) pts.push_back(Vec2(X(b.t[i]), Y(b.err[i])));
    dl.add(pixelLine(pts, plotColour(b.ball, bi), 1.8f));
    dl.overlayLines.push_back(pixelLine({Vec2(lx, 16), Vec2(lx + 30, 16)}, plotColour(b.ball, bi), 3.5f));
    dl.add(pixelLabel(b.ball + " " + fmt("%.1f", b.rmse * 1e3) + " mm", Vec2(lx + 36, 16), 14.0f, ink, Align::Start,
                      Align::Centre));
    lx += 36 + textWidth(b.ball + " " + fmt("%.1f", b.rmse * 1e3) + " mm", 14.0f) + 22;
    ++k;
  }
  dl.add(pixelLabel("dashed grey: measured events the model has too; pink: events only one side has", Vec2(lx, 16),
                    13.0f, Rgba::hex(0x666666), Align::Start, Align::Centre));
  if (c.firstDivergence) {
    const double x = X(c.firstDivergence->eventTime);
    dl.add(pixelLine({Vec2(x, top), Vec2(x, h - bottom)}, Rgba::hex(0xff2bd6), 2.5f));
    const bool rightSide = x > 0.6 * w;
    dl.add(pixelLabel(c.firstDivergence->event, Vec2(rightSide ? x - 6 : x + 6, top + 6), 14.0f, Rgba::hex(0xc0009c),
                      rightSide ? Align::End : Align::Start, Align::Start));
  }
  return dl;
}
}  // namespace

std::vector<Figure> drawCompareFigures(const std::string& dir, const ReportInput& in) {
  Renderer r;
  std::vector<Figure> out;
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
    const int w = 1400, h = 520;
    const Camera cam = topDownCamera(in.model->table, 0.1, w, h);
    writePng(dir + "/error.png", r.render(errorDrawList(in, w, h), cam));
    out.push_back({"error.png", "error versus time per ball, with the events, the noise floor and the threshold"});
  }
  return out;
}

}  // namespace carom::cli
#endif
