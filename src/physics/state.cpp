#include "carom/physics/state.h"

#include "carom/physics/events.h"

namespace carom {

const char* phaseName(Phase p) {
  switch (p) {
    case Phase::Sliding: return "sliding";
    case Phase::Rolling: return "rolling";
    case Phase::Spinning: return "spinning";
    case Phase::Stationary: return "stationary";
  }
  return "?";
}

const char* eventTypeName(EventType t) {
  switch (t) {
    case EventType::Strike: return "strike";
    case EventType::BallBall: return "ball_ball";
    case EventType::BallCushion: return "ball_cushion";
    case EventType::SlideToRoll: return "slide_to_roll";
    case EventType::RollToSpin: return "roll_to_spin";
    case EventType::SpinStop: return "spin_stop";
    case EventType::Stop: return "stop";
  }
  return "?";
}

int State::indexOf(const std::string& id) const {
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) return int(i);
  return -1;
}

double kineticEnergy(const BallState& b, double m, double I) {
  return 0.5 * m * b.v.squaredNorm() + 0.5 * I * b.w.squaredNorm();
}

}  // namespace carom
