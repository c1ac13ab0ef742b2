#include "carom/render/contact_sheet.h"

#include <algorithm>
#include <cmath>

namespace carom::render {

std::vector<double> sheetTimes(const Shot& shot, int count, bool eventTimed) {
  std::vector<double> ts;
  if (count <= 0 || shot.paths.empty()) return ts;
  const double t0 = shot.paths.front().front().t0, t1 = std::max(shot.restTime, t0);
  if (eventTimed) {
    // start, each impact (as many as fit), rest
    std::vector<double> impacts;
    for (const Event& e : shot.events)
      if (e.type == EventType::BallBall || e.type == EventType::BallCushion) impacts.push_back(e.t);
    ts.push_back(t0);
    const int inner = std::max(0, count - 2);
    if (int(impacts.size()) <= inner) {
      ts.insert(ts.end(), impacts.begin(), impacts.end());
    } else {
      for (int k = 0; k < inner; ++k)
        ts.push_back(impacts[size_t(std::lround(double(k) * (impacts.size() - 1) / std::max(1, inner - 1)))]);
    }
    if (count > 1) ts.push_back(t1);
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    // fill up evenly when there were too few impacts
    while (int(ts.size()) < count) {
      size_t best = 0;
      for (size_t k = 1; k + 1 < ts.size(); ++k)
        if (ts[k + 1] - ts[k] > ts[best + 1] - ts[best]) best = k;
      if (ts.size() < 2) break;
      ts.insert(ts.begin() + long(best) + 1, 0.5 * (ts[best] + ts[best + 1]));
    }
    return ts;
  }
  for (int k = 0; k < count; ++k) ts.push_back(count == 1 ? t1 : t0 + (t1 - t0) * k / (count - 1));
  return ts;
}

Image contactSheet(Renderer& r, const Model& model, const Shot& shot, int cueBall,
                   const SheetOptions& opt) {
  const int n = opt.cols * opt.rows;
  const std::vector<double> times = sheetTimes(shot, n, opt.eventTimed);
  const double border = opt.style.table.border();
  const int tw = opt.tileWidth;
  const int th = int(std::lround(tw * (model.table.width + 2 * border) /
                                 (model.table.length + 2 * border)));
  const float lsize = std::max(12.0f, float(tw) / 36.0f);
  ShotStyle st = opt.style;
  st.labelSize = lsize;
  st.pathWidth = std::max(1.6f, float(tw) / 300.0f);
  st.markerSize = std::max(8.0f, float(tw) / 62.0f);
  st.cushionLabels = false;
  st.timestamp = true;
  const Camera cam = topDownCamera(model.table, border, tw, th);

  // states with orientations: sample finely, then take the sample at or just before each time
  const double t0 = shot.paths.empty() ? 0.0 : shot.paths.front().front().t0;
  const double fps = 240.0;
  std::vector<Frame> frames = sampleFrames(model, shot, fps);

  // legend strip under the grid
  const int legendH = int(std::lround(2.6 * lsize * 1.3));
  const int W = opt.cols * tw + (opt.cols + 1) * opt.gutter;
  const int H = opt.rows * th + (opt.rows + 1) * opt.gutter + legendH;
  Image sheet(W, H, 255);
  Image tile;
  for (int k = 0; k < n && k < int(times.size()); ++k) {
    size_t fi = frames.empty() ? 0 : size_t(std::clamp(std::floor((times[size_t(k)] - t0) * fps + 1e-9),
                                                       0.0, double(frames.size() - 1)));
    Frame f = frames.empty() ? Frame{} : frames[fi];
    f.t = times[size_t(k)];
    for (size_t i = 0; i < f.balls.size(); ++i) {
      Quat q = f.balls[i].q;
      f.balls[i] = shot.stateAt(model, int(i), f.t);
      f.balls[i].q = q;
    }
    DrawList dl = frameDrawList(model, shot, f, cueBall, st);
    r.render(dl, cam, tile);
    const int cx = k % opt.cols, cy = k / opt.cols;
    blit(tile, sheet, opt.gutter + cx * (tw + opt.gutter), opt.gutter + cy * (th + opt.gutter));
  }
  // the legend, rendered as its own strip
  DrawList leg;
  leg.clear = Rgba::hex(0xffffff);
  float ls = std::max(13.0f, lsize * 1.2f);
  addLegend(leg, Vec2(opt.gutter + 4, 0.5 * legendH - 0.8 * ls), shot.ids, st, ls, false, W - 2 * opt.gutter);
  Camera lc;
  lc.width = W;
  lc.height = legendH;
  lc.P << 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1;
  Image strip = r.render(leg, lc);
  blit(strip, sheet, 0, H - legendH);
  return sheet;
}

Image shotDiagram(Renderer& r, const Model& model, const Shot& shot, int cueBall, int width,
                  const std::string& caption, const ShotStyle& style) {
  ShotStyle st = style;
  const double scale = width / 1600.0;
  st.pathWidth = float(std::max(2.0, 3.0 * scale));
  st.markerSize = float(std::max(10.0, 15.0 * scale));
  st.labelSize = float(std::max(12.0, 19.0 * scale));
  st.dash = float(11.0 * scale), st.gap = float(7.0 * scale);
  st.timestamp = false;
  st.legendRest = true;
  const double border = st.table.border();
  const int margin = int(std::lround(16 * scale));
  const int tableH = int(std::lround((width - 2 * margin) * (model.table.width + 2 * border) /
                                     (model.table.length + 2 * border)));
  const float ls = float(std::max(12.0, 18.0 * scale));
  const int legendH = int(std::lround(2.2 * ls));
  const int captionH = caption.empty() ? 0 : int(std::lround(1.9 * ls));
  const int H = margin + tableH + legendH + captionH + margin / 2;
  Camera cam = topDownCamera(model.table, border, width, H, margin, margin, width - 2 * margin, tableH);
  DrawList dl = diagramDrawList(model, shot, cueBall, st);
  addLegend(dl, Vec2(margin + 2, margin + tableH + 0.35 * ls), shot.ids, st, ls, false,
            width - 2 * margin);
  if (!caption.empty()) {
    Label l;
    l.text = caption;
    l.space = Space::Pixel;
    l.p = Vec2(margin + 2, margin + tableH + legendH + 0.8 * ls);
    l.size = ls;
    l.colour = Rgba::hex(0x333333);
    l.vAlign = Align::Centre;
    dl.add(l);
  }
  return r.render(dl, cam);
}

}  // namespace carom::render
