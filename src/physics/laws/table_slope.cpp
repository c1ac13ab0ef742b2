// a bed tilted by small angles: gravity gains a horizontal part (docs/conventions.md §6 signs)
#include "carom/physics/law.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"slope_x", 0.0, "rad", -0.004, 0.004, "bed falls towards +x"},
    {"slope_y", 0.0, "rad", -0.004, 0.004, "bed falls towards +y"},
};

Wrench apply(const BallView& b, const double* p, const void*) {
  // positive slope_x: the bed falls towards +x, so gravity pulls that way
  return {b.m * b.g * Vec3(p[0], p[1], 0.0), Vec3::Zero()};
}
}  // namespace

extern const Law table_slope{.name = "table_slope",
                             .summary = "tilted bed: F = m g (slope_x, slope_y)",
                             .kind = LawKind::Motion,
                             .params = kParams,
                             .source = "small-angle tilt of the bed",
                             .motion = apply,
                             .dissipative = false,
                             .uniform = true};
}  // namespace carom::laws
