// rolling resistance that grows with speed: an extra moment M_R_v |v| against the rolling,
// acting only while the ball rolls (the cloth's deformation loss rises with speed)
#include "carom/physics/law.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"M_R_v", 0.0, "N m s/m", 0.0, 0.01, "rolling resistance moment per unit speed"},
};

Wrench apply(const BallView& b, const double* p, const void*) {
  if (b.s.phase != Phase::Rolling) return {};
  const double speed = b.s.v.norm();
  if (speed == 0.0) return {};
  // the moment opposes the rolling spin, whose axis is z x v
  const Vec2 vh = b.s.v / speed;
  return {Vec3::Zero(), -p[0] * speed * Vec3(-vh.y(), vh.x(), 0.0)};
}
}  // namespace

extern const Law rolling_resistance_speed{
    .name = "rolling_resistance_speed",
    .summary = "rolling resistance M_R + M_R_v |v| (rolling only)",
    .kind = LawKind::Motion,
    .params = kParams,
    .source = "speed-dependent rolling friction of cloth, cf. Witters and Duymelinck (1986)",
    .motion = apply};
}  // namespace carom::laws
