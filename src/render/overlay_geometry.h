// Pixel-space triangles for lines, markers, shadows and text (GL-free).
#pragma once
#include <vector>

#include "carom/render/camera.h"
#include "carom/render/draw_list.h"
#include "render/font.h"

namespace carom::render {

struct OverlayVertex {
  float x, y;  // px
  float s, t;  // texture coordinates
  float rgba[4];
  float dist, dash, gap;  // px along the line; dash 0 = solid
  float edge, half;       // px from the middle of the shape, and its half width (0: no edge fade)
};

// A run of triangles drawn with one texture (atlas == nullptr: plain colour).
struct OverlayBatch {
  const FontAtlas* atlas = nullptr;
  std::vector<OverlayVertex> verts;
};

// Shapes are made one pixel wider than they are; each vertex carries its distance from the
// middle of the shape so the fragment shader fades the outer pixel (analytic anti-aliasing).
class OverlayBuilder {
 public:
  explicit OverlayBuilder(const Camera& cam) : cam_(&cam) { batches_.emplace_back(); }
  // starts over for another picture, keeping the storage (no allocations frame to frame)
  void reset(const Camera& cam);

  Vec2 toPixel(const Vec2& p, Space space, double z) const;
  // a stroked polyline (points already in pixels); round caps and joins, mitres where mild
  void stroke(const std::vector<Vec2>& px, const LineStyle& st, float extra = 0.0f, const Rgba* colour = nullptr);
  void polyline(const Polyline& l, bool halo);
  void marker(const Marker& m);
  // a soft radial shadow on the plane at height z around table point c, radius r (m)
  void shadow(const Vec2& c, double z, double r, float alpha);
  void label(const Label& l);
  // a filled disc of radius r px
  void disc(const Vec2& c, float r, const Rgba& col, float dist = 0, float dash = 0, float gap = 0);

  // the plain-colour batch being filled, for raw triangles
  std::vector<OverlayVertex>& vertices() { return plain(); }

  // batches in drawing order; empty ones are left over from earlier pictures
  const std::vector<OverlayBatch>& batches() const { return batches_; }
  size_t batchCount() const { return cur_ + 1; }

 private:
  // a triangle; e* are the vertices' distances from the middle of the shape and `half` its
  // half width (0: no fade), d* distances along a dashed line
  void tri(const Vec2& a, const Vec2& b, const Vec2& c, const Rgba& col, float ea = 0, float eb = 0, float ec = 0,
           float half = 0, float da = 0, float db = 0, float dc = 0, float dash = 0, float gap = 0);
  void ring(const Vec2& c, float r0, float r1, const Rgba& col);
  void polygon(const Vec2& c, const std::vector<Vec2>& unit, float r, const Rgba& col);
  std::vector<OverlayVertex>& plain();
  std::vector<OverlayVertex>& textured(const FontAtlas* atlas);
  const Camera* cam_;
  std::vector<OverlayBatch> batches_;
  size_t cur_ = 0;         // the batch being filled
  std::vector<Vec2> pts_;  // scratch for stroke()
  std::vector<float> dist_;
};

}  // namespace carom::render
