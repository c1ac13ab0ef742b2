// Pixel-space triangles for lines, markers, shadows and text (GL-free).
#pragma once
#include <vector>

#include "carom/render/camera.h"
#include "carom/render/draw_list.h"
#include "render/font.h"

namespace carom::render {

struct OverlayVertex {
  float x, y;         // px
  float s, t;         // texture coordinates
  float rgba[4];
  float dist, dash, gap;  // px along the line; dash 0 = solid
};

// A run of triangles drawn with one texture (atlas == nullptr: plain colour).
struct OverlayBatch {
  const FontAtlas* atlas = nullptr;
  std::vector<OverlayVertex> verts;
};

class OverlayBuilder {
 public:
  explicit OverlayBuilder(const Camera& cam) : cam_(cam) { batches_.emplace_back(); }

  Vec2 toPixel(const Vec2& p, Space space, double z) const;
  // a stroked polyline (points already in pixels); round caps and joins, mitres where mild
  void stroke(const std::vector<Vec2>& px, const Stroke& st, float extra = 0.0f,
              const Rgba* colour = nullptr);
  void polyline(const Polyline& l, bool halo);
  void marker(const Marker& m);
  // a soft radial shadow on the plane at height z around table point c, radius r (m)
  void shadow(const Vec2& c, double z, double r, float alpha);
  void label(const Label& l);
  void disc(const Vec2& c, float r, const Rgba& col, float dist = 0, float dash = 0, float gap = 0);

  const std::vector<OverlayBatch>& batches() const { return batches_; }

 private:
  void tri(const Vec2& a, const Vec2& b, const Vec2& c, const Rgba& col, float da = 0,
           float db = 0, float dc = 0, float dash = 0, float gap = 0);
  void ring(const Vec2& c, float r0, float r1, const Rgba& col);
  void polygon(const Vec2& c, const std::vector<Vec2>& unit, float r, const Rgba& col);
  std::vector<OverlayVertex>& plain();
  const Camera& cam_;
  std::vector<OverlayBatch> batches_;
};

}  // namespace carom::render
