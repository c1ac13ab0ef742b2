#include "carom/io/simulate_scene.h"

namespace carom {

Shot simulateStruck(const Model& model, const State& afterStrike, int strikeBall, double maxTime) {
  EvolveOptions eo;
  eo.strikeBall = strikeBall;
  eo.maxTime = maxTime;
  return simulate(model, afterStrike, eo);
}

Shot simulate(const Scene& scene) { return simulate(scene, scene.model); }

Shot simulate(const Scene& scene, const Model& model) {
  return simulateStruck(model, scene.struck(), scene.strike ? scene.strike->ball : -1);
}

}  // namespace carom
