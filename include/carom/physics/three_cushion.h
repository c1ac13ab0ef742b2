// The three-cushion reading of a shot: cushion sequence, object-ball contacts, point or not.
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

struct ThreeCushionReading {
  int cueBall = -1;
  std::vector<CushionContact> cushions;  // every cushion contact of the cue ball, in order
  std::vector<int> ballsHit;             // object balls the cue ball touched, in order (first touch)
  std::vector<double> ballsHitTimes;
  int cushionsBeforeSecond = 0;  // cushion contacts before the second object ball (with one
                                 // object ball: before the first)
  bool scored = false;           // both object balls, >= 3 cushions before the second

  std::string cushionSequence() const;  // e.g. "right,top,left"
};

ThreeCushionReading readThreeCushion(const Model& model, const Shot& shot, int cueBall);

}  // namespace carom
