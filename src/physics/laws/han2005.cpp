// Han's cushion impact (Eq. 12-23 in the vector form of docs/conventions.md §3) with the
// baseline's rail restitution and friction: Eq. 26 / Eq. 27, or the constants physics.params
// e_rail / mu_rail when a scene sets them. The default cushion law (law.h defaultLaw).
#include <cmath>

#include "carom/core/format.h"
#include "carom/physics/impact.h"
#include "carom/physics/law.h"

namespace carom::laws {
namespace {
void apply(const BallSpec& ball, const PhysicsParams& base, const double*, const void*, const Vec2& n, BallState& b) {
  hanCushionImpact(ball, base.eps, base.e_rail, base.mu_rail, b.v, b.w, n);
}

// Eq. 26, or the constant e_rail
RailRestitution restitution(const PhysicsParams& base, const double*) {
  RailRestitution r;
  if (std::isnan(base.e_rail)) {
    r.form = RailRestitution::Form::HanEq26;
    return r;
  }
  r.form = RailRestitution::Form::Quadratic;
  r.c[0] = base.e_rail;
  r.text = "constant e_rail = " + fmt("%.3f", base.e_rail);
  return r;
}
}  // namespace

extern const Law han2005{.name = "han2005",
                         .summary = "Han's 3-D frictional cushion impact (the default cushion law)",
                         .kind = LawKind::CushionImpact,
                         .params = {},
                         .source = "Han (2005) Eq. 12-23 with Eq. 26 / 27 (or physics.params e_rail / mu_rail)",
                         .cushion = apply,
                         .candidate = false,
                         .restitution = restitution};
}  // namespace carom::laws
