// Labels moved off the lines they would cover, left alone where they are already clear.
#include <catch2/catch.hpp>

#include "carom/render/label_placement.h"

using namespace carom;
using namespace carom::render;

namespace {
Camera pixelCamera(int w, int h) {
  Camera c;
  c.width = w;
  c.height = h;
  c.P << 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1;
  return c;
}

Polyline line(std::vector<Vec2> pts, float width) {
  Polyline l;
  l.points = std::move(pts);
  l.space = Space::Pixel;
  l.stroke.colour = Rgba::hex(0xffffff);
  l.stroke.width = width;
  return l;
}

Label label(const std::string& text, const Vec2& p, bool movable) {
  Label l;
  l.text = text;
  l.p = p;
  l.space = Space::Pixel;
  l.size = 16.0f;
  l.hAlign = Align::Centre;
  l.vAlign = Align::Centre;
  l.movable = movable;
  return l;
}
}  // namespace

TEST_CASE("box and line tests: a line through a box touches it, one beside it does not", "[render]") {
  const PixelBox b{10, 10, 50, 30};
  CHECK(boxTouchesLine(b, {Vec2(0, 20), Vec2(100, 20)}, 1.0));
  CHECK(boxTouchesLine(b, {Vec2(30, 0), Vec2(30, 100)}, 1.0));
  CHECK_FALSE(boxTouchesLine(b, {Vec2(0, 40), Vec2(100, 40)}, 1.0));
  // the stroke's half width counts
  CHECK(boxTouchesLine(b, {Vec2(0, 33), Vec2(100, 33)}, 4.0));
  // a corner cut diagonally
  CHECK(boxTouchesLine(b, {Vec2(40, 0), Vec2(60, 20)}, 0.5));
  CHECK_FALSE(boxTouchesLine(b, {Vec2(55, 0), Vec2(80, 25)}, 0.5));
}

TEST_CASE("placeLabels moves a label off a line and leaves a clear one where it is", "[render]") {
  const Camera cam = pixelCamera(400, 300);
  DrawList dl;
  dl.add(line({Vec2(0, 150), Vec2(400, 150)}, 3.0f));  // right through the first label
  dl.add(line({Vec2(200, 0), Vec2(200, 300)}, 3.0f));  // and a crossing one
  dl.add(label("3.7", Vec2(200, 150), true));
  dl.add(label("fixed", Vec2(60, 60), false));
  dl.add(label("clear", Vec2(300, 60), true));
  REQUIRE(obstaclesTouched(dl, cam, labelBox(dl.labels[0], cam), 0) >= 2);
  CHECK(placeLabels(dl, cam) == 0);
  for (int i = 0; i < 3; ++i) {
    INFO(dl.labels[size_t(i)].text);
    CHECK(obstaclesTouched(dl, cam, labelBox(dl.labels[size_t(i)], cam), i) == 0);
  }
  // the moved label stays near its anchor (within the outermost ring)
  const PixelBox b = labelBox(dl.labels[0], cam);
  CHECK(std::abs(0.5 * (b.x0 + b.x1) - 200) < 100);
  CHECK(std::abs(0.5 * (b.y0 + b.y1) - 150) < 100);
  // the clear one did not move
  CHECK(dl.labels[2].offset.norm() == 0);
  CHECK(dl.labels[2].hAlign == Align::Centre);
}
