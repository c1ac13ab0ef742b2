// Warnings on a measurement that reads but looks wrong for its scene: a clock in the wrong
// unit, or the tracks of another shot. They do not stop a comparison (the data may be right);
// the commands print them on stderr as "carom: warning: ...".
#pragma once
#include <string>
#include <vector>

#include "carom/measure/track.h"
#include "carom/physics/state.h"

namespace carom {

struct PlausibilityLimits {
  // s. A carom shot runs from the strike to rest in 3-20 s (the bundled scenes: 4-12 s), and a
  // tracker clip keeps a few seconds either side; over 60 s the times are most likely in ms.
  double maxDuration = 60.0;
  // m. A scene made for a measurement puts each ball where the tracker first saw it, within the
  // tracking error (1-2 mm after calibration, a ball radius at worst). A ball first seen more
  // than 5 cm from its scene position belongs to another shot, another table or a mirrored axis.
  double startDistance = 0.05;
};

// One sentence per problem found (empty when none). `before` is the scene's state before the
// strike (ids and positions); tracks must already name scene balls (checkAgainstScene).
std::vector<std::string> plausibilityWarnings(const Measurement& m, const State& before,
                                              const PlausibilityLimits& limits = {});

}  // namespace carom
