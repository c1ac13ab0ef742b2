// Draw lists of shots. Paths come from the evolver's exact segments: each segment has one
// phase, so a path splits into sliding (dashed) and rolling (solid) runs exactly at the
// slide-to-roll events, and bounces keep their sharp corners at the contact points.
#include "carom/render/shot_drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/core/format.h"
#include "carom/physics/three_cushion.h"

namespace carom::render {
namespace {
const unsigned kOkabeIto[] = {0x56b4e9, 0xe69f00, 0x009e73, 0xcc79a7, 0x0072b2, 0xf0e442, 0xd55e00, 0x000000};

bool dashedPhase(Phase p) { return p == Phase::Sliding; }

LineStyle pathStroke(const ShotStyle& st, const Rgba& col, bool dashed) {
  LineStyle s;
  s.colour = col;
  s.width = st.pathWidth;
  s.dash = dashed ? st.dash : 0.0f;
  s.gap = dashed ? st.gap : 0.0f;
  s.halo = st.pathHalo;
  s.haloWidth = st.pathHaloWidth;
  return s;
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

void addShotPaths(DrawList& dl, const Model& model, const Simulation& shot, double t1, const ShotStyle& st) {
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
      for (int s = 1; s <= n; ++s) run.points.push_back(shot.stateAt(model, int(i), sg.t0 + (tEnd - sg.t0) * s / n).p);
    }
    flush();
  }
}

void addSampledPaths(DrawList& dl, const std::vector<std::string>& ids, const std::vector<Frame>& frames, size_t upTo,
                     const ShotStyle& st) {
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

void addEventMarkers(DrawList& dl, const Model& model, const Simulation& shot, double t1, int cueBall,
                     const ShotStyle& st) {
  if (!st.events) return;
  const Rgba dark = Rgba::hex(0x0b1a2a, 0.9f);
  for (const Event& e : shot.events) {
    if (e.t > t1) break;
    if (e.type != EventType::BallCushion && e.type != EventType::BallBall) continue;
    if (e.ball < 0 || size_t(e.ball) >= shot.ids.size()) continue;
    // the shape (ring or diamond) follows the event type
    Marker m = makeMarker(MarkerShape::Circle, e.p, st.markerSize, pathColour(shot.ids[size_t(e.ball)], e.ball),
                          Space::Table, dark, 1.2f);
    Label l;
    l.size = st.labelSize;
    l.colour = Rgba::hex(0xffffff);
    l.halo = Rgba::hex(0x0b1a2a, 0.85f);
    l.hAlign = Align::Centre;
    l.vAlign = Align::Centre;
    std::string text;
    if (e.type == EventType::BallCushion) {
      m.shape = MarkerShape::Ring;
      // the label sits inside the table, away from the cushion, growing away from it
      l.p = e.p - 0.05 * cushionNormal(e.cushion);
      switch (e.cushion) {
        case Cushion::Bottom: l.vAlign = Align::End; break;
        case Cushion::Top: l.vAlign = Align::Start; break;
        case Cushion::Left: l.hAlign = Align::Start; break;
        case Cushion::Right: l.hAlign = Align::End; break;
      }
      if (e.ball == cueBall && st.cushionLabels) text = fmt("%.1f", e.diamond);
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
    if (st.timeLabels) text += (text.empty() ? "" : "  ") + fmt("%.2f s", e.t - shot.startTime());
    dl.add(m);
    if (!text.empty()) {
      l.text = text;
      l.movable = true;
      dl.add(l);
    }
  }
}

namespace {
// the time since the strike in the image's top-left corner (pixel space, so it sits in the same
// place whatever the camera)
void addTimestamp(DrawList& dl, double t, const ShotStyle& st) {
  if (!st.timestamp) return;
  Label l;
  l.text = fmt("t = %.3f s", t);
  l.space = Space::Pixel;
  const float size = st.labelSize * 1.15f;
  l.p = Vec2(0.7 * size, 0.6 * size);
  l.hAlign = Align::Start;
  l.vAlign = Align::Start;
  l.size = size;
  l.colour = Rgba::hex(0xffffff);
  l.halo = Rgba::hex(0x000000, 0.7f);
  dl.add(l);
}
}  // namespace

DrawList frameDrawList(const Model& model, const Simulation& shot, const Frame& frame, int cueBall,
                       const ShotStyle& st) {
  DrawList dl = tableDrawList(model, st.table);
  addShotPaths(dl, model, shot, frame.t, st);
  addEventMarkers(dl, model, shot, frame.t, cueBall, st);
  addBalls(dl, model, shot.ids, frame.balls);
  addTimestamp(dl, frame.t - shot.startTime(), st);
  return dl;
}

void addMeasuredTracks(DrawList& dl, const Measurement& m, const std::vector<std::string>& ids, double tMeas, double z,
                       const ShotStyle& st) {
  for (const Track& tr : m.tracks) {
    const auto it = std::find(ids.begin(), ids.end(), tr.ball);
    if (it == ids.end() || tr.empty() || tr.t0() > tMeas) continue;
    const Rgba c = pathColour(tr.ball, int(it - ids.begin()));
    // the trail: the samples so far as small dots, one every kTrailSpacing of track (at 600 or
    // 60 000 frames/s every sample would merge into a rope over the simulated path)
    const TrackSample* last = nullptr;
    const TrackSample* drawn = nullptr;
    for (const TrackSample& s : tr.samples) {
      if (s.t > tMeas) break;
      last = &s;
      if (drawn && (s.p - drawn->p).norm() < kTrailSpacing) continue;
      drawn = &s;
      Marker d = makeMarker(MarkerShape::Circle, s.p, std::max(3.0f, 0.3f * st.markerSize), c.withAlpha(0.8f),
                            Space::Table, st.pathHalo, 0.75f);
      d.z = z;
      dl.add(d);
    }
    if (!last) continue;
    // the latest measured position: a ring the size of the ball, drawn over the trail
    Marker ring = makeMarker(MarkerShape::Ring, last->p, std::max(8.0f, st.markerSize), c);
    ring.z = z;
    dl.add(ring);
  }
  addMeasuredLegend(dl, st);
}

void addMeasuredLegend(DrawList& dl, const ShotStyle& st) {
  // along the frame's top edge (on the rail of a top view, on a video frame's edge), right of
  // the timestamp, white on a dark halo so it reads on wood, cloth or video; the symbols in
  // that ink, not in a ball's colour
  const float size = std::max(12.0f, st.labelSize);
  const Rgba ink = Rgba::hex(0xffffff), halo = Rgba::hex(0x000000, 0.85f);
  const float dot = std::max(3.0f, 0.3f * st.markerSize), ringSize = std::max(8.0f, st.markerSize);
  const float stamp = st.labelSize * 1.15f;  // addTimestamp's size
  double x = 0.7 * stamp + textWidth("t = 00.000 s", stamp) + 1.5 * size, y = 1.2 * stamp;
  auto text = [&](const std::string& t) {
    Label l = pixelLabel(t, Vec2(x, y), size, ink, Align::Start, Align::Centre);
    l.halo = halo;
    dl.add(l);
    x += textWidth(t, size) + 1.2 * size;
  };
  for (int k = 0; k < 3; ++k)
    dl.overlayMarkers.push_back(
        makeMarker(MarkerShape::Circle, Vec2(x + k * 1.6 * dot + dot, y), dot, ink, Space::Pixel, halo, 1.0f));
  x += 5.0 * dot + 0.4 * size;
  text("measured (tracked samples)");
  dl.overlayMarkers.push_back(makeMarker(MarkerShape::Ring, Vec2(x + 0.5 * ringSize, y), ringSize, ink, Space::Pixel,
                                         halo, 1.0f));
  x += ringSize + 0.4 * size;
  text("latest measured position");
  Polyline line;
  line.points = {Vec2(x, y), Vec2(x + 2.0 * size, y)};
  line.space = Space::Pixel;
  line.stroke.colour = ink;
  line.stroke.width = std::max(2.0f, st.pathWidth);
  line.stroke.halo = halo;
  line.stroke.haloWidth = 1.0f;
  dl.overlayLines.push_back(line);
  x += 2.0 * size + 0.4 * size;
  text("simulated (balls and paths)");
}

DrawList diagramDrawList(const Model& model, const Simulation& shot, int cueBall, const ShotStyle& st) {
  DrawList dl = tableDrawList(model, st.table);
  dl.clear = Rgba::hex(0xffffff);
  // start positions faded beneath, rest positions solid on top: the last frame of the shot with
  // the ghosts of where it began (the one meaning of a faded disc in every figure)
  std::vector<BallState> start;
  for (const auto& segs : shot.paths) start.push_back(segs.front().s);
  addBalls(dl, model, shot.ids, start, kGhostAlpha);
  addShotPaths(dl, model, shot, shot.restTime, st);
  addEventMarkers(dl, model, shot, shot.restTime, cueBall, st);
  addBalls(dl, model, shot.ids, shot.final.balls);
  return dl;
}

double addLegend(DrawList& dl, const Vec2& topLeft, const std::vector<std::string>& ids, const ShotStyle& st,
                 float size, bool darkBg, double maxWidth) {
  const Rgba text = darkBg ? Rgba::hex(0xffffff) : Rgba::hex(0x1a1a1a);
  // line styles and markers are drawn in the text's ink on the page, so no style sample can be
  // taken for a ball's path colour (a white line on cloth is the white ball, nothing else)
  const Rgba ink = text;
  const Rgba rim = Rgba::hex(0x0b1a2a, 0.9f);
  const double pad = 0.35 * size;     // cloth around a symbol, px
  const double swH = 1.25 * size;     // height of the cloth piece, px
  const double lineLen = 2.6 * size;  // length of a line sample, px
  const double gapText = 0.45 * size, gapItem = 1.3 * size, lineH = 1.75 * size;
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
  // a rounded piece of cloth from x to x + w (light paths vanish on a white page)
  auto swatch = [&](double w) {
    Polyline bg;
    bg.space = Space::Pixel;
    const double r = 0.5 * swH;
    bg.points = {Vec2(x + r, y), Vec2(x + std::max(w - r, r + 0.01), y)};
    bg.stroke.colour = st.table.cloth;
    bg.stroke.width = float(swH);
    dl.overlayLines.push_back(bg);
  };
  auto marker = [&](MarkerShape shape, float msize, const Rgba& fill, const Rgba& outline, double cx) {
    dl.overlayMarkers.push_back(makeMarker(shape, Vec2(cx, y), msize, fill, Space::Pixel, outline, 1.2f));
  };
  // a ball: its path colour on cloth ending in a disc of the ball's own colour
  auto ballEntry = [&](const std::string& id, int index) {
    const double w = lineLen + 2 * pad;
    place(w + gapText + textWidth(id, size));
    swatch(w);
    Polyline p;
    p.space = Space::Pixel;
    p.points = {Vec2(x + pad, y), Vec2(x + pad + lineLen - 0.3 * size, y)};
    p.stroke = pathStroke(st, pathColour(id, index), false);
    dl.overlayLines.push_back(p);
    marker(MarkerShape::Circle, float(0.8 * size), ballColour(id), rim, x + pad + lineLen - 0.3 * size);
    x += w + gapText;
    label(id);
  };
  // a line style in ink on the page
  auto styleEntry = [&](bool dashed, const std::string& s) {
    place(lineLen + gapText + textWidth(s, size));
    Polyline p;
    p.space = Space::Pixel;
    p.points = {Vec2(x, y), Vec2(x + lineLen, y)};
    p.stroke = pathStroke(st, ink, dashed);
    p.stroke.halo = Rgba{0, 0, 0, 0};
    if (dashed) {
      // two whole dashes and a gap, whatever the style's dash length
      p.stroke.dash = float(0.4 * lineLen);
      p.stroke.gap = float(0.2 * lineLen);
    }
    dl.overlayLines.push_back(p);
    x += lineLen + gapText;
    label(s);
  };
  auto markerEntry = [&](MarkerShape shape, float msize, const std::string& s) {
    const double w = std::max(double(swH), double(msize));
    place(w + gapText + textWidth(s, size));
    marker(shape, msize, ink, Rgba{0, 0, 0, 0}, x + 0.5 * w);
    x += w + gapText;
    label(s);
  };
  // a ball position: a ghost or a solid disc of the first ball's colour on cloth
  auto positionEntry = [&](bool ghost, const std::string& s) {
    const double w = std::max(double(swH), 0.95 * swH + 2 * pad);
    place(w + gapText + textWidth(s, size));
    swatch(w);
    const Rgba c = ballColour(ids.empty() ? std::string("white") : ids.front());
    const float d = float(0.95 * swH);
    if (ghost) {
      marker(MarkerShape::Circle, d, c.withAlpha(kGhostAlpha), Rgba{0, 0, 0, 0}, x + 0.5 * w);
      marker(MarkerShape::Ring, d, c, Rgba{0, 0, 0, 0}, x + 0.5 * w);
    } else {
      marker(MarkerShape::Circle, d, c, rim, x + 0.5 * w);
    }
    x += w + gapText;
    label(s);
  };
  for (size_t i = 0; i < ids.size(); ++i) ballEntry(ids[i], int(i));
  styleEntry(false, "rolling (solid)");
  styleEntry(true, "sliding (dashed)");
  markerEntry(MarkerShape::Ring, st.markerSize, "cushion contact");
  markerEntry(MarkerShape::Diamond, st.markerSize * 1.15f, "ball-ball contact");
  if (st.legendEventRing) {
    place(swH + gapText + textWidth("the tile's event", size));
    marker(MarkerShape::Ring, float(swH), Rgba::hex(0xff2bd6), Rgba{0, 0, 0, 0}, x + 0.5 * swH);
    x += swH + gapText;
    label("the tile's event");
  }
  if (st.legendPositions) {
    positionEntry(true, "start (faded)");
    positionEntry(false, "rest");
  }
  auto note = [&](const std::string& s) {
    place(textWidth(s, size));
    label(s);
  };
  if (st.cushionLabels)
    note(st.timeLabels ? "numbers: diamonds, s after the strike" : "numbers: cue-ball contacts in diamonds");
  else if (st.timeLabels) note("numbers: s after the strike");
  return y + 0.5 * lineH - topLeft.y();
}

}  // namespace carom::render
