// Han's cushion impact (Eq. 12-23) with the restitution and friction given as quadratics, the
// form of Eq. 26 and 27 with free coefficients: what `carom empirical --fit` measures
#include <algorithm>
#include <cmath>

#include "carom/core/format.h"
#include "carom/physics/impact.h"
#include "carom/physics/law.h"

namespace carom::laws {
namespace {
// defaults: Han Eq. 26 and 27 (mu2 = 0), so the law on its own is the baseline
constexpr ParamSpec kParams[] = {
    {"e0", 0.39, "-", 0.0, 1.0, "rail restitution at zero normal speed"},
    {"e1", 0.257, "s/m", -2.0, 2.0, "slope of the rail restitution in the normal speed"},
    {"e2", -0.044, "s^2/m^2", -1.0, 1.0, "curvature of the rail restitution in the normal speed"},
    {"mu0", 0.471, "-", 0.0, 1.0, "rail friction at normal incidence"},
    {"mu1", -0.241, "1/rad", -2.0, 2.0, "slope of the rail friction in the incidence angle"},
    {"mu2", 0.0, "1/rad^2", -2.0, 2.0, "curvature of the rail friction in the incidence angle"},
};

void apply(const BallSpec& ball, const PhysicsParams& base, const double* p, const void*, const Vec2& n, BallState& b) {
  // e from the normal approach speed of the centre, mu from the incidence from the normal,
  // both as in Han Eq. 26 / 27, clamped to [0, 1] and >= 0
  const double vn = std::max(b.v.dot(n), 0.0);
  const double vt = (b.v - b.v.dot(n) * n).norm();
  const double theta = std::atan2(vt, vn);
  const double e = std::clamp(p[0] + p[1] * vn + p[2] * vn * vn, 0.0, 1.0);
  const double mu = std::max(p[3] + p[4] * theta + p[5] * theta * theta, 0.0);
  hanCushionImpact(ball, base.eps, e, mu, b.v, b.w, n);
}

// the quadratic, unclamped
RailRestitution restitution(const PhysicsParams&, const double* p) {
  RailRestitution r;
  r.form = RailRestitution::Form::Quadratic;
  r.c[0] = p[0], r.c[1] = p[1], r.c[2] = p[2];
  r.text = "rail_quadratic e = " + fmt("%.3f", p[0]) + fmt(" %+.3f", p[1]) + " v" + fmt(" %+.3f", p[2]) + " v^2";
  return r;
}
}  // namespace

extern const Law rail_quadratic{
    .name = "rail_quadratic",
    .summary = "Han's cushion law with e(v_n) and mu(theta) quadratics of free coefficients",
    .kind = LawKind::CushionImpact,
    .params = kParams,
    .source = "Han (2005) Eq. 12-23, with Eq. 26 / 27 as quadratics",
    .cushion = apply,
    .candidate = false,
    .restitution = restitution};
}  // namespace carom::laws
