// RGB images in memory: what the renderer produces and the PNG writer and sheet compositor take.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace carom::render {

// 8-bit RGB, rows from the top, no padding: pixel (i, j) (column i, row j from the top) is at
// rgb[3 * (j * width + i)].
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // (height x width x 3)

  Image() = default;
  Image(int w, int h, uint8_t fill = 0) : width(w), height(h), rgb(size_t(w) * size_t(h) * 3, fill) {}
  uint8_t* at(int i, int j) { return rgb.data() + 3 * (size_t(j) * size_t(width) + size_t(i)); }
  const uint8_t* at(int i, int j) const { return rgb.data() + 3 * (size_t(j) * size_t(width) + size_t(i)); }
};

// Reads a PNG (or JPEG, BMP, ...) with stb_image as RGB. Throws InputError naming the file.
Image readImage(const std::string& path);

// Copies `src` into `dst` with its top-left corner at (x, y); parts outside are clipped.
void blit(const Image& src, Image& dst, int x, int y);

}  // namespace carom::render
