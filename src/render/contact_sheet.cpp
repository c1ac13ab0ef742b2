#include "carom/render/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "carom/core/format.h"
#include "carom/physics/three_cushion.h"
#include "carom/render/label_placement.h"
#include "carom/render/scale_bar.h"

namespace carom::render {
namespace {
bool isImpact(EventType t) { return t == EventType::BallBall || t == EventType::BallCushion; }
bool isPhaseChange(EventType t) {
  return t == EventType::SlideToRoll || t == EventType::RollToSpin || t == EventType::SpinStop || t == EventType::Stop;
}

// a time stamp and the captions of the events at that instant
std::string tileLabel(double t, const std::vector<std::string>& what) {
  std::string s = fmt("t = %.2f s", t);
  for (size_t k = 0; k < what.size(); ++k) s += (k == 0 ? "  " : ", ") + what[k];
  return s;
}
}  // namespace

std::string eventCaption(const Simulation& shot, const Event& e) {
  auto id = [&](int b) { return b >= 0 && size_t(b) < shot.ids.size() ? shot.ids[size_t(b)] : std::string("?"); };
  switch (e.type) {
    case EventType::Strike: return "strike (" + id(e.ball) + ")";
    case EventType::BallCushion: return id(e.ball) + " - " + cushionName(e.cushion) + " cushion";
    case EventType::BallBall: return id(e.ball) + " hits " + id(e.other);
    case EventType::SlideToRoll: return id(e.ball) + " slide \u2192 roll";
    case EventType::RollToSpin: return id(e.ball) + " roll \u2192 spin";
    case EventType::SpinStop: return id(e.ball) + " stops spinning";
    case EventType::Stop: return id(e.ball) + " stops";
  }
  return eventTypeName(e.type);
}

std::vector<SheetTile> sheetTiles(const Simulation& shot, int count, bool eventTimed, bool phaseEvents) {
  std::vector<SheetTile> tiles;
  if (count <= 0 || shot.paths.empty()) return tiles;
  const double t0 = shot.paths.front().front().t0, t1 = std::max(shot.restTime, t0);
  if (!eventTimed) {
    for (int k = 0; k < count; ++k) {
      const double t = count == 1 ? t1 : t0 + (t1 - t0) * k / (count - 1);
      tiles.push_back({t, fmt("t = %.3f s", t - t0), {}, {}});
    }
    return tiles;
  }
  // the strike and the impacts (and the phase changes when asked), one tile per instant
  std::vector<SheetTile> all;
  std::vector<std::string> what;
  for (const Event& e : shot.events) {
    if (!(e.type == EventType::Strike || isImpact(e.type) || (phaseEvents && isPhaseChange(e.type)))) continue;
    if (all.empty() || e.t > all.back().t + 1e-9) {
      if (!all.empty()) all.back().label = tileLabel(all.back().t - t0, what);
      all.push_back({e.t, "", {}, {}});
      what.clear();
    }
    all.back().kinds.push_back(e.type);
    all.back().where.push_back(e.p);
    what.push_back(eventCaption(shot, e));
  }
  if (all.empty()) return tiles;
  all.back().label = tileLabel(all.back().t - t0, what);
  if (int(all.size()) <= count) return all;
  // more events than tiles: the strike and the impacts first, then the phase changes; within
  // each an even choice (the first and the last included)
  std::vector<SheetTile> impacts, phases;
  for (SheetTile& tl : all) {
    const bool impact = std::any_of(tl.kinds.begin(), tl.kinds.end(), [](EventType k) { return !isPhaseChange(k); });
    (impact ? impacts : phases).push_back(std::move(tl));
  }
  auto choose = [&](const std::vector<SheetTile>& from, int n) {
    if (n >= int(from.size())) {
      tiles.insert(tiles.end(), from.begin(), from.end());
      return;
    }
    for (int k = 0; k < n; ++k)
      tiles.push_back(from[size_t(std::lround(double(k) * double(from.size() - 1) / std::max(1, n - 1)))]);
  };
  choose(impacts, count);
  choose(phases, count - int(tiles.size()));
  std::sort(tiles.begin(), tiles.end(), [](const SheetTile& a, const SheetTile& b) { return a.t < b.t; });
  return tiles;
}

Image contactSheet(Renderer& r, const Model& model, const Simulation& shot, int cueBall, const SheetOptions& opt) {
  const std::vector<SheetTile> tiles = sheetTiles(shot, opt.cols * opt.rows, opt.eventTimed, opt.phaseEvents);
  const int n = int(tiles.size());
  const int rows = std::max(1, (n + opt.cols - 1) / opt.cols);
  const double border = opt.style.table.border();
  const int tw = opt.tileWidth;
  const int th = int(std::lround(tw * (model.table.width + 2 * border) / (model.table.length + 2 * border)));
  const float lsize = std::max(12.0f, float(tw) / 36.0f);
  ShotStyle st = opt.style;
  st.labelSize = lsize;
  st.pathWidth = std::max(1.6f, float(tw) / 300.0f);
  st.markerSize = std::max(8.0f, float(tw) / 62.0f);
  st.cushionLabels = false;
  st.timestamp = false;  // the caption above the tile says the time
  // a tile is its caption on the page above the table
  const float capSize = std::max(13.0f, lsize * 1.1f);
  const int capH = int(std::lround(1.6 * capSize));
  const int cellH = capH + th;
  const Camera cam = topDownCamera(model.table, border, tw, cellH, 0, capH, tw, th);

  // states with orientations: sample finely, then take the sample at or just before each time
  const double t0 = shot.paths.empty() ? 0.0 : shot.paths.front().front().t0;
  const double fps = 240.0;
  std::vector<Frame> frames = sampleFrames(model, shot, fps);

  // legend strip under the grid
  const int legendH = int(std::lround(2.6 * lsize * 1.3));
  const int W = opt.cols * tw + (opt.cols + 1) * opt.gutter;
  const int H = rows * cellH + (rows + 1) * opt.gutter + legendH;
  Image sheet(W, H, 255);
  Image tile;
  for (int k = 0; k < n; ++k) {
    const SheetTile& tl = tiles[size_t(k)];
    size_t fi =
        frames.empty() ? 0 : size_t(std::clamp(std::floor((tl.t - t0) * fps + 1e-9), 0.0, double(frames.size() - 1)));
    Frame f = frames.empty() ? Frame{} : frames[fi];
    f.t = tl.t;
    for (size_t i = 0; i < f.balls.size(); ++i) {
      Quat q = f.balls[i].q;
      f.balls[i] = shot.stateAt(model, int(i), f.t);
      f.balls[i].q = q;
    }
    DrawList dl = frameDrawList(model, shot, f, cueBall, st);
    dl.clear = Rgba::hex(0xffffff);
    Label cap;
    cap.text = tl.label;
    cap.space = Space::Pixel;
    cap.p = Vec2(2, 0.5 * capH);
    // a long caption (several events at one instant) shrinks to the tile's width
    cap.size = float(std::min(double(capSize), capSize * (tw - 6) / std::max(1.0, textWidth(tl.label, capSize))));
    cap.colour = Rgba::hex(0x1a1a1a);
    cap.vAlign = Align::Centre;
    dl.add(cap);
    for (const Vec2& p : tl.where) {
      Marker ring = makeMarker(MarkerShape::Ring, p, std::max(16.0f, 2.4f * st.markerSize), Rgba::hex(0xff2bd6));
      ring.z = model.ball.R;
      dl.overlayMarkers.push_back(ring);
    }
    r.render(dl, cam, tile);
    const int cx = k % opt.cols, cy = k / opt.cols;
    blit(tile, sheet, opt.gutter + cx * (tw + opt.gutter), opt.gutter + cy * (cellH + opt.gutter));
  }
  // the legend, rendered as its own strip
  DrawList leg;
  leg.clear = Rgba::hex(0xffffff);
  float ls = std::max(13.0f, lsize * 1.2f);
  st.legendEventRing = opt.eventTimed;
  addLegend(leg, Vec2(opt.gutter + 4, 0.5 * legendH - 0.8 * ls), shot.ids, st, ls, false, W - 2 * opt.gutter);
  Camera lc;
  lc.width = W;
  lc.height = legendH;
  lc.P << 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1;
  Image strip = r.render(leg, lc);
  blit(strip, sheet, 0, H - legendH);
  return sheet;
}

DiagramFigure diagramFigure(const Model& model, const Simulation& shot, int cueBall, int width,
                            const std::string& caption, const ShotStyle& style) {
  ShotStyle st = style;
  const double scale = width / 1600.0;
  st.pathWidth = float(std::max(2.0, 3.0 * scale));
  st.markerSize = float(std::max(10.0, 15.0 * scale));
  st.labelSize = float(std::max(12.0, 19.0 * scale));
  st.dash = float(11.0 * scale), st.gap = float(7.0 * scale);
  st.timestamp = false;
  st.legendPositions = true;
  const double border = st.table.border();
  const int margin = int(std::lround(16 * scale));
  const int tableH =
      int(std::lround((width - 2 * margin) * (model.table.width + 2 * border) / (model.table.length + 2 * border)));
  const float ls = float(std::max(12.0, 18.0 * scale));
  // the legend may take two rows on a narrow picture: measure it on a scratch list first
  DrawList probe;
  const double legendH = addLegend(probe, Vec2(margin + 2, 0), shot.ids, st, ls, false, width - 2 * margin) + 0.5 * ls;
  const int captionH = int(std::lround(2.4 * ls));  // caption and scale bar
  const int H = margin + tableH + int(std::lround(legendH)) + captionH + margin / 2;
  Camera cam = topDownCamera(model.table, border, width, H, margin, margin, width - 2 * margin, tableH);
  DrawList dl = diagramDrawList(model, shot, cueBall, st);
  addLegend(dl, Vec2(margin + 2, margin + tableH + 0.35 * ls), shot.ids, st, ls, false, width - 2 * margin);
  const double rowY = margin + tableH + legendH + 0.5 * captionH;
  if (!caption.empty()) {
    Label l;
    l.text = caption;
    l.space = Space::Pixel;
    l.p = Vec2(margin + 2, rowY);
    l.size = ls;
    l.colour = Rgba::hex(0x333333);
    l.vAlign = Align::Centre;
    dl.add(l);
  }
  // a metre scale at the right end of the caption row: at most a quarter of the picture, and
  // clear of the caption
  const Rgba ink = Rgba::hex(0x1a1a1a);
  const double right = width - margin - 0.5 * ls;
  const double captionEnd = caption.empty() ? margin : margin + 2 + textWidth(caption, ls) + 2 * ls;
  const double maxPx = std::min(0.25 * width, right - captionEnd);
  const Vec2 centre(0.5 * model.table.length, 0.5 * model.table.width);
  const double len = niceScaleLength(maxPx / pixelsPerMetre(cam, centre));
  addScaleBar(dl, cam, centre, Vec2(right - len * pixelsPerMetre(cam, centre), rowY + 0.55 * ls), maxPx, ink,
              Rgba{0, 0, 0, 0}, ls);
  // event labels off the paths
  placeLabels(dl, cam);
  return {cam, std::move(dl)};
}

namespace {
// "bottom,right,top" -> "bottom, right, top"
std::string spaced(const std::string& list) {
  std::string out;
  for (char c : list) out += c == ',' ? std::string(", ") : std::string(1, c);
  return out;
}
}  // namespace

std::string shotCaption(const std::string& scenePath, const Model& model, const Simulation& shot, int cueBall) {
  ThreeCushionReading r = readThreeCushion(model, shot, cueBall);
  std::string hit;
  for (int b : r.ballsHit) hit += (hit.empty() ? "" : ", ") + shot.ids[size_t(b)];
  std::string s = std::filesystem::path(scenePath).filename().string() + "  ·  cue ball " + shot.ids[size_t(cueBall)] +
      "  ·  cushions: " + (r.cushions.empty() ? "none" : spaced(r.cushionSequence())) +
      "  ·  hit: " + (hit.empty() ? "none" : hit) + "  ·  " + (r.scored ? "point" : "no point");
  char buf[64];
  std::snprintf(buf, sizeof buf, "  ·  rest at %.2f s", shot.restTime - shot.events.front().t);
  return s + buf;
}

Image shotDiagram(Renderer& r, const Model& model, const Simulation& shot, int cueBall, int width,
                  const std::string& caption, const ShotStyle& style) {
  const DiagramFigure f = diagramFigure(model, shot, cueBall, width, caption, style);
  return r.render(f.list, f.camera);
}

}  // namespace carom::render
