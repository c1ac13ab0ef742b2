// Glyph atlases from the TrueType font with stb_truetype's packer (2 x 2 oversampling, so
// small labels stay crisp at fractional positions). The font file is DejaVu Sans from
// fonts-dejavu-core; CAROM_FONT_DIR overrides its folder at run time.
#include "render/font.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "carom/render/draw_list.h"

#define STB_TRUETYPE_IMPLEMENTATION
#define STBTT_STATIC
#include <stb_truetype.h>

namespace carom::render {
namespace {
struct FontFile {
  std::vector<unsigned char> data;
  stbtt_fontinfo info{};
};

std::mutex gMutex;

const FontFile& fontFile(bool bold) {
  static std::unique_ptr<FontFile> files[2];
  auto& f = files[bold ? 1 : 0];
  if (f) return *f;
  const char* env = std::getenv("CAROM_FONT_DIR");
  std::string dir = env && *env ? env : CAROM_FONT_DIR;
  std::string path = dir + (bold ? "/DejaVuSans-Bold.ttf" : "/DejaVuSans.ttf");
  std::FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) throw std::runtime_error("cannot open font " + path + " (install fonts-dejavu-core)");
  auto ff = std::make_unique<FontFile>();
  unsigned char buf[65536];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, fp)) > 0) ff->data.insert(ff->data.end(), buf, buf + n);
  std::fclose(fp);
  if (!stbtt_InitFont(&ff->info, ff->data.data(), stbtt_GetFontOffsetForIndex(ff->data.data(), 0)))
    throw std::runtime_error("cannot parse font " + path);
  f = std::move(ff);
  return *f;
}

// the characters every atlas holds: ASCII, Latin-1, dashes, minus, a few symbols
std::vector<uint32_t> charset() {
  std::vector<uint32_t> cs;
  for (uint32_t c = 32; c < 127; ++c) cs.push_back(c);
  for (uint32_t c = 0xa0; c <= 0xff; ++c) cs.push_back(c);
  for (uint32_t c : {0x2013u, 0x2014u, 0x2022u, 0x2032u, 0x2033u, 0x2192u, 0x2212u, 0x2248u, 0x25a0u, 0x25c6u, 0x25cbu,
                     0x25cfu, 0x03b1u, 0x03b2u, 0x03b5u, 0x03bcu, 0x03c9u, 0x0394u})
    cs.push_back(c);
  std::sort(cs.begin(), cs.end());
  return cs;
}
}  // namespace

std::vector<uint32_t> decodeUtf8(const std::string& s) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < s.size();) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + size_t(len) > s.size()) {
      out.push_back(0xfffd);
      ++i;
      continue;
    }
    uint32_t cp = len == 1 ? c : len == 2 ? (c & 0x1f) : len == 3 ? (c & 0x0f) : (c & 0x07);
    for (int k = 1; k < len; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + size_t(k)]) & 0x3f);
    out.push_back(cp);
    i += size_t(len);
  }
  return out;
}

const FontAtlas& fontAtlas(float size, bool bold) {
  std::lock_guard<std::mutex> lk(gMutex);
  static std::map<std::pair<int, bool>, std::unique_ptr<FontAtlas>> cache;
  static int serial = 0;
  const int key = int(std::lround(size * 2));
  auto it = cache.find({key, bold});
  if (it != cache.end()) return *it->second;

  const FontFile& ff = fontFile(bold);
  auto a = std::make_unique<FontAtlas>();
  a->size = float(key) / 2.0f;
  a->bold = bold;
  a->serial = ++serial;
  a->codepoints = charset();
  std::vector<int> cps(a->codepoints.begin(), a->codepoints.end());
  std::vector<stbtt_packedchar> pc(cps.size());
  // grow the atlas until every glyph fits
  for (int dim = 256;; dim *= 2) {
    a->width = a->height = dim;
    a->alpha.assign(size_t(dim) * size_t(dim), 0);
    stbtt_pack_context ctx{};
    stbtt_PackBegin(&ctx, a->alpha.data(), dim, dim, 0, 1, nullptr);
    stbtt_PackSetOversampling(&ctx, 2, 2);
    stbtt_pack_range range{};
    range.font_size = a->size;
    range.array_of_unicode_codepoints = cps.data();
    range.num_chars = int(cps.size());
    range.chardata_for_range = pc.data();
    int ok = stbtt_PackFontRanges(&ctx, ff.data.data(), 0, &range, 1);
    stbtt_PackEnd(&ctx);
    if (ok || dim >= 4096) break;
  }
  int asc, desc, gap;
  stbtt_GetFontVMetrics(&ff.info, &asc, &desc, &gap);
  const float scale = stbtt_ScaleForPixelHeight(&ff.info, a->size);
  a->ascent = float(asc) * scale;
  a->descent = float(desc) * scale;
  a->chars.resize(pc.size() * sizeof(stbtt_packedchar));
  std::copy(reinterpret_cast<const uint8_t*>(pc.data()), reinterpret_cast<const uint8_t*>(pc.data()) + a->chars.size(),
            a->chars.begin());
  auto& slot = cache[{key, bold}];
  slot = std::move(a);
  return *slot;
}

std::vector<GlyphQuad> FontAtlas::layout(const std::string& text, float x, float y) const {
  std::vector<GlyphQuad> quads;
  const auto* pc = reinterpret_cast<const stbtt_packedchar*>(chars.data());
  for (uint32_t cp : decodeUtf8(text)) {
    auto it = std::lower_bound(codepoints.begin(), codepoints.end(), cp);
    if (it == codepoints.end() || *it != cp) it = std::lower_bound(codepoints.begin(), codepoints.end(), uint32_t('?'));
    stbtt_aligned_quad q;
    stbtt_GetPackedQuad(pc, width, height, int(it - codepoints.begin()), &x, &y, &q, 0);
    if (q.x1 > q.x0) quads.push_back({q.x0, q.y0, q.x1, q.y1, q.s0, q.t0, q.s1, q.t1});
  }
  return quads;
}

double textWidth(const std::string& text, float size, bool bold) {
  const FontAtlas& a = fontAtlas(size, bold);
  const auto* pc = reinterpret_cast<const stbtt_packedchar*>(a.chars.data());
  double w = 0;
  for (uint32_t cp : decodeUtf8(text)) {
    auto it = std::lower_bound(a.codepoints.begin(), a.codepoints.end(), cp);
    if (it == a.codepoints.end() || *it != cp)
      it = std::lower_bound(a.codepoints.begin(), a.codepoints.end(), uint32_t('?'));
    w += pc[it - a.codepoints.begin()].xadvance;
  }
  return w;
}

}  // namespace carom::render
