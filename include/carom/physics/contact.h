// Resolving one contact, shared by the exact and the general evolver and by what predicts a
// measured contact (the empirical laws): the active impact law
// (Han's by default) plus the conventions of docs/conventions.md §3-4 where the paper is silent.
#pragma once
#include "carom/physics/model.h"
#include "carom/physics/state.h"

namespace carom {

// Ball b touches cushion c: resolveCushionImpact with the model's cushion law
// (Model::impactLaw). Returns the normal approach speed, m/s.
double resolveCushionContact(const Model& model, BallState& b, Cushion c);

// The one cushion resolution, of both evolvers and of `carom law` (ImpactLaw::cushion): the
// cushion law `law` with parameter values p (in the order of law.params) and per-scene data
// (nullptr: none) on ball b hitting the cushion whose horizontal unit normal (centre ->
// cushion) is n, on balls `ball` with baseline values `base`; then the rules where the paper is
// silent: a centre still moving into the cushion keeps no normal speed (docs/conventions.md §3),
// a ball left on the nose line with its cloth slip pushing into the cushion loses the spin that
// drives it there (docs/physics.md); then the new phase is classified. Returns the normal
// approach speed v.n before the impact, m/s.
double resolveCushionImpact(const Law& law, const double* p, const void* data, const BallSpec& ball,
                            const PhysicsParams& base, const Vec2& n, BallState& b);

// Below this normal approach speed a ball-ball contact that would recur at once is a push, m/s.
inline constexpr double kPushSpeed = 1e-3;

struct BallContactOutcome {
  bool firstStrikes = true;  // the first ball had the larger approach speed along the centres
  double approach = 0.0;     // normal approach speed, m/s
};

// Balls b1 and b2 touch. a1, a2 are their centre accelerations just before (the cloth's plus any
// motion effect's; for the push rule of docs/physics.md). Applies the ball-ball law, then the
// push rule, and classifies both.
BallContactOutcome resolveBallContact(const Model& model, BallState& b1, BallState& b2, const Vec2& a1, const Vec2& a2);

}  // namespace carom
