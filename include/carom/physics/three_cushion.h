// The three-cushion reading of a shot: cushion sequence, object-ball contacts, point or not.
//
// Read as a referee reads it: a ball that stays on a rail (rolling along it, or bouncing on it
// with rebounds of a few mm/s) touches it once, however many contacts the simulator resolves.
// Consecutive contacts of the cue ball with the same rail are merged unless the ball came away
// from that rail by more than ThreeCushionRules::railLeaveDistance in between (measured on the
// shot's paths; a shot without paths, such as events detected in a measurement, keeps every
// contact).
#pragma once
#include <string>
#include <vector>

#include "carom/physics/evolve.h"

namespace carom {

struct CushionContact {
  double t = 0.0;
  Cushion cushion = Cushion::Bottom;
  Vec2 p = Vec2::Zero();  // ball centre, m
  double along = 0.0;     // position along the rail, m
  double diamond = 0.0;   // the same in diamond units
};

// Tuning of the referee's reading.
struct ThreeCushionRules {
  // m. A re-contact of the same rail counts as a new cushion only when the ball centre came
  // away from the rail by more than this in between. A ball running along a rail bounces on it
  // with rebounds of a few mm/s, which carry it less than 0.1 mm away (v^2 / (2 mu g) at 6 mm/s
  // is 0.03 mm); a rebound a referee sees as a second contact leaves by centimetres. 5 mm sits
  // far above the first and below the second, and above the 1-2 mm of tracking noise.
  double railLeaveDistance = 0.005;
};

struct ThreeCushionReading {
  int cueBall = -1;
  std::vector<CushionContact> cushions;  // the cue ball's cushion contacts as a referee counts
                                         // them (re-contacts merged, see above), in order
  int mergedContacts = 0;                // simulated re-contacts merged into the one before
  std::vector<int> ballsHit;             // object balls the cue ball touched, in order (first touch)
  std::vector<double> ballsHitTimes;
  int cushionsBeforeSecond = 0;  // cushion contacts before the second object ball (with one
                                 // object ball: before the first)
  bool scored = false;           // both object balls, >= 3 cushions before the second

  std::string cushionSequence() const;  // e.g. "right,top,left"
};

ThreeCushionReading readThreeCushion(const Model& model, const Simulation& shot, int cueBall,
                                     const ThreeCushionRules& rules = {});

}  // namespace carom
