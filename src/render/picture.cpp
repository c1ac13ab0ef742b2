// A picture: the main draw list, then each inset rendered apart and copied in.
#include "carom/render/picture.h"

#include "carom/render/renderer.h"

namespace carom::render {

Image renderPicture(Renderer& r, const Picture& p) {
  Image img = r.render(p.list, p.camera);
  for (const PictureInset& in : p.insets) blit(r.render(in.list, in.camera), img, in.x, in.y);
  return img;
}

}  // namespace carom::render
