// Resolving one contact, shared by the exact and the general evolver and by what predicts a
// measured contact (the empirical laws): the active impact law
// (Han's by default) plus the conventions of docs/conventions.md §3-4 where the paper is silent.
#pragma once
#include "carom/physics/model.h"
#include "carom/physics/state.h"

namespace carom {

// Ball b touches cushion c: applies the cushion law, then the plastic-grazing and
// centre-moving-in rules, and classifies the new phase. Returns the normal approach speed.
double resolveCushionContact(const Model& model, BallState& b, Cushion c);

// Below this normal approach speed a ball-ball contact that would recur at once is a push, m/s.
inline constexpr double kPushSpeed = 1e-3;

struct BallContactOutcome {
  bool firstStrikes = true;  // the first ball had the larger approach speed along the centres
  double approach = 0.0;     // normal approach speed, m/s
};

// Balls b1 and b2 touch. a1, a2 are their centre accelerations just before (the cloth's plus any
// motion effect's; for the push rule of docs/physics.md). Applies the ball-ball law, then the
// push rule, and classifies both.
BallContactOutcome resolveBallContact(const Model& model, BallState& b1, BallState& b2,
                                      const Vec2& a1, const Vec2& a2);

}  // namespace carom
