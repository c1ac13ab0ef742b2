// Draw lists of shots. Paths come from the evolver's exact segments: each segment has one
// phase, so a path splits into sliding (dashed) and rolling (solid) runs exactly at the
// slide-to-roll events, and bounces keep their sharp corners at the contact points.
#include "carom/render/shot_drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/physics/three_cushion.h"

namespace carom::render {
namespace {
const unsigned kOkabeIto[] = {0x56b4e9, 0xe69f00, 0x009e73, 0xcc79a7, 0x0072b2, 0xf0e442,
                              0xd55e00, 0x000000};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

bool dashedPhase(Phase p) { return p == Phase::Sliding; }

Stroke pathStroke(const ShotStyle& st, const Rgba& col, bool dashed) {
  Stroke s;
  s.colour = col;
  s.width = st.pathWidth;
  s.dash = dashed ? st.dash : 0.0f;
  s.gap = dashed ? st.gap : 0.0f;
  s.halo = st.pathHalo;
  s.haloWidth = st.pathHaloWidth;
  return s;
}

int indexOf(const std::vector<std::string>& ids, const std::string& id) {
  auto it = std::find(ids.begin(), ids.end(), id);
  return it == ids.end() ? -1 : int(it - ids.begin());
}
}  // namespace

Rgba ballColour(const std::string& id) {
  if (id == "white") return Rgba::hex(0xf4f1e8);
  if (id == "yellow") return Rgba::hex(0xf2c919);
  if (id == "red") return Rgba::hex(0xc8201e);
  return Rgba::hex(0x9a9a9a);
}

Rgba ballMarkColour(const std::string& id) {
  if (id == "white") return Rgba::hex(0xc8201e);
  if (id == "yellow") return Rgba::hex(0x1d2b4f);
  if (id == "red") return Rgba::hex(0xf4f1e8);
  return Rgba::hex(0x202020);
}

Rgba pathColour(const std::string& id, int index) {
  if (id == "white") return Rgba::hex(0xffffff);
  if (id == "yellow") return Rgba::hex(0xf0e442);
  if (id == "red") return Rgba::hex(0xd55e00);
  return Rgba::hex(kOkabeIto[size_t(std::max(index, 0)) % 6]);
}

DrawList tableDrawList(const Model& model, const TableStyle& style) {
  DrawList dl;
  TableDraw t;
  t.table = model.table;
  t.noseHeight = model.ball.R + model.params.eps;
  t.style = style;
  dl.table = t;
  dl.clear = Rgba::hex(0x1e2124);
  return dl;
}

void addBalls(DrawList& dl, const Model& model, const std::vector<std::string>& ids,
              const std::vector<BallState>& balls, float alpha) {
  for (size_t i = 0; i < balls.size() && i < ids.size(); ++i) {
    BallDraw b;
    b.p = balls[i].p;
    b.q = balls[i].q;
    b.R = model.ball.R;
    b.colour = ballColour(ids[i]).withAlpha(alpha);
    b.markColour = ballMarkColour(ids[i]).withAlpha(alpha < 1 ? 0.0f : 1.0f);
    b.outline = alpha < 1;
    dl.add(b);
  }
}

void addShotPaths(DrawList& dl, const Model& model, const Shot& shot, double t1,
                  const ShotStyle& st) {
  if (!st.paths) return;
  for (size_t i = 0; i < shot.paths.size(); ++i) {
    const auto& segs = shot.paths[i];
    const Rgba col = pathColour(shot.ids[i], int(i));
    Polyline run;
    bool runDashed = false;
    auto flush = [&] {
      if (run.points.size() >= 2) dl.add(run);
      run.points.clear();
    };
    for (size_t k = 0; k < segs.size(); ++k) {
      const Segment& sg = segs[k];
      if (sg.t0 >= t1) break;
      const double tEnd = std::min(t1, k + 1 < segs.size() ? segs[k + 1].t0 : shot.restTime);
      const Phase ph = sg.s.phase;
      if (ph == Phase::Stationary || ph == Phase::Spinning || tEnd <= sg.t0) continue;
      const bool dashed = dashedPhase(ph);
      if (run.points.empty() || dashed != runDashed) {
        Vec2 join = run.points.empty() ? sg.s.p : run.points.back();
        flush();
        run.stroke = pathStroke(st, col, dashed);
        run.points.push_back(join);
        runDashed = dashed;
      }
      // points at most pathStep apart (the speed only falls within a segment)
      const double len = sg.s.v.norm() * (tEnd - sg.t0);
      const int n = std::clamp(int(std::ceil(len / st.pathStep)), 1, 4000);
      for (int s = 1; s <= n; ++s)
        run.points.push_back(shot.stateAt(model, int(i), sg.t0 + (tEnd - sg.t0) * s / n).p);
    }
    flush();
  }
}

void addSampledPaths(DrawList& dl, const std::vector<std::string>& ids,
                     const std::vector<Frame>& frames, size_t upTo, const ShotStyle& st) {
  if (!st.paths || frames.empty()) return;
  upTo = std::min(upTo, frames.size() - 1);
  for (size_t i = 0; i < ids.size(); ++i) {
    const Rgba col = pathColour(ids[i], int(i));
    Polyline run;
    bool runDashed = false;
    for (size_t k = 1; k <= upTo; ++k) {
      if (i >= frames[k].balls.size()) break;
      const BallState& a = frames[k - 1].balls[i];
      const BallState& b = frames[k].balls[i];
      if ((b.p - a.p).norm() < 1e-9) continue;
      const bool dashed = dashedPhase(a.phase);
      if (run.points.empty() || dashed != runDashed) {
        if (run.points.size() >= 2) dl.add(run);
        run.points.assign(1, a.p);
        run.stroke = pathStroke(st, col, dashed);
        runDashed = dashed;
      }
      run.points.push_back(b.p);
    }
    if (run.points.size() >= 2) dl.add(run);
  }
}

void addEventMarkers(DrawList& dl, const Model& model, const Shot& shot, double t1, int cueBall,
                     const ShotStyle& st) {
  if (!st.events) return;
  const Rgba dark = Rgba::hex(0x0b1a2a, 0.9f);
  int cushionCount = 0;
  for (const Event& e : shot.events) {
    if (e.t > t1) break;
    if (e.type != EventType::BallCushion && e.type != EventType::BallBall) continue;
    if (e.ball < 0 || size_t(e.ball) >= shot.ids.size()) continue;
    Marker m;
    m.p = e.p;
    m.size = st.markerSize;
    m.fill = pathColour(shot.ids[size_t(e.ball)], e.ball);
    m.outline = dark;
    m.outlineWidth = 1.2f;
    Label l;
    l.size = st.labelSize;
    l.colour = Rgba::hex(0xffffff);
    l.halo = Rgba::hex(0x0b1a2a, 0.85f);
    l.hAlign = Align::Centre;
    l.vAlign = Align::Centre;
    std::string text;
    if (e.type == EventType::BallCushion) {
      m.shape = MarkerShape::Ring;
      // the label sits inside the table, away from the cushion
      l.p = e.p - 0.075 * cushionNormal(e.cushion);
      if (e.ball == cueBall) {
        ++cushionCount;
        if (st.cushionLabels) text = fmt("%.1f", e.diamond);
      }
    } else {
      m.shape = MarkerShape::Diamond;
      m.size = st.markerSize * 1.15f;
      const int o = e.other;
      Vec2 away = Vec2(0, 1);
      if (o >= 0) {
        BallState so = shot.stateAt(model, o, e.t);
        if ((e.p - so.p).norm() > 1e-9) away = (e.p - so.p).normalized();
      }
      l.p = e.p + 0.07 * away;
    }
    if (st.timeLabels) text += (text.empty() ? "" : "  ") + fmt("%.2f s", e.t - shot.events.front().t);
    dl.add(m);
    if (!text.empty()) {
      l.text = text;
      dl.add(l);
    }
  }
  (void)cushionCount;
}

namespace {
void addTimestamp(DrawList& dl, const Model& model, double t, const ShotStyle& st) {
  if (!st.timestamp) return;
  Label l;
  l.text = fmt("t = %.3f s", t);
  l.p = Vec2(-0.5 * st.table.border() + 0.02, model.table.width + 0.5 * st.table.border());
  l.hAlign = Align::Start;
  l.vAlign = Align::Centre;
  l.size = st.labelSize * 1.15f;
  l.colour = Rgba::hex(0xffffff);
  l.halo = Rgba::hex(0x000000, 0.6f);
  dl.add(l);
}
}  // namespace

DrawList frameDrawList(const Model& model, const Shot& shot, const Frame& frame, int cueBall,
                       const ShotStyle& st) {
  DrawList dl = tableDrawList(model, st.table);
  addShotPaths(dl, model, shot, frame.t, st);
  addEventMarkers(dl, model, shot, frame.t, cueBall, st);
  addBalls(dl, model, shot.ids, frame.balls);
  const double t0 = shot.events.empty() ? 0.0 : shot.events.front().t;
  addTimestamp(dl, model, frame.t - t0, st);
  return dl;
}

DrawList diagramDrawList(const Model& model, const Shot& shot, int cueBall, const ShotStyle& st) {
  DrawList dl = tableDrawList(model, st.table);
  dl.clear = Rgba::hex(0xffffff);
  std::vector<BallState> start, rest;
  for (const auto& segs : shot.paths) start.push_back(segs.front().s);
  addBalls(dl, model, shot.ids, start, 0.5f);
  addShotPaths(dl, model, shot, shot.restTime, st);
  addEventMarkers(dl, model, shot, shot.restTime, cueBall, st);
  addBalls(dl, model, shot.ids, shot.final.balls);
  return dl;
}

double addLegend(DrawList& dl, const Vec2& topLeft, const std::vector<std::string>& ids,
                 const ShotStyle& st, float size, bool darkBg, double maxWidth) {
  const Rgba text = darkBg ? Rgba::hex(0xffffff) : Rgba::hex(0x1a1a1a);
  const Rgba swatchBg = Rgba::hex(0x2a6cb0);
  (void)swatchBg;
  const double sw = 2.4 * size, gapItem = 1.4 * size, lineH = 1.6 * size;
  double x = topLeft.x(), y = topLeft.y() + 0.5 * lineH;
  auto place = [&](double w) {
    if (x > topLeft.x() && x + w > topLeft.x() + maxWidth) x = topLeft.x(), y += lineH;
  };
  auto label = [&](const std::string& s) {
    Label l;
    l.text = s;
    l.p = Vec2(x, y);
    l.space = Space::Pixel;
    l.size = size;
    l.colour = text;
    l.vAlign = Align::Centre;
    dl.add(l);
    x += textWidth(s, size) + gapItem;
  };
  // path colours need a dark ground to show: the swatch is a small piece of cloth
  auto swatch = [&](double w) {
    Polyline bg;
    bg.space = Space::Pixel;
    bg.points = {Vec2(x - 3, y), Vec2(x + w + 3, y)};
    bg.stroke.colour = st.table.cloth;
    bg.stroke.width = float(1.1 * size);
    dl.overlayLines.push_back(bg);
  };
  auto lineEntry = [&](const Rgba& col, bool dashed, const std::string& s) {
    place(sw + 0.4 * size + textWidth(s, size));
    swatch(sw);
    Polyline p;
    p.space = Space::Pixel;
    p.points = {Vec2(x, y), Vec2(x + sw, y)};
    p.stroke = pathStroke(st, col, dashed);
    dl.overlayLines.push_back(p);
    x += sw + 0.5 * size;
    label(s);
  };
  auto markerEntry = [&](MarkerShape shape, const std::string& s) {
    place(1.6 * size + textWidth(s, size));
    swatch(1.1 * size);
    Marker m;
    m.space = Space::Pixel;
    m.p = Vec2(x + 0.55 * size, y);
    m.shape = shape;
    m.size = st.markerSize * (shape == MarkerShape::Diamond ? 1.15f : 1.0f);
    m.fill = Rgba::hex(0xffffff);
    m.outline = Rgba::hex(0x0b1a2a, 0.9f);
    m.outlineWidth = 1.2f;
    dl.overlayMarkers.push_back(m);
    x += 1.1 * size + 0.5 * size;
    label(s);
  };
  for (size_t i = 0; i < ids.size(); ++i) lineEntry(pathColour(ids[i], int(i)), false, ids[i]);
  lineEntry(Rgba::hex(0xffffff), false, "rolling");
  lineEntry(Rgba::hex(0xffffff), true, "sliding");
  markerEntry(MarkerShape::Ring, "cushion contact");
  markerEntry(MarkerShape::Diamond, "ball-ball contact");
  (void)indexOf;
  return y + 0.5 * lineH - topLeft.y();
}

}  // namespace carom::render
