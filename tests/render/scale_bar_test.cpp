// Scale bars: round lengths that fit, drawn as long as the camera says.
#include <catch2/catch.hpp>

#include "carom/render/scale_bar.h"

using namespace carom;
using namespace carom::render;

TEST_CASE("scale lengths are 1, 2 or 5 times a power of ten, the longest that fits", "[render]") {
  CHECK(niceScaleLength(0.62) == Approx(0.5));
  CHECK(niceScaleLength(1.3) == Approx(1.0));
  CHECK(niceScaleLength(0.5) == Approx(0.5));
  CHECK(niceScaleLength(0.031) == Approx(0.02));
  CHECK(niceScaleLength(0.0099) == Approx(0.005));
  CHECK(scaleLabel(1.0) == "1 m");
  CHECK(scaleLabel(0.5) == "0.5 m");
  CHECK(scaleLabel(0.2) == "20 cm");
  CHECK(scaleLabel(0.02) == "2 cm");
  CHECK(scaleLabel(0.005) == "5 mm");
}

TEST_CASE("a scale bar is as long in pixels as its length on the table", "[render]") {
  Table t;
  t.length = 2.84, t.width = 1.42;
  const Camera cam = topDownCamera(t, 0.16, 1600, 900);
  const double ppm = pixelsPerMetre(cam, Vec2(1.0, 0.5));
  CHECK(ppm == Approx(std::min(1600 / 3.16, 900 / 1.74)));
  DrawList dl;
  const ScaleBar bar = addScaleBar(dl, cam, Vec2(1.0, 0.5), Vec2(100, 850), 300, Rgba::hex(0), Rgba{0, 0, 0, 0}, 16);
  CHECK(bar.length == Approx(0.5));
  CHECK(bar.label == "0.5 m");
  CHECK(bar.px == Approx(0.5 * ppm));
  REQUIRE(dl.overlayLines.size() == 1);
  const std::vector<Vec2>& p = dl.overlayLines[0].points;
  CHECK(p[2].x() - p[1].x() == Approx(0.5 * ppm));
  REQUIRE(dl.labels.size() == 1);
  CHECK(dl.labels[0].text == "0.5 m");
}
