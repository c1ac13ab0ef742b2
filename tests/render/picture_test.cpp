// A picture: the main draw list fills the image through its camera, each inset is drawn through
// its own camera and copied in at its corner, nothing of it outside.
#include <catch2/catch.hpp>

#include "carom/render/picture.h"
#include "carom/render/renderer.h"

using namespace carom;
using namespace carom::render;

TEST_CASE("renderPicture copies each inset in at its corner", "[gl][render]") {
  Picture p;
  p.camera = topDownCamera(Table{}, 0.1, 200, 120);
  p.list.clear = Rgba::hex(0xffffff);
  PictureInset in;
  in.camera = topDownCamera(Table{}, 0.1, 40, 30);
  in.list.clear = Rgba::hex(0xff0000);
  in.x = 150;
  in.y = 80;
  p.insets.push_back(in);
  static Renderer r;
  const Image img = renderPicture(r, p);
  REQUIRE(img.width == 200);
  REQUIRE(img.height == 120);
  auto red = [&](int i, int j) { return img.at(i, j)[0] > 200 && img.at(i, j)[1] < 60 && img.at(i, j)[2] < 60; };
  int inside = 0, outside = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const bool inInset = i >= 150 && i < 190 && j >= 80 && j < 110;
      (inInset ? inside : outside) += red(i, j);
    }
  CHECK(inside == 40 * 30);
  CHECK(outside == 0);
}
