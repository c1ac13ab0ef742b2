// The evolvers' common front (evolve.h): the dispatcher that picks the evolver a model needs,
// the shot from a struck state, reading a Simulation back at any time (closed-form segments of
// the exact evolver, cubic Hermite between the general evolver's knots), and the placement
// check both evolvers run first. The evolvers themselves are evolve_exact.cpp and
// evolve_general.cpp.
#include "carom/physics/evolve.h"

#include <algorithm>
#include <string>

#include "carom/core/error.h"
#include "carom/physics/motion.h"

namespace carom {

Simulation simulate(const Model& model, const State& initial, const EvolveOptions& opt) {
  if (model.hasMotionEffects()) return evolveGeneral(model, initial, opt);
  return evolveExact(model, initial, opt);
}

Simulation simulateStruck(const Model& model, const State& afterStrike, int strikeBall, double maxTime) {
  EvolveOptions eo;
  eo.strikeBall = strikeBall;
  eo.maxTime = maxTime;
  return simulate(model, afterStrike, eo);
}

BallState hermite(const Knot& k0, const Knot& k1, double t) {
  const double h = k1.t - k0.t;
  if (!(h > 0.0)) return k1.s;
  const double s = (t - k0.t) / h, s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  BallState b = k0.s;
  b.p = h00 * k0.s.p + h10 * h * k0.s.v + h01 * k1.s.p + h11 * h * k1.s.v;
  b.v = h00 * k0.s.v + h10 * h * k0.a + h01 * k1.s.v + h11 * h * k1.a;
  b.w = h00 * k0.s.w + h10 * h * k0.alpha + h01 * k1.s.w + h11 * h * k1.alpha;
  return b;
}

namespace {
BallState fromKnots(const std::vector<Knot>& ks, double t, bool before) {
  auto it = before ? std::lower_bound(ks.begin(), ks.end(), t, [](const Knot& k, double x) { return k.t < x; })
                   : std::upper_bound(ks.begin(), ks.end(), t, [](double x, const Knot& k) { return x < k.t; });
  if (it == ks.begin()) return ks.front().s;
  if (it == ks.end()) return ks.back().s;
  return hermite(*(it - 1), *it, t);
}
}  // namespace

BallState Simulation::stateAt(const Model& model, int i, double t) const {
  if (!knots.empty()) return fromKnots(knots[size_t(i)], t, false);
  const auto& path = paths[size_t(i)];
  CAROM_DEMAND(!path.empty());
  auto it = std::upper_bound(path.begin(), path.end(), t, [](double x, const Segment& s) { return x < s.t0; });
  if (it != path.begin()) --it;
  return advance(model, it->s, std::max(0.0, t - it->t0));
}

BallState Simulation::stateBefore(const Model& model, int i, double t) const {
  if (!knots.empty()) return fromKnots(knots[size_t(i)], t, true);
  const auto& path = paths[size_t(i)];
  CAROM_DEMAND(!path.empty());
  auto it = std::lower_bound(path.begin(), path.end(), t, [](const Segment& s, double x) { return s.t0 < x; });
  if (it != path.begin()) --it;
  return advance(model, it->s, std::max(0.0, t - it->t0));
}

void validatePlacement(const Model& model, const State& s, const std::string& where) {
  const double R = model.ball.R, L = model.table.length, W = model.table.width;
  const double tol = 1e-9;
  auto fail = [&](const std::string& msg) { throw InputError(where, msg); };
  for (size_t i = 0; i < s.balls.size(); ++i) {
    const BallState& b = s.balls[i];
    if (!b.p.allFinite() || !b.v.allFinite() || !b.w.allFinite())
      fail("ball \"" + s.ids[i] + "\" has a non-finite position, velocity or spin");
    if (b.p.x() < R - tol || b.p.x() > L - R + tol || b.p.y() < R - tol || b.p.y() > W - R + tol)
      fail("ball \"" + s.ids[i] + "\" at (" + std::to_string(b.p.x()) + ", " + std::to_string(b.p.y()) +
           ") is off the table (centre must lie in [R, L-R] x [R, W-R])");
    for (size_t j = 0; j < i; ++j)
      if ((b.p - s.balls[j].p).norm() < 2.0 * R - tol)
        fail("balls \"" + s.ids[j] + "\" and \"" + s.ids[i] + "\" overlap (centres " +
             std::to_string((b.p - s.balls[j].p).norm()) + " m apart, less than 2R)");
  }
}

}  // namespace carom
