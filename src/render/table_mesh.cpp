#include "render/table_mesh.h"

#include <array>

namespace carom::render {
namespace {
void put(std::vector<MeshVertex>& out, const Vec3& p, const Vec3& n, const Rgba& c) {
  out.push_back(
      {{float(p.x()), float(p.y()), float(p.z())}, {float(n.x()), float(n.y()), float(n.z())}, {c.r, c.g, c.b, c.a}});
}

// quad a b c d (in order around its edge) facing the side of `hint`
void quad(std::vector<MeshVertex>& out, Vec3 a, Vec3 b, Vec3 c, Vec3 d, Rgba ca, Rgba cb, Rgba cc, Rgba cd,
          const Vec3& hint) {
  Vec3 n = (b - a).cross(c - a);
  if (n.dot(hint) < 0) {
    std::swap(b, d);
    std::swap(cb, cd);
    n = -n;
  }
  n.normalize();
  put(out, a, n, ca), put(out, b, n, cb), put(out, c, n, cc);
  put(out, a, n, ca), put(out, c, n, cc), put(out, d, n, cd);
}

void quad(std::vector<MeshVertex>& out, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Rgba& col,
          const Vec3& hint) {
  quad(out, a, b, c, d, col, col, col, col, hint);
}

Rgba scaled(const Rgba& c, float k) { return {c.r * k, c.g * k, c.b * k, c.a}; }

// the rectangle of the nose lines grown by `off` (m), corners counter-clockwise from (0, 0)
std::array<Vec2, 4> rect(const Table& t, double off) {
  return {Vec2(-off, -off), Vec2(t.length + off, -off), Vec2(t.length + off, t.width + off), Vec2(-off, t.width + off)};
}
}  // namespace

double railHeight(const TableDraw& t) { return t.noseHeight + 0.004; }

std::vector<Vec3> diamondCentres(const TableDraw& t) {
  std::vector<Vec3> out;
  const double L = t.table.length, W = t.table.width, d = t.style.diamondOffset();
  const double z = railHeight(t) + 0.0003;
  for (int k = 1; k <= 7; ++k) out.emplace_back(k * L / 8, -d, z);     // bottom
  for (int k = 1; k <= 3; ++k) out.emplace_back(L + d, k * W / 4, z);  // right
  for (int k = 1; k <= 7; ++k) out.emplace_back(k * L / 8, W + d, z);  // top
  for (int k = 1; k <= 3; ++k) out.emplace_back(-d, k * W / 4, z);     // left
  return out;
}

std::vector<MeshVertex> tableMesh(const TableDraw& t) {
  std::vector<MeshVertex> m;
  const TableStyle& s = t.style;
  const Vec3 up = Vec3::UnitZ();
  const double hn = t.noseHeight, hr = railHeight(t);
  const double cw = s.cushionWidth, rw = s.railWidth;
  const Vec2 mid(0.5 * t.table.length, 0.5 * t.table.width);

  // cloth: a flat bed, darker in the strip the cushion noses overhang
  const double ao = 0.03;
  auto nose = rect(t.table, 0.0), inner = rect(t.table, -ao);
  quad(m, lift(inner[0]), lift(inner[1]), lift(inner[2]), lift(inner[3]), s.cloth, up);
  const Rgba dark = scaled(s.cloth, 0.80f);
  for (int k = 0; k < 4; ++k) {
    int k1 = (k + 1) % 4;
    quad(m, lift(nose[size_t(k)]), lift(nose[size_t(k1)]), lift(inner[size_t(k1)]), lift(inner[size_t(k)]), dark, dark,
         s.cloth, s.cloth, up);
  }

  // cushions: top from the nose up to the rail, face from the nose back down to the bed
  auto outer = rect(t.table, cw), base = rect(t.table, 0.012);
  for (int k = 0; k < 4; ++k) {
    size_t a = size_t(k), b = size_t((k + 1) % 4);
    Vec2 inward = (mid - 0.5 * (nose[a] + nose[b]));
    Vec3 out = -lift(inward.normalized());
    quad(m, lift(nose[a], hn), lift(nose[b], hn), lift(outer[b], hr), lift(outer[a], hr), s.cushion, s.cushion,
         scaled(s.cushion, 0.93f), scaled(s.cushion, 0.93f), up);
    quad(m, lift(nose[a], hn), lift(nose[b], hn), lift(base[b], 0.0), lift(base[a], 0.0), scaled(s.cushion, 0.7f),
         -out - up);
  }

  // rails: a dark joint at the cushion, the wooden top, the outer apron
  auto joint = rect(t.table, cw + 0.004), rail = rect(t.table, cw + rw);
  for (int k = 0; k < 4; ++k) {
    size_t a = size_t(k), b = size_t((k + 1) % 4);
    Vec3 out = -lift((mid - 0.5 * (nose[a] + nose[b])).normalized());
    quad(m, lift(outer[a], hr), lift(outer[b], hr), lift(joint[b], hr), lift(joint[a], hr), s.railEdge, up);
    quad(m, lift(joint[a], hr), lift(joint[b], hr), lift(rail[b], hr), lift(rail[a], hr), s.rail, s.rail,
         scaled(s.rail, 0.82f), scaled(s.rail, 0.82f), up);
    quad(m, lift(rail[a], hr), lift(rail[b], hr), lift(rail[b], -0.10), lift(rail[a], -0.10), s.railEdge, out);
  }

  // diamonds: rhombi along the rail
  const double a = 0.5 * s.diamondSize, c = 0.22 * s.diamondSize;
  for (const Vec3& d : diamondCentres(t)) {
    const bool longRail = d.y() < 0 || d.y() > t.table.width;
    Vec3 along = longRail ? Vec3(a, 0, 0) : Vec3(0, a, 0);
    Vec3 across = longRail ? Vec3(0, c, 0) : Vec3(c, 0, 0);
    quad(m, d - along, d - across, d + along, d + across, s.diamond, up);
  }
  return m;
}

}  // namespace carom::render
