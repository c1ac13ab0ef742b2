#include "carom/io/simulate_scene.h"

namespace carom {

Simulation simulateStruck(const Model& model, const State& afterStrike, int strikeBall, double maxTime) {
  EvolveOptions eo;
  eo.strikeBall = strikeBall;
  eo.maxTime = maxTime;
  return simulate(model, afterStrike, eo);
}

Simulation simulate(const Scene& scene) { return simulate(scene, scene.model); }

Simulation simulate(const Scene& scene, const Model& model) {
  return simulateStruck(model, scene.struck(), scene.strike ? scene.strike->ball : -1);
}

}  // namespace carom
