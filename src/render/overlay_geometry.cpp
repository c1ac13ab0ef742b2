// Lines are expanded on the CPU in pixel space (core profile GL has no wide lines): a strip
// with mitred joins where the path turns gently, broken into separate pieces with a round join
// where it turns sharply (a cushion bounce), and round caps. Dashes are cut in the fragment
// shader from the distance along the line, so they run on evenly through joins.
#include "render/overlay_geometry.h"

#include <cmath>

namespace carom::render {
namespace {
constexpr double kPi = 3.14159265358979323846;
Vec2 perp(const Vec2& d) { return {-d.y(), d.x()}; }
}  // namespace

void OverlayBuilder::reset(const Camera& cam) {
  cam_ = &cam;
  for (OverlayBatch& b : batches_) b.verts.clear(), b.atlas = nullptr;
  cur_ = 0;
}

Vec2 OverlayBuilder::toPixel(const Vec2& p, Space space, double z) const {
  return space == Space::Pixel ? p : cam_->project(lift(p, z));
}

std::vector<OverlayVertex>& OverlayBuilder::textured(const FontAtlas* atlas) {
  OverlayBatch* b = &batches_[cur_];
  if (b->atlas != atlas) {
    if (!b->verts.empty()) {
      if (++cur_ == batches_.size()) batches_.emplace_back();
      b = &batches_[cur_];
    }
    b->atlas = atlas;
  }
  return b->verts;
}

std::vector<OverlayVertex>& OverlayBuilder::plain() { return textured(nullptr); }

void OverlayBuilder::tri(const Vec2& a, const Vec2& b, const Vec2& c, const Rgba& col, float ea, float eb, float ec,
                         float half, float da, float db, float dc, float dash, float gap) {
  auto& v = plain();
  auto put = [&](const Vec2& p, float e, float d) {
    v.push_back({float(p.x()), float(p.y()), 0, 0, {col.r, col.g, col.b, col.a}, d, dash, gap, e, half});
  };
  put(a, ea, da), put(b, eb, db), put(c, ec, dc);
}

void OverlayBuilder::disc(const Vec2& c, float r, const Rgba& col, float dist, float dash, float gap) {
  if (r <= 0) return;
  const float R = r + 1.0f;  // one pixel more, faded by the shader
  const int n = std::clamp(int(2 * kPi * R / 1.5), 12, 96);
  Vec2 prev = c + R * Vec2(1, 0);
  for (int k = 1; k <= n; ++k) {
    const double a = 2 * kPi * k / n;
    const Vec2 next = c + R * Vec2(std::cos(a), std::sin(a));
    tri(c, prev, next, col, 0, R, R, r, dist, dist, dist, dash, gap);
    prev = next;
  }
}

void OverlayBuilder::ring(const Vec2& c, float r0, float r1, const Rgba& col) {
  const float mid = 0.5f * (r0 + r1), h = 0.5f * (r1 - r0);
  if (h <= 0) return;
  const float a0 = std::max(0.0f, r0 - 1.0f), a1 = r1 + 1.0f;
  const float e0 = a0 - mid, e1 = a1 - mid;
  const int n = std::clamp(int(2 * kPi * a1 / 1.5), 12, 96);
  for (int k = 0; k < n; ++k) {
    double t0 = 2 * kPi * k / n, t1 = 2 * kPi * (k + 1) / n;
    Vec2 u0(std::cos(t0), std::sin(t0)), u1(std::cos(t1), std::sin(t1));
    tri(c + a0 * u0, c + a1 * u0, c + a1 * u1, col, e0, e1, e1, h);
    tri(c + a0 * u0, c + a1 * u1, c + a0 * u1, col, e0, e1, e0, h);
  }
}

void OverlayBuilder::polygon(const Vec2& c, const std::vector<Vec2>& unit, float r, const Rgba& col) {
  // a regular polygon of circumradius r: fade over the pixel outside its sides
  const size_t n = unit.size();
  const float ap = r * float(std::cos(kPi / double(n)));
  const float R = (ap + 1.0f) / float(std::cos(kPi / double(n)));
  for (size_t k = 0; k < n; ++k) tri(c, c + R * unit[k], c + R * unit[(k + 1) % n], col, 0, ap + 1.0f, ap + 1.0f, ap);
}

void OverlayBuilder::stroke(const std::vector<Vec2>& in, const LineStyle& st, float extra, const Rgba* colour) {
  const Rgba col = colour ? *colour : st.colour;
  const float hw = 0.5f * st.width + extra;  // half width, px
  const float hx = hw + 1.0f;                // half width of the geometry, px
  if (hw <= 0 || col.a <= 0) return;
  // drop points closer than a quarter pixel to the previous one
  std::vector<Vec2>& p = pts_;
  p.clear();
  for (const Vec2& q : in)
    if (std::isfinite(q.x()) && std::isfinite(q.y()) && (p.empty() || (q - p.back()).norm() > 0.25)) p.push_back(q);
  if (in.size() >= 2 && p.size() == 1 && std::isfinite(in.back().x())) p.push_back(in.back());
  if (p.size() < 2) {
    if (p.size() == 1) disc(p[0], hw, col);
    return;
  }
  std::vector<float>& d = dist_;
  d.assign(p.size(), 0.0f);
  for (size_t i = 1; i < p.size(); ++i) d[i] = d[i - 1] + float((p[i] - p[i - 1]).norm());
  const float dash = st.dash, gap = st.gap;

  // the strip: left/right offsets per point, restarted at sharp turns
  Vec2 prevL, prevR;
  bool open = false;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const Vec2 t = (p[i + 1] - p[i]).normalized();
    const Vec2 n = perp(t);
    Vec2 L0 = p[i] + hx * n, R0 = p[i] - hx * n;
    if (open) {
      L0 = prevL, R0 = prevR;
    } else {
      disc(p[i], hw, col, d[i], dash, gap);  // cap or round join
    }
    // end of this segment: mitre with the next one, or a break
    Vec2 L1 = p[i + 1] + hx * n, R1 = p[i + 1] - hx * n;
    open = false;
    if (i + 2 < p.size()) {
      const Vec2 t2 = (p[i + 2] - p[i + 1]).normalized();
      if (t.dot(t2) > 0.2) {
        Vec2 m = (n + perp(t2)).normalized();
        double len = std::min(double(hx) / m.dot(n), 2.0 * hx);
        L1 = p[i + 1] + len * m, R1 = p[i + 1] - len * m;
        open = true;
      }
    }
    tri(L0, R0, R1, col, hx, -hx, -hx, hw, d[i], d[i], d[i + 1], dash, gap);
    tri(L0, R1, L1, col, hx, -hx, hx, hw, d[i], d[i + 1], d[i + 1], dash, gap);
    prevL = L1, prevR = R1;
  }
  disc(p.back(), hw, col, d.back(), dash, gap);
}

void OverlayBuilder::polyline(const Polyline& l, bool halo) {
  std::vector<Vec2> px;
  px.reserve(l.points.size());
  for (const Vec2& q : l.points) px.push_back(toPixel(q, l.space, l.z));
  if (halo) {
    if (l.stroke.halo.a > 0 && l.stroke.haloWidth > 0) stroke(px, l.stroke, l.stroke.haloWidth, &l.stroke.halo);
  } else {
    stroke(px, l.stroke);
  }
}

void OverlayBuilder::marker(const Marker& mk) {
  const Vec2 c = toPixel(mk.p, mk.space, mk.z);
  if (!std::isfinite(c.x()) || !std::isfinite(c.y())) return;
  const float r = 0.5f * mk.size, ow = mk.outline.a > 0 ? mk.outlineWidth : 0.0f;
  auto shape = [&](int n, double rot) {
    std::vector<Vec2> u;
    for (int k = 0; k < n; ++k) {
      double a = rot + 2 * kPi * k / n;
      u.emplace_back(std::cos(a), -std::sin(a));
    }
    return u;
  };
  switch (mk.shape) {
    case MarkerShape::Circle:
      if (ow > 0) disc(c, r + ow, mk.outline);
      disc(c, r, mk.fill);
      break;
    case MarkerShape::Ring: {
      const float th = std::max(2.0f, 0.2f * mk.size);
      if (ow > 0) ring(c, r - th - ow, r + ow, mk.outline);
      ring(c, r - th, r, mk.fill);
      break;
    }
    case MarkerShape::Square: {
      auto u = shape(4, kPi / 4);
      const float rr = r * 0.9f;
      if (ow > 0) polygon(c, u, rr + 1.41f * ow, mk.outline);
      polygon(c, u, rr, mk.fill);
      break;
    }
    case MarkerShape::Diamond: {
      auto u = shape(4, 0.0);
      if (ow > 0) polygon(c, u, r + 1.41f * ow, mk.outline);
      polygon(c, u, r, mk.fill);
      break;
    }
    case MarkerShape::Triangle: {
      auto u = shape(3, kPi / 2);
      if (ow > 0) polygon(c, u, r + 2.0f * ow, mk.outline);
      polygon(c, u, r, mk.fill);
      break;
    }
    case MarkerShape::Cross: {
      const float th = std::max(2.0f, 0.2f * mk.size);
      for (int pass = ow > 0 ? 0 : 1; pass < 2; ++pass) {
        const float e = pass == 0 ? ow : 0.0f;
        const Rgba& col = pass == 0 ? mk.outline : mk.fill;
        for (double a : {kPi / 4, -kPi / 4}) {
          Vec2 d(std::cos(a), std::sin(a)), n = perp(d);
          const float h = 0.5f * th + e, hx = h + 1.0f;
          Vec2 A = c - (r + e) * d + hx * n, B = c + (r + e) * d + hx * n;
          Vec2 C = c + (r + e) * d - hx * n, D = c - (r + e) * d - hx * n;
          tri(A, B, C, col, hx, hx, -hx, h), tri(A, C, D, col, hx, -hx, -hx, h);
        }
      }
      break;
    }
  }
}

void OverlayBuilder::shadow(const Vec2& c, double z, double r, float alpha) {
  // rings of falling opacity, each projected through the camera (an ellipse in perspective)
  const double radii[] = {0.0, 0.45, 0.8, 1.1, 1.5};
  const float alphas[] = {1.0f, 0.78f, 0.45f, 0.16f, 0.0f};
  const int n = 40;
  auto pt = [&](int ring, int k) {
    double a = 2 * kPi * k / n;
    return cam_->project(lift(c + radii[ring] * r * Vec2(std::cos(a), std::sin(a)), z));
  };
  for (int ringI = 0; ringI < 4; ++ringI) {
    Rgba c0{0.0f, 0.02f, 0.06f, alpha * alphas[ringI]}, c1{0.0f, 0.02f, 0.06f, alpha * alphas[ringI + 1]};
    for (int k = 0; k < n; ++k) {
      Vec2 a0 = pt(ringI, k), a1 = pt(ringI, k + 1), b0 = pt(ringI + 1, k), b1 = pt(ringI + 1, k + 1);
      auto& v = plain();
      auto put = [&](const Vec2& p, const Rgba& col) {
        v.push_back({float(p.x()), float(p.y()), 0, 0, {col.r, col.g, col.b, col.a}, 0, 0, 0, 0, 0});
      };
      put(a0, c0), put(b0, c1), put(b1, c1);
      if (ringI > 0) put(a0, c0), put(b1, c1), put(a1, c0);
    }
  }
}

void OverlayBuilder::label(const Label& l) {
  if (l.text.empty() || l.colour.a <= 0) return;
  const FontAtlas& atlas = fontAtlas(l.size, l.bold);
  Vec2 a = toPixel(l.p, l.space, l.z) + l.offset;
  const double w = textWidth(l.text, l.size, l.bold);
  double x = a.x() - (l.hAlign == Align::Centre ? 0.5 * w : l.hAlign == Align::End ? w : 0.0);
  double y = a.y() + (l.vAlign == Align::Start ? 0.76 * l.size : l.vAlign == Align::Centre ? 0.36 * l.size : 0.0);
  // whole pixels for the pen; the atlas's pixel edges sit at integers, ours at half-integers
  x = std::round(x);
  y = std::round(y);
  auto quads = atlas.layout(l.text, float(x), float(y));
  auto& v = textured(&atlas);
  auto emit = [&](float dx, float dy, const Rgba& col) {
    for (const GlyphQuad& q : quads) {
      float x0 = q.x0 - 0.5f + dx, x1 = q.x1 - 0.5f + dx, y0 = q.y0 - 0.5f + dy, y1 = q.y1 - 0.5f + dy;
      auto put = [&](float px, float py, float s, float t) {
        v.push_back({px, py, s, t, {col.r, col.g, col.b, col.a}, 0, 0, 0, 0, 0});
      };
      put(x0, y0, q.s0, q.t0), put(x1, y0, q.s1, q.t0), put(x1, y1, q.s1, q.t1);
      put(x0, y0, q.s0, q.t0), put(x1, y1, q.s1, q.t1), put(x0, y1, q.s0, q.t1);
    }
  };
  if (l.halo.a > 0) {
    const float h = std::max(1.0f, l.size / 11.0f);
    for (int k = 0; k < 8; ++k) {
      double ang = 2 * kPi * k / 8;
      emit(float(h * std::cos(ang)), float(h * std::sin(ang)), l.halo);
    }
  }
  emit(0, 0, l.colour);
}

}  // namespace carom::render
