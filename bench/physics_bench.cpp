// Speed of the exact evolver: whole shots from the strike state to rest, no sampling.
#include <benchmark/benchmark.h>

#include <string>

#include "carom/io/scene_json.h"
#include "carom/physics/evolve.h"

using namespace carom;

namespace {
const Scene& threeCushionScene() {
  static const Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json");
  return sc;
}
}  // namespace

// a typical three-cushion shot of about 20 events
static void BM_ThreeCushionShot(benchmark::State& st) {
  const Scene& sc = threeCushionScene();
  const State s0 = sc.struck();
  EvolveOptions opt;
  opt.recordSegments = false;
  size_t events = 0;
  for (auto _ : st) {
    Simulation shot = evolveExact(sc.model, s0, opt);
    events = shot.events.size();
    benchmark::DoNotOptimize(shot.restTime);
  }
  st.counters["events"] = double(events);
}
BENCHMARK(BM_ThreeCushionShot)->Unit(benchmark::kMicrosecond);

// the same with every segment recorded (what comparisons and fits use)
static void BM_ThreeCushionShotWithPaths(benchmark::State& st) {
  const Scene& sc = threeCushionScene();
  const State s0 = sc.struck();
  for (auto _ : st) {
    Simulation shot = evolveExact(sc.model, s0);
    benchmark::DoNotOptimize(shot.restTime);
  }
}
BENCHMARK(BM_ThreeCushionShotWithPaths)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
