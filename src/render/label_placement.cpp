// Label placement by trial: every candidate place of a label is a pixel box, tested against the
// drawn things as pixel geometry (stroked polylines as segments widened by half their stroke,
// markers and balls as discs). Candidates are the label's own place, then rings around its
// anchor; the first clear one wins, so a label that already sits clear never moves and the
// result does not depend on anything but the draw list and the camera.
#include "carom/render/label_placement.h"

#include <algorithm>
#include <cmath>

namespace carom::render {
namespace {
constexpr double kPi = 3.14159265358979323846;

// a drawn polyline in pixels, with its bounding box for a quick reject
struct PixelLine {
  std::vector<Vec2> px;
  double half = 0;
  PixelBox bounds;
};

struct Disc {
  Vec2 c;
  double r;
};

struct Obstacles {
  std::vector<PixelLine> lines;
  std::vector<Disc> discs;
  int width = 0, height = 0;
};

Vec2 toPixel(const Camera& cam, const Vec2& p, Space space, double z) {
  return space == Space::Pixel ? p : cam.project(Vec3(p.x(), p.y(), z));
}

void addLine(Obstacles& o, const Camera& cam, const Polyline& l) {
  PixelLine pl;
  pl.half = 0.5 * l.stroke.width + (l.stroke.halo.a > 0 ? l.stroke.haloWidth : 0.0) + 1.0;
  pl.bounds = {1e300, 1e300, -1e300, -1e300};
  for (const Vec2& p : l.points) {
    const Vec2 q = toPixel(cam, p, l.space, l.z);
    if (!std::isfinite(q.x()) || !std::isfinite(q.y())) continue;
    pl.px.push_back(q);
    pl.bounds.x0 = std::min(pl.bounds.x0, q.x()), pl.bounds.x1 = std::max(pl.bounds.x1, q.x());
    pl.bounds.y0 = std::min(pl.bounds.y0, q.y()), pl.bounds.y1 = std::max(pl.bounds.y1, q.y());
  }
  if (pl.px.empty() || l.stroke.colour.a <= 0) return;
  pl.bounds.x0 -= pl.half, pl.bounds.y0 -= pl.half, pl.bounds.x1 += pl.half, pl.bounds.y1 += pl.half;
  o.lines.push_back(std::move(pl));
}

Obstacles obstacles(const DrawList& dl, const Camera& cam) {
  Obstacles o;
  o.width = cam.width, o.height = cam.height;
  for (const Polyline& l : dl.lines) addLine(o, cam, l);
  for (const Polyline& l : dl.overlayLines) addLine(o, cam, l);
  for (const auto* ms : {&dl.markers, &dl.overlayMarkers})
    for (const Marker& m : *ms)
      o.discs.push_back(
          {toPixel(cam, m.p, m.space, m.z), 0.5 * m.size + (m.outline.a > 0 ? m.outlineWidth : 0.0) + 1.0});
  for (const BallDraw& b : dl.balls) {
    const Vec2 c = cam.project(Vec3(b.p.x(), b.p.y(), b.R));
    const Vec2 e = cam.project(Vec3(b.p.x() + b.R, b.p.y(), b.R));
    o.discs.push_back({c, (e - c).norm() + 1.0});
  }
  return o;
}

bool boxTouchesDisc(const PixelBox& b, const Disc& d) {
  const double x = std::clamp(d.c.x(), b.x0, b.x1), y = std::clamp(d.c.y(), b.y0, b.y1);
  return (Vec2(x, y) - d.c).squaredNorm() < d.r * d.r;
}

// segment a-b against the box (Liang-Barsky clipping)
bool segmentInBox(const PixelBox& b, const Vec2& a, const Vec2& c) {
  double t0 = 0, t1 = 1;
  const Vec2 d = c - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - b.x0, b.x1 - a.x(), a.y() - b.y0, b.y1 - a.y()};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
      continue;
    }
    const double r = q[k] / p[k];
    if (p[k] < 0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
    if (t0 > t1) return false;
  }
  return true;
}

int touched(const Obstacles& o, const std::vector<PixelBox>& labels, const PixelBox& box) {
  int n = 0;
  for (const PixelLine& l : o.lines) {
    if (!l.bounds.overlaps(box)) continue;
    n += boxTouchesLine(box, l.px, l.half);
  }
  for (const Disc& d : o.discs) n += boxTouchesDisc(box, d);
  for (const PixelBox& b : labels) n += b.overlaps(box);
  n += box.x0 < 0 || box.y0 < 0 || box.x1 > o.width || box.y1 > o.height;
  return n;
}
}  // namespace

PixelBox labelBox(const Label& l, const Camera& cam) {
  const Vec2 a = toPixel(cam, l.p, l.space, l.z) + l.offset;
  const double w = textWidth(l.text, l.size, l.bold);
  // the renderer's pen: as OverlayBuilder::label places it
  const double x = a.x() - (l.hAlign == Align::Centre ? 0.5 * w : l.hAlign == Align::End ? w : 0.0);
  const double base = a.y() +
      (l.vAlign == Align::Start        ? 0.76 * l.size
           : l.vAlign == Align::Centre ? 0.36 * l.size
                                       : 0.0);
  const double h = l.halo.a > 0 ? std::max(1.0, l.size / 11.0) : 0.0;
  return {x - h, base - 0.78 * l.size - h, x + w + h, base + 0.24 * l.size + h};
}

bool boxTouchesLine(const PixelBox& box, const std::vector<Vec2>& px, double halfWidth) {
  const PixelBox b{box.x0 - halfWidth, box.y0 - halfWidth, box.x1 + halfWidth, box.y1 + halfWidth};
  if (px.size() == 1) return segmentInBox(b, px[0], px[0]);
  for (size_t k = 0; k + 1 < px.size(); ++k)
    if (segmentInBox(b, px[k], px[k + 1])) return true;
  return false;
}

int obstaclesTouched(const DrawList& dl, const Camera& cam, const PixelBox& box, int skip) {
  const Obstacles o = obstacles(dl, cam);
  std::vector<PixelBox> labels;
  for (size_t i = 0; i < dl.labels.size(); ++i)
    if (int(i) != skip) labels.push_back(labelBox(dl.labels[i], cam));
  return touched(o, labels, box);
}

int placeLabels(DrawList& dl, const Camera& cam, const LabelPlacementTuning& tune) {
  const Obstacles o = obstacles(dl, cam);
  // fixed labels are obstacles from the start; movable ones once placed
  std::vector<PixelBox> placed;
  for (const Label& l : dl.labels)
    if (!l.movable) placed.push_back(labelBox(l, cam));
  int unclear = 0;
  for (Label& l : dl.labels) {
    if (!l.movable || l.text.empty()) continue;
    Label best = l;
    int bestN = touched(o, placed, labelBox(l, cam));
    for (double radius : tune.radii) {
      if (bestN == 0) break;
      for (int k = 0; k < tune.directions && bestN > 0; ++k) {
        const double ang = 2 * kPi * k / tune.directions;
        const Vec2 d(std::cos(ang), -std::sin(ang));
        Label c = l;
        c.offset = l.offset + radius * l.size * d;
        c.hAlign = d.x() > 0.35 ? Align::Start : d.x() < -0.35 ? Align::End : Align::Centre;
        c.vAlign = d.y() > 0.35 ? Align::Start : d.y() < -0.35 ? Align::End : Align::Centre;
        const int n = touched(o, placed, labelBox(c, cam));
        if (n < bestN) best = c, bestN = n;
      }
    }
    l = best;
    unclear += bestN > 0;
    placed.push_back(labelBox(l, cam));
  }
  return unclear;
}

}  // namespace carom::render
