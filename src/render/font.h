// Text: DejaVu Sans rasterised with stb_truetype into packed glyph atlases, one per size.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace carom::render {

// One glyph quad in pixels (y down) and atlas texture coordinates.
struct GlyphQuad {
  float x0, y0, x1, y1;
  float s0, t0, s1, t1;
};

struct FontAtlas {
  int width = 0, height = 0;
  std::vector<uint8_t> alpha;  // (height x width) coverage
  float size = 0;              // em size, px
  bool bold = false;
  float ascent = 0, descent = 0;     // px above / below (negative) the baseline
  int serial = 0;                    // unique per atlas, for texture caches
  std::vector<uint32_t> codepoints;  // sorted, with `chars` in the same order
  std::vector<uint8_t> chars;        // stbtt_packedchar records, opaque here

  // quads of `text` (UTF-8) with the baseline starting at (x, y), in pixels
  std::vector<GlyphQuad> layout(const std::string& text, float x, float y) const;
};

// The atlas for an em size (rounded to 0.5 px), built on first use; thread-safe.
// Throws std::runtime_error when the font file cannot be read.
const FontAtlas& fontAtlas(float size, bool bold);

// UTF-8 to code points (invalid bytes become U+FFFD).
std::vector<uint32_t> decodeUtf8(const std::string& s);

}  // namespace carom::render
