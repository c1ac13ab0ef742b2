#include "carom/physics/rail_range.h"

#include <algorithm>
#include <cmath>

namespace carom {

RailRangeCount countRailRange(const Model& model, const Simulation& shot, const RailLawRange& range) {
  RailRangeCount c;
  c.eq26 = model.railRestitution().form == RailRestitution::Form::HanEq26;
  for (const Event& e : shot.events) {
    if (e.type != EventType::BallCushion) continue;
    ++c.impacts;
    c.fastest = std::max(c.fastest, e.speed);
    if (!c.eq26) continue;
    c.below += e.speed < range.vLow;
    c.above += e.speed > range.vHigh;
  }
  return c;
}

const char* railLawAlternatives() {
  return "the rail_constant or mathavan2010 cushion law, or constant physics.params e_rail / mu_rail";
}

}  // namespace carom
