// a local Gaussian dip (depth > 0) or bump (depth < 0) in the bed: the bed height is
// h(p) = -depth exp(-|p - c|^2 / (2 sigma^2)), c = (x0, y0), and gravity pulls the ball down its
// slope, F = -m g grad h = -m g depth (p - c) / sigma^2 exp(-|p - c|^2 / (2 sigma^2)) (small
// slopes: the steepest, depth / sigma e^-1/2, stays under a few mrad within the bounds). A
// rolling ball feels 5/7 of it (the cloth's share, DESIGN §2).
#include <cmath>

#include "carom/physics/law.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"depth", 0.0, "m", -0.005, 0.005, "depth of the dip at its centre (< 0: a bump)"},
    {"x0", 1.27, "m", 0.0, 2.84, "centre along the long rail"},
    {"y0", 0.635, "m", 0.0, 1.42, "centre along the short rail"},
    {"sigma", 0.12, "m", 0.03, 0.5, "Gaussian width"},
};

Wrench apply(const BallView& b, const double* p, const void*) {
  // no depth, or no width (a point, below the bounds): a flat bed
  if (p[0] == 0.0 || !(p[3] > 0.0)) return {Vec3::Zero(), Vec3::Zero()};
  const Vec2 d = b.s.p - Vec2(p[1], p[2]);
  const double s2 = p[3] * p[3];
  const double k = -b.m * b.g * p[0] / s2 * std::exp(-0.5 * d.squaredNorm() / s2);
  return {Vec3(k * d.x(), k * d.y(), 0.0), Vec3::Zero()};
}

constexpr LocalBed kLocal{.x0 = 1, .y0 = 2, .depth = 0, .sigma = 3};
}  // namespace

extern const Law bed_dip{.name = "bed_dip",
                         .summary =
                             "local Gaussian dip (or bump) in the bed: F = -m g grad h, "
                             "h = -depth exp(-|p - (x0, y0)|^2 / (2 sigma^2))",
                         .kind = LawKind::Motion,
                         .params = kParams,
                         .source = "a local unevenness of the slate or cloth, as the hotspots of carom empirical",
                         .motion = apply,
                         .dissipative = false,
                         // a diagnosis candidate whose fit starts at the data's hotspots and
                         // where the baseline leaves the data (candidate_seeds.h): a fit from
                         // the table's centre alone stays in the nearest local minimum
                         .candidate = true,
                         .local = &kLocal};
}  // namespace carom::laws
