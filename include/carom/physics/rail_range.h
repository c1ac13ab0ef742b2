// Where Han's rail restitution law (Eq. 26) was measured, and which cushion impacts of a shot
// fall outside it.
//
// Han fits e = 0.39 + 0.257 V - 0.044 V^2 to rail tests whose restitution lay between 0.6 and
// 0.95 (Table 1); the paper prints no speed range for the tests, but the fitted curve stays
// inside the measured restitutions only for normal approach speeds V between 0.98 and 4.86 m/s.
// Beyond that it extrapolates: e = 0.35 at 6 m/s and 0 at 7 m/s, so power shots die on the rail.
// The law stays the default (it is the paper's); a shot counts the impacts outside the range so
// the summary can say so and name the alternatives.
#pragma once
#include "carom/physics/evolve.h"

namespace carom {

// The normal approach speeds over which Eq. 26 gives Han's measured restitutions 0.6..0.95,
// m/s: the roots of 0.39 + 0.257 V - 0.044 V^2 = 0.6 (the curve peaks at e = 0.765 at 2.92 m/s,
// below 0.95, so 0.6 bounds it on both sides).
struct RailLawRange {
  double vLow = 0.982;   // m/s
  double vHigh = 4.859;  // m/s
};

struct RailRangeCount {
  bool eq26 = false;     // the shot's cushion impacts used Eq. 26 (no constant e_rail, no
                         // cushion law replacing Han's)
  int impacts = 0;       // ball-cushion impacts of the shot
  int below = 0;         // ... with a normal approach speed below vLow (counted only with eq26)
  int above = 0;         // ... above vHigh (counted only with eq26)
  double fastest = 0.0;  // largest normal approach speed of any cushion impact, m/s
};

RailRangeCount countRailRange(const Model& model, const Simulation& shot, const RailLawRange& range = {});

// The names a user can turn to when impacts lie above the range (for messages):
// "rail_constant, mathavan2010, or constant e_rail / mu_rail".
const char* railLawAlternatives();

}  // namespace carom
