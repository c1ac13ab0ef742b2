// Han's cushion impact (Eq. 12-23) with a constant restitution and friction instead of the
// empirical Eq. 26 and Eq. 27
#include "carom/physics/impact.h"
#include "carom/physics/law.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"e", 0.75, "-", 0.0, 1.0, "rail restitution"},
    {"mu", 0.25, "-", 0.0, 1.0, "rail friction"},
};

void apply(const BallSpec& ball, const PhysicsParams& base, const double* p, const void*, const Vec2& n, BallState& b) {
  hanCushionImpact(ball, base.eps, p[0], p[1], b.v, b.w, n);
}
}  // namespace

extern const Law rail_constant{.name = "rail_constant",
                               .summary = "Han's cushion law with constant e and mu",
                               .kind = LawKind::CushionImpact,
                               .params = kParams,
                               .source = "Han (2005) Eq. 12-23, Table 1 ranges",
                               .cushion = apply};
}  // namespace carom::laws
