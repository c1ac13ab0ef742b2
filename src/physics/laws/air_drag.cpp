// quadratic air drag on the ball centre: F = -m c_drag |v| v
// (c_drag = rho C_d A / (2 m); for a 61.5 mm ball in air about 5e-3 1/m)
#include "carom/physics/law.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"c_drag", 0.0, "1/m", 0.0, 0.5, "drag per unit mass: rho C_d A / (2 m)"},
};

Wrench apply(const BallView& b, const double* p, const void*) {
  const Vec2 v = b.s.v;
  return {lift(-b.m * p[0] * v.norm() * v), Vec3::Zero()};
}
}  // namespace

extern const Law air_drag{.name = "air_drag",
                          .summary = "quadratic air drag: F = -m c_drag |v| v",
                          .kind = LawKind::Motion,
                          .params = kParams,
                          .source = "Witters and Duymelinck (1986), cited by Han (2005) §3",
                          .motion = apply};
}  // namespace carom::laws
