// What happens during a shot (docs/conventions.md §4).
#pragma once
#include <string>
#include <vector>

#include "carom/core/vec.h"
#include "carom/table/table.h"

namespace carom {

enum class EventType { Strike, BallBall, BallCushion, SlideToRoll, RollToSpin, SpinStop, Stop };
const char* eventTypeName(EventType t);  // docs/conventions.md ids: "ball_ball", "slide_to_roll", ...

// One event. For BallBall `ball` is the striker (larger approach speed along the line of
// centres) and `other` the struck ball; for BallCushion `cushion` is set. p = centre of `ball`.
struct Event {
  double t = 0.0;
  EventType type = EventType::Strike;
  int ball = -1;
  int other = -1;                     // ball index for BallBall, else -1
  Cushion cushion = Cushion::Bottom;  // for BallCushion
  Vec2 p = Vec2::Zero();              // centre of `ball` at the event, m
  double diamond = 0.0;               // BallCushion: position along the rail in diamonds
  double speed = 0.0;                 // impacts: normal approach speed, m/s
};

}  // namespace carom
