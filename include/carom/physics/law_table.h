// Impact laws on their own, outside a shot: apply one to pre-impact states, or tabulate it over a
// grid of speeds, angles and spins (what `carom law` prints; docs/laws.md). Their CSV files are
// read and written by carom/io/law_csv.h.
#pragma once
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "carom/physics/law.h"
#include "carom/physics/model.h"

namespace carom {

// One impact law ready to apply: a registered CushionImpact or BallImpact law with parameter
// values, the defaults among them: `han2005` (cushion, Han Eq. 12-27 with Eq. 26/27 unless
// e_rail / mu_rail are set) and `han2005_ball` (ball-ball, Han Eq. 11).
struct ImpactLaw {
  std::string name;
  LawKind kind = LawKind::CushionImpact;  // CushionImpact or BallImpact
  const Law* law = nullptr;               // the registered law (never nullptr once made)
  std::vector<double> params;             // in the order of law->params
  BallSpec ball;                          // radius and mass of both balls
  PhysicsParams base;                     // baseline values (eps, e_ball, ...)

  // replaces v, w of `b` hitting the cushion whose horizontal unit normal (centre -> cushion) is
  // n, as the evolvers do at a cushion impact (resolveCushionImpact, contact.h: the law, then
  // the rules after it, then the phase)
  void cushion(const Vec2& n, BallState& b) const;
  // replaces v, w of both balls at contact (positions b1.p, b2.p give the line of centres)
  void ballBall(BallState& b1, BallState& b2) const;
};

// Names `makeImpactLaw` accepts: every registered impact law (han2005 and han2005_ball first).
std::vector<std::string> impactLawNames();

// Resolves `name` on the balls and baseline values of a preset (han2005 or match), then applies
// the `key=value` overrides: a key of the law's parameter table first, else a baseline parameter
// (eps, e_ball, e_rail, mu_rail, ...). Throws InputError for an unknown name or key, a value out
// of its bounds, or a law that is not an impact law.
ImpactLaw makeImpactLaw(const std::string& name, const std::vector<std::pair<std::string, double>>& overrides = {},
                        const std::string& preset = "han2005");

// The grid of a sweep. Side spin and top spin are in units of the rolling spin V/R of the
// approach speed V. side > 0 is running English at a cushion and outside English in a cut (the
// spin whose contact-point velocity opposes the ball's tangential motion); top = 1 is a ball
// rolling into the contact, top < 0 draw.
struct SweepGrid {
  std::vector<double> speeds{0.5, 1.0, 2.0};  // approach speeds V, m/s
  std::vector<double> anglesDeg;              // incidence (cushion) or cut angle (ball), deg
  std::vector<double> sides{-1.0, 0.0, 1.0};  // side spin, units of V/R
  std::vector<double> tops{0.0};              // top spin, units of V/R
};

// One point of a sweep. Cushion sweeps hit the right cushion (n = +x) with
// v = V (cos a, sin a); ball sweeps send ball 1 at v = V (cos a, sin a) into ball 2 at rest at
// p1 + 2R (1, 0). Spins: w = top (z x v)/R + (0, 0, -side V/R).
struct SweepRow {
  std::string law;
  double speed = 0.0, side = 0.0, top = 0.0, angleDeg = 0.0;  // the grid point
  // cushion: rebound angle from the normal (deg, > 0 on the side of the approach's tangential
  // motion) and rebound speed (m/s); ball: object ball's throw angle from the line of centres
  // (deg, > 0 in the direction of the cue ball's tangential motion) and its speed (m/s)
  double outAngleDeg = 0.0, outSpeed = 0.0;
  // ball only: the cue ball's deflection from its approach direction (deg, counter-clockwise > 0)
  // and its speed (m/s)
  double cueDeflectionDeg = 0.0, cueSpeed = 0.0;
  BallState b1, b2;  // post-impact states (b2 only for ball laws)
};

// Tabulates each law over the grid (all laws of one kind; throws InputError otherwise).
std::vector<SweepRow> sweepLaws(const std::vector<ImpactLaw>& laws, const SweepGrid& grid);

// (the CSV of a sweep is io/law_csv.h's, its figure diagnose/law_figure.h's: physics
// reads and draws nothing)

}  // namespace carom
