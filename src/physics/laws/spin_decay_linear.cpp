// an extra, viscous part of the side-spin decay: T_z = -I k_spin wz (exponential decay on top of
// the constant-rate M_z of Han Eq. 5)
#include "carom/physics/law.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"k_spin", 0.0, "1/s", 0.0, 5.0, "viscous side-spin decay rate"},
};

Wrench apply(const BallView& b, const double* p, const void*) {
  const double I = 0.4 * b.m * b.R * b.R;
  return {Vec3::Zero(), Vec3(0.0, 0.0, -I * p[0] * b.s.w.z())};
}
}  // namespace

extern const Law spin_decay_linear{.name = "spin_decay_linear",
                                   .summary = "viscous side-spin decay: T_z = -I k_spin wz",
                                   .kind = LawKind::Motion,
                                   .params = kParams,
                                   .source = "alternative to Han Eq. 5 for a contact patch that grows with load",
                                   .motion = apply};
}  // namespace carom::laws
