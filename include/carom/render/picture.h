// A picture made of draw lists, described without GL: the main list fills the image through its
// camera, and each inset is rendered through its own camera and copied in with its top-left
// corner at (x, y) px (the zoom of a comparison's paths.png). Reports build pictures; the
// renderer draws them (renderPicture); report/figure_sink.h writes them as PNG.
#pragma once
#include <vector>

#include "carom/render/camera.h"
#include "carom/render/draw_list.h"
#include "carom/render/image.h"

namespace carom::render {

struct PictureInset {
  Camera camera;  // the inset's own image (camera.width x camera.height px)
  DrawList list;
  int x = 0, y = 0;  // top-left corner of the inset in the picture, px
};

struct Picture {
  Camera camera;  // the whole picture
  DrawList list;
  std::vector<PictureInset> insets;  // drawn over the main list, in order
};

class Renderer;

// The picture as pixels (camera.width x camera.height).
Image renderPicture(Renderer& r, const Picture& p);

}  // namespace carom::render
