// Simulates a scene given inline through an installed carom and prints the rest time: the
// check that find_package(carom) gives working headers and libraries.
#include <cstdio>

#include "carom/io/scene_json.h"
#include "carom/physics/evolve.h"

int main() {
  const carom::Scene sc = carom::parseScene(R"({
    "table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "yellow", "pos": [1.9, 0.95]}],
    "shot": {"ball": "white", "speed": 1.5, "aim_deg": 20, "cue_point": "C"}
  })");
  const carom::Simulation shot = carom::simulate(sc.model, sc.struck());
  std::printf("%zu events, rest at %.3f s\n", shot.events.size(), shot.restTime);
  return shot.events.empty() || !(shot.restTime > 0.0);
}
