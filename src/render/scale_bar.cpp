#include "carom/render/scale_bar.h"

#include <cmath>
#include <cstdio>

namespace carom::render {

double niceScaleLength(double maxLength) {
  if (!(maxLength > 0.0)) return 0.0;
  const double decade = std::pow(10.0, std::floor(std::log10(maxLength)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= maxLength * (1.0 + 1e-9)) return m * decade;
  return decade;
}

std::string scaleLabel(double length) {
  char buf[32];
  if (length >= 0.5 - 1e-12) std::snprintf(buf, sizeof buf, "%g m", length);
  else if (length >= 0.01 - 1e-12) std::snprintf(buf, sizeof buf, "%g cm", std::round(length * 1e3) / 10.0);
  else std::snprintf(buf, sizeof buf, "%g mm", std::round(length * 1e4) / 10.0);
  return buf;
}

double pixelsPerMetre(const Camera& cam, const Vec2& at, double z) {
  const Vec2 a = cam.project(Vec3(at.x(), at.y(), z)), b = cam.project(Vec3(at.x() + 0.01, at.y(), z));
  return (b - a).norm() / 0.01;
}

ScaleBar addScaleBar(DrawList& dl, const Camera& cam, const Vec2& at, const Vec2& leftPx, double maxPx, const Rgba& ink,
                     const Rgba& halo, float textSize) {
  ScaleBar bar;
  const double ppm = pixelsPerMetre(cam, at);
  if (!(ppm > 0.0) || !(maxPx > 0.0)) return bar;
  bar.length = niceScaleLength(maxPx / ppm);
  bar.px = bar.length * ppm;
  bar.left = leftPx;
  bar.right = leftPx + Vec2(bar.px, 0.0);
  bar.label = scaleLabel(bar.length);
  // the bar and its end ticks, rising from the baseline
  const double tick = 0.6 * textSize;
  auto line = [&](std::vector<Vec2> pts) {
    Polyline l;
    l.space = Space::Pixel;
    l.points = std::move(pts);
    l.stroke.colour = ink;
    l.stroke.width = 3.0f;
    l.stroke.halo = halo;
    l.stroke.haloWidth = halo.a > 0 ? 1.2f : 0.0f;
    dl.overlayLines.push_back(std::move(l));
  };
  line({bar.left + Vec2(0, -tick), bar.left, bar.right, bar.right + Vec2(0, -tick)});
  // the length, centred above the bar
  Label l;
  l.text = bar.label;
  l.space = Space::Pixel;
  l.p = Vec2(0.5 * (bar.left.x() + bar.right.x()), leftPx.y() - 0.35 * textSize);
  l.size = textSize;
  l.colour = ink;
  l.halo = halo;
  l.hAlign = Align::Centre;
  l.vAlign = Align::End;
  dl.add(l);
  return bar;
}

}  // namespace carom::render
