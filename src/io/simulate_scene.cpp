#include "carom/io/simulate_scene.h"

namespace carom {

Simulation simulate(const Scene& scene) { return simulate(scene, scene.model); }

Simulation simulate(const Scene& scene, const Model& model) {
  return simulateStruck(model, scene.struck(), scene.strike ? scene.strike->ball : -1);
}

}  // namespace carom
