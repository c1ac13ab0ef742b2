#include "carom/render/image.h"

#include <algorithm>
#include <cstring>

#include "carom/core/error.h"

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_ONLY_BMP
#define STBI_FAILURE_USERMSG
#include <stb_image.h>

namespace carom::render {

Image readImage(const std::string& path) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 3);
  if (!data) throw InputError(path, std::string("cannot read image: ") + stbi_failure_reason());
  Image img(w, h);
  std::memcpy(img.rgb.data(), data, img.rgb.size());
  stbi_image_free(data);
  return img;
}

void blit(const Image& src, Image& dst, int x, int y) {
  const int i0 = std::max(0, -x), i1 = std::min(src.width, dst.width - x);
  if (i1 <= i0) return;
  for (int j = std::max(0, -y); j < std::min(src.height, dst.height - y); ++j)
    std::memcpy(dst.at(x + i0, y + j), src.at(i0, j), size_t(i1 - i0) * 3);
}

}  // namespace carom::render
