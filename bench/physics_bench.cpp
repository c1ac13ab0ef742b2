// Speed of the exact evolver: whole shots from the strike state to rest, no sampling.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "carom/io/scene_json.h"
#include "carom/io/simulate_scene.h"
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

// the same shot 10 000 times with every result kept until the batch is done, as a caller that
// keeps its simulations does (carom.simulate_many): time per batch; fresh memory for each result
static void BM_ThreeCushionShotsKept(benchmark::State& st) {
  const Scene& sc = threeCushionScene();
  const State s0 = sc.struck();
  const int strikeBall = sc.strike ? sc.strike->ball : -1;
  constexpr size_t kShots = 10000;
  for (auto _ : st) {
    std::vector<Simulation> shots;
    shots.reserve(kShots);
    for (size_t k = 0; k < kShots; ++k) shots.push_back(simulateStruck(sc.model, s0, strikeBall));
    benchmark::DoNotOptimize(shots.back().restTime);
  }
  st.counters["shots"] = double(kShots);
}
BENCHMARK(BM_ThreeCushionShotsKept)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
