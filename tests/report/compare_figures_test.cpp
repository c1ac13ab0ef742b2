// The comparison's figures. The error figure from a comparison made by hand: sparse samples are
// points, a long gap breaks a line, the legend says RMSE, every event line is labelled. The
// paths figure from a shot and a measurement of it with a drift hidden after the first cushion:
// dots at the samples, lines for the simulation, ticks of the true error, an inset on it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "carom/diagnose/compare.h"
#include "carom/plot/layout.h"
#include "carom/report/compare_figures.h"
#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"
#include "fixtures.h"

using namespace carom;

namespace {
Event event(double t, EventType type) {
  Event e;
  e.t = t;
  e.type = type;
  return e;
}

Comparison comparison() {
  Comparison c;
  c.ids = {"white", "yellow", "red"};
  c.noiseFloor = 0.0005;
  c.threshold = 0.002;
  c.timeOffset = 0.1;
  BallErrors w;  // dense, with a 0.5 s gap where the ball sat still
  w.ball = "white";
  w.rmse = 0.0123;
  for (int i = 0; i < 20; ++i) w.t.push_back(0.02 * i), w.err.push_back(0.001 * (1 + i));
  for (int i = 0; i < 20; ++i) w.t.push_back(0.9 + 0.02 * i), w.err.push_back(0.02);
  BallErrors y;  // a ball at rest in the data: its first and last rows only
  y.ball = "yellow";
  y.rmse = 0.004;
  y.t = {0.0, 1.5};
  y.err = {0.0002, 0.006};
  c.balls = {w, y};
  EventMatch both;
  both.measured = event(0.2, EventType::BallCushion);
  both.simulated = event(0.12, EventType::BallCushion);
  both.label = "1st cushion of white (top)";
  EventMatch dataOnly;
  dataOnly.measured = event(0.5, EventType::BallBall);
  dataOnly.label = "white hits yellow";
  EventMatch modelOnly;
  modelOnly.simulated = event(0.6, EventType::BallCushion);
  modelOnly.label = "2nd cushion of white (left)";
  c.events = {both, dataOnly, modelOnly};
  Divergence d;
  d.event = "1st cushion of white (top)";
  d.eventTime = 0.2;
  d.match = 0;
  d.t = 0.3;
  c.firstDivergence = d;
  return c;
}
}  // namespace

TEST_CASE("the error figure draws sparse samples as points and labels every event", "[plot]") {
  const plot::Figure f = errorFigure(comparison());
  CHECK(f.y.scale == plot::AxisScale::Log);
  CHECK(f.y.label.find("mm") != std::string::npos);
  CHECK(f.x.label.find("(s)") != std::string::npos);
  REQUIRE(f.series.size() == 2);
  // white: a line broken once at the 0.5 s gap; values in mm
  const plot::Series& w = f.series[0];
  CHECK(w.style == plot::SeriesStyle::Line);
  int breaks = 0;
  for (double v : w.y) breaks += std::isnan(v);
  CHECK(breaks == 1);
  CHECK(w.y.front() == Approx(1.0));
  CHECK(w.label == "white: RMSE 12.3 mm");
  // yellow: two samples are two points, never a line
  CHECK(f.series[1].style == plot::SeriesStyle::Points);
  CHECK(f.series[1].label.find("RMSE") != std::string::npos);
  // the noise floor and threshold lines, then one labelled line per event
  int vertical = 0;
  bool floor = false, diverges = false, dataOnly = false, modelOnly = false;
  for (const plot::RefLine& r : f.refs) {
    CHECK_FALSE(r.label.empty());
    if (r.direction == plot::RefDirection::Horizontal) {
      floor |= r.label.find("noise floor 0.50 mm") != std::string::npos && r.value == Approx(0.5);
      continue;
    }
    ++vertical;
    diverges |= r.label == "diverges after: 1st cushion of white (top)" && r.value == Approx(0.2);
    dataOnly |= r.label == "white hits yellow (data only)" && r.value == Approx(0.5);
    // a model-only event sits at its simulated time on the measurement clock
    modelOnly |= r.label == "2nd cushion of white (left) (model only)" && r.value == Approx(0.7);
  }
  CHECK(vertical == 3);  // the divergence event is drawn once
  CHECK(floor);
  CHECK(diverges);
  CHECK(dataOnly);
  CHECK(modelOnly);
}

TEST_CASE("the error figure's noise-floor label covers no data point and every event has its label", "[plot]") {
  const plot::Figure f = errorFigure(comparison());
  const plot::FigureLayout lay = plot::layoutFigure(f);
  const plot::LaidText* floor = nullptr;
  size_t eventLabels = 0;
  for (const plot::LaidText& t : lay.texts) {
    if (t.text.rfind("noise floor", 0) == 0) floor = &t;
    for (const plot::RefLine& r : f.refs)
      eventLabels += r.direction == plot::RefDirection::Vertical && t.text == r.label;
  }
  REQUIRE(floor);
  CHECK(eventLabels == 3);  // three events (the blamed one among them), each once
  // the label's box, as the layout measures it
  const double w = plot::estimateTextWidth(floor->text, floor->size, floor->bold);
  const double x0 = floor->h == plot::HAlign::Start ? floor->anchor.x
      : floor->h == plot::HAlign::End               ? floor->anchor.x - w
                                                    : floor->anchor.x - 0.5 * w;
  const double y1 = floor->anchor.y + 0.25 * floor->size, y0 = y1 - floor->size;
  auto inside = [&](const plot::Px& p) { return p.x > x0 && p.x < x0 + w && p.y > y0 && p.y < y1; };
  // series points: the markers and the vertices of the coloured series lines
  const std::vector<plot::Colour> series = {*f.series[0].colour, *f.series[1].colour};
  int covered = 0;
  for (const plot::LaidMarker& m : lay.dataMarkers) covered += inside(m.centre);
  for (const plot::LaidLine& l : lay.dataLines)
    if (std::find(series.begin(), series.end(), l.colour) != series.end())
      for (const plot::Px& p : l.points) covered += inside(p);
  CHECK(covered == 0);
}

// ---- paths.png ------------------------------------------------------------------------------
namespace {
const char* kShotScene = R"({
  "table": {"preset": "han2005"},
  "balls": [ {"id": "white", "pos": [0.60, 0.40]}, {"id": "yellow", "pos": [1.90, 0.95]},
             {"id": "red", "pos": [0.95, 0.32]} ],
  "shot": {"ball": "white", "stroke_force": 600, "aim_deg": 327, "cue_point": "LF"}
})";

// a shot, and a "measurement" of it at 50 Hz with 0.5 mm noise in which white drifts off the
// simulation from its first cushion on at 8 cm/s (the hidden truth the figure must show)
struct Case {
  Scene scene = test::scene(kShotScene);
  Simulation shot;
  Measurement m;
  Comparison c;
  double tCushion = 0.0;
  ReportInput in() const {
    ReportInput r;
    r.model = &scene.model;
    r.shot = &shot;
    r.measurement = &m;
    r.comparison = &c;
    return r;
  }
};

Case divergingCase(double dt = 0.02) {
  Case k;
  k.shot = test::run(k.scene);
  for (const Event& e : k.shot.events)
    if (e.type == EventType::BallCushion && e.ball == 0) {
      k.tCushion = e.t;
      break;
    }
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.0005);
  for (size_t i = 0; i < k.shot.ids.size(); ++i) {
    Track tr;
    tr.ball = k.shot.ids[i];
    for (double t = k.shot.startTime(); t <= k.shot.restTime + 0.2; t += dt) {
      Vec2 p = k.shot.stateAt(k.scene.model, int(i), t).p + Vec2(noise(rng), noise(rng));
      if (i == 0 && t > k.tCushion) p += 0.08 * (t - k.tCushion) * Vec2(0.6, 0.8);
      tr.samples.push_back({t, p});
    }
    k.m.tracks.push_back(tr);
  }
  k.c = compareShot(k.scene.model, k.shot, k.m);
  return k;
}

bool same(const render::Rgba& a, const render::Rgba& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
}  // namespace

TEST_CASE("paths.png: measured samples as dots, simulated as lines, error ticks, an inset on the divergence",
          "[render]") {
  const Case k = divergingCase();
  REQUIRE(k.c.firstDivergence);
  REQUIRE(k.c.firstDivergence->ball == 0);
  const PathsFigure f = pathsFigure(k.in());
  const render::Rgba white = render::pathColour("white", 0);
  const BallErrors& be = k.c.balls[0];
  REQUIRE(be.ball == "white");
  // an open ring per measured sample a ring spacing from the last one drawn (every sample of a
  // moving ball at 50 Hz), in the ball's colour, much wider than its simulated line
  size_t dots = 0;
  float dotSize = 0;
  for (const render::Marker& mk : f.main.markers)
    if (mk.shape == render::MarkerShape::Ring && same(mk.fill, white)) ++dots, dotSize = mk.size;
  const size_t drawn = thinnedSamples(k.m.tracks[0], f.sampleSpacing).size();
  CHECK(dots >= drawn);
  CHECK(dots <= drawn + 16);  // and the sample of each error tick
  CHECK(drawn >= 50);                              // the path is drawn all along
  CHECK(drawn < k.m.tracks[0].samples.size());     // where the ball is slow, thinned
  CHECK(f.sampleSpacing > 0.01);
  CHECK(f.sampleSpacing < 0.05);
  size_t solid = 0, dashed = 0;
  float simWidth = 0;
  for (const render::Polyline& l : f.main.lines)
    if (same(l.stroke.colour, white) && l.points.size() > 10)
      (l.stroke.dash > 0 ? dashed : solid) += 1, simWidth = l.stroke.width;
  CHECK(solid == 1);
  CHECK(dashed == 0);
  CHECK(dotSize >= 2.5f * simWidth);
  // error ticks: each joins a measured sample to the simulated position at the same time, at
  // most ~14 per ball, and only where the error is above the noise floor
  // (a tick longer than the cap is cut there, towards the simulated position)
  int ticks = 0;
  for (const render::Polyline& l : f.main.lines) {
    if (l.points.size() != 2) continue;
    for (size_t i = 0; i < be.t.size(); ++i) {
      const Vec2 meas = k.m.tracks[0].positionAt(be.t[i]);
      if ((l.points[0] - meas).norm() > 1e-12) continue;
      const Vec2 d = l.points[1] - l.points[0];
      if (std::abs(d.x() * (be.sim[i] - meas).y() - d.y() * (be.sim[i] - meas).x()) > 1e-9 * be.err[i]) continue;
      ++ticks;
      CHECK(d.norm() == Approx(std::min(be.err[i], f.tickCap)).epsilon(1e-9));
      CHECK(be.err[i] > k.c.noiseFloor);
    }
  }
  CHECK(ticks >= 5);
  CHECK(ticks <= 16);
  CHECK(f.tickStep >= 0.5);
  // start positions faded
  REQUIRE(f.main.balls.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK(f.main.balls[i].colour.a == Approx(render::kGhostAlpha));
    CHECK((f.main.balls[i].p - k.scene.initial.balls[i].p).norm() < 1e-12);
  }
  // the legend says what dots, lines, ticks and faded discs are
  auto has = [&](const render::DrawList& dl, const std::string& s) {
    for (const render::Label& l : dl.labels)
      if (l.text.find(s) != std::string::npos) return true;
    return false;
  };
  CHECK(has(f.main, "white measured (rings"));
  CHECK(has(f.main, "arrow head"));
  CHECK(has(f.main, "white simulated"));
  CHECK(has(f.main, "error tick"));
  CHECK(has(f.main, "faded disc: start position"));
  // the inset: around where the error passed the threshold, framed, titled, with a scale
  REQUIRE(f.zoom);
  const Vec2 q = k.m.tracks[0].positionAt(k.c.firstDivergence->t);
  CHECK(q.x() > f.zoom->lo.x());
  CHECK(q.x() < f.zoom->hi.x());
  CHECK(q.y() > f.zoom->lo.y());
  CHECK(q.y() < f.zoom->hi.y());
  CHECK(f.zoom->hi.x() - f.zoom->lo.x() < 0.7);
  CHECK(has(f.main, "zoom \u00d7"));
  bool scale = false;
  for (const render::Label& l : f.inset.labels)
    scale |=
        l.text.size() > 2 && (l.text.substr(l.text.size() - 2) == " m" || l.text.substr(l.text.size() - 3) == " cm");
  CHECK(scale);
  bool frame = false;
  for (const render::Polyline& l : f.inset.overlayLines) frame |= l.points.size() == 5;
  CHECK(frame);
  // the inset lies in the picture, beneath the table
  CHECK(f.insetX + f.insetCamera.width <= f.camera.width);
  CHECK(f.insetY + f.insetCamera.height <= f.camera.height);
}

TEST_CASE("paths.png pixels: a measured dot where the sample is, the inset's frame and its dots", "[render][gl]") {
  const Case k = divergingCase();
  const PathsFigure f = pathsFigure(k.in());
  static render::Renderer r;
  const render::Image img = drawPathsFigure(r, f);
  REQUIRE(img.width == f.camera.width);
  // a late white sample drawn, several cm off the simulated line: its ring is white on the
  // cloth, and its hole shows the cloth (a line or a ring beneath would show through)
  const BallErrors& be = k.c.balls[0];
  const Track& tr = k.m.tracks[0];
  int checked = 0;
  for (size_t i : thinnedSamples(tr, f.sampleSpacing)) {
    if (checked == 5) break;
    const Vec2 p = tr.samples[i].p;
    if ((tr.samples[i].p - be.sim[i]).norm() < 0.04) continue;
    const Vec2 px = f.camera.project(Vec3(p.x(), p.y(), 0.0));
    INFO("sample at t = " << tr.samples[i].t);
    int white = 0;
    for (const Vec2& d : {Vec2(3.5, 0), Vec2(-3.5, 0), Vec2(0, 3.5), Vec2(0, -3.5)}) {
      const uint8_t* c = img.at(int(std::lround(px.x() + d.x())), int(std::lround(px.y() + d.y())));
      white += std::min({c[0], c[1], c[2]}) > 200;
    }
    CHECK(white >= 3);
    const uint8_t* hole = img.at(int(std::lround(px.x())), int(std::lround(px.y())));
    CHECK(std::min({hole[0], hole[1], hole[2]}) < 200);
    ++checked;
  }
  CHECK(checked == 5);
  // the inset's frame is dark along its left edge, and white dots or line show inside it
  REQUIRE(f.zoom);
  int dark = 0, bright = 0;
  for (int j = f.insetY + 10; j < f.insetY + f.insetCamera.height - 10; ++j) {
    const uint8_t* c = img.at(f.insetX + 1, j);
    dark += c[0] < 60 && c[1] < 60 && c[2] < 60;
    for (int i = f.insetX + 10; i < f.insetX + f.insetCamera.width - 10; ++i) {
      const uint8_t* d = img.at(i, j);
      bright += std::min({d[0], d[1], d[2]}) > 220;
    }
  }
  CHECK(dark == f.insetCamera.height - 20);
  CHECK(bright > 200);
}

TEST_CASE("paths.png at 6000 frames/s: the rings stay apart, so the simulated line shows between them", "[render]") {
  const Case sparse = divergingCase(0.02), dense = divergingCase(1.0 / 6000.0);
  const PathsFigure fs = pathsFigure(sparse.in()), fd = pathsFigure(dense.in());
  const render::Rgba white = render::pathColour("white", 0);
  auto rings = [&](const render::DrawList& dl) {
    std::vector<Vec2> out;
    for (const render::Marker& mk : dl.markers)
      if (mk.shape == render::MarkerShape::Ring && same(mk.fill, white)) out.push_back(mk.p);
    return out;
  };
  const std::vector<Vec2> rs = rings(fs.main), rd = rings(fd.main);
  INFO("rings at 50 Hz: " << rs.size() << ", at 6000 Hz: " << rd.size() << " of "
                          << dense.m.tracks[0].samples.size() << " samples");
  CHECK(dense.m.tracks[0].samples.size() > 100 * rd.size() / 2);
  CHECK(rd.size() < 2 * rs.size() + 20);  // about as many rings as at a tracker's rate
  // the thinned rings are a spacing apart along the track (the ticks' own samples aside)
  const std::vector<size_t> kept = thinnedSamples(dense.m.tracks[0], fd.sampleSpacing);
  for (size_t j = 1; j + 1 < kept.size(); ++j)
    CHECK((dense.m.tracks[0].samples[kept[j]].p - dense.m.tracks[0].samples[kept[j - 1]].p).norm() >=
          fd.sampleSpacing - 1e-12);
  // the inset is thinned too: no more rings than its own spacing allows
  size_t insetRings = 0;
  for (const render::Marker& mk : fd.inset.markers) insetRings += mk.shape == render::MarkerShape::Ring;
  CHECK(insetRings < 3000);
  // and the error figure keeps a bounded envelope of each ball's error
  const plot::Figure ef = errorFigure(dense.c);
  for (const plot::Series& ser : ef.series) CHECK(ser.x.size() <= 2 * 700 + 200);
}

TEST_CASE("error ticks longer than the cap end in an arrow head at the cap", "[render]") {
  const Case k = divergingCase();
  const PathsFigure f = pathsFigure(k.in());
  REQUIRE(f.tickCap > 0.0);
  int capped = 0;
  for (size_t j = 0; j + 1 < f.main.lines.size(); ++j) {
    const render::Polyline& l = f.main.lines[j];
    if (l.points.size() != 2 || !same(l.stroke.colour, render::Rgba::hex(0x000000))) continue;
    if (std::abs((l.points[1] - l.points[0]).norm() - f.tickCap) > 1e-9) continue;
    ++capped;
    const render::Polyline& head = f.main.lines[j + 1];
    REQUIRE(head.points.size() == 3);
    CHECK((head.points[1] - l.points[1]).norm() < 1e-12);
  }
  // the drifting white ball misses by more than the cap late in the shot
  double worst = 0.0;
  for (double e : k.c.balls[0].err) worst = std::max(worst, e);
  if (worst > 2.0 * f.tickCap) CHECK(capped >= 1);
}

TEST_CASE("the error figure spans the data and labels the blamed event once", "[plot]") {
  Comparison c = comparison();
  // the divergence blamed on an event the data alone have: its own label, not a second one
  c.firstDivergence->event = "white hits yellow";
  c.firstDivergence->eventTime = 0.5;
  c.firstDivergence->match = -1;
  for (BallErrors& b : c.balls)
    for (double& t : b.t) t += 5.0;  // data from 5 s on
  for (EventMatch& e : c.events) {
    if (e.measured) e.measured->t += 5.0;
    if (e.simulated) e.simulated->t += 5.0;
  }
  c.firstDivergence->eventTime += 5.0;
  const plot::Figure f = errorFigure(c);
  int mentions = 0;
  for (const plot::RefLine& r : f.refs) mentions += r.label.find("white hits yellow") != std::string::npos;
  CHECK(mentions == 1);
  REQUIRE(std::isfinite(f.x.min));
  CHECK(f.x.min > 4.9);  // not a round 0 before the data
  CHECK(f.x.min <= 5.0);
  CHECK(f.x.max >= 6.5);
}
