// Speed of the analysis: the general evolver, fitting the initial state of a real shot, and one
// whole diagnosis (every candidate fitted) of a synthetic shot with a hidden effect.
//
// Targets (docs/diagnosis.md): one diagnosis under 10 s, one initial-state fit of a real 13 s
// shot under 0.5 s. The real shot comes from CAROM_REAL3C or ../shared/data/real3c beside the
// source tree; the benchmark reports an error (and is skipped) when that data is absent.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "carom/diagnose/dataset.h"
#include "carom/diagnose/diagnose.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/evolve.h"

using namespace carom;
namespace fs = std::filesystem;

namespace {
const std::string kScene = std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json";

fs::path real3c() {
  if (const char* e = std::getenv("CAROM_REAL3C")) return e;
  return fs::path(CAROM_SOURCE_DIR) / ".." / "shared" / "data" / "real3c";
}

// the bundled three-cushion shot measured at 120 fps with 1 mm noise and `hidden` switched on
FitCase syntheticCase(const std::string& hidden) {
  Scene sc = loadScene(kScene);
  FitCase c;
  c.name = "synthetic";
  c.model = sc.model;
  c.before = sc.initial;
  applyHiddenEffects(sc.model, {parseHiddenEffect(hidden)});
  const Simulation shot = simulate(sc);
  SynthOptions so;
  so.noise = 0.001, so.fps = 120.0, so.drop = 0.02, so.seed = 7;
  c.measured = synthesize(sc.model, shot, so);
  return c;
}
}  // namespace

// the general evolver on the three-cushion shot with a motion effect on (what every fit of a
// motion-effect candidate runs); target <= 140 us per shot. Instructions per shot (callgrind,
// independent of the machine's load): 4.38 M at 0.71 ms, 1.72 M since the dense output is
// searched as cubics with bounds and the stages are reused, 1.14 M with longer non-sliding steps
// (about 190 us), 0.62 M since held steps take one evaluation, uniform stages only find the
// friction's direction and the knot lists are reserved (about 60 us; docs/physics.md, "What a
// step costs")
static void BM_GeneralEvolverShot(benchmark::State& st) {
  Scene sc = loadScene(kScene);
  applyHiddenEffects(sc.model, {parseHiddenEffect("table_slope:slope_y=6e-4")});
  const State s0 = sc.struck();
  size_t events = 0;
  for (auto _ : st) {
    Simulation shot = simulate(sc.model, s0);
    events = shot.events.size();
    benchmark::DoNotOptimize(shot.restTime);
  }
  st.counters["events"] = double(events);
}
BENCHMARK(BM_GeneralEvolverShot)->Unit(benchmark::kMicrosecond);

// the strike and clock offset of real shot 088 (13.0 s, 486 samples); target < 0.5 s
static void BM_FitInitialRealShot(benchmark::State& st) {
  const fs::path dir = real3c() / "shots" / "088";
  if (!fs::exists(dir / "scene.json")) {
    st.SkipWithError(("real3c data not found at " + real3c().string() + " (set CAROM_REAL3C)").c_str());
    return;
  }
  const FitCase c = loadFitCase((dir / "scene.json").string(), (dir / "measured.csv").string());
  double rmse = 0.0;
  int evals = 0;
  for (auto _ : st) {
    const InitialFit f = fitInitialState(c.model, c.before, c.measured);
    rmse = f.rmse, evals = f.evals;
    benchmark::DoNotOptimize(f.state);
  }
  st.counters["rmse_cm"] = rmse * 100.0;
  st.counters["sims"] = evals;
}
BENCHMARK(BM_FitInitialRealShot)->Unit(benchmark::kMillisecond)->Iterations(3);

// one whole diagnosis: every candidate fitted with the initial state, then the ladder; target < 10 s
static void BM_DiagnoseOneShot(benchmark::State& st) {
  const FitCase c = syntheticCase("table_slope:slope_y=6e-4");
  std::string verdict;
  for (auto _ : st) {
    const Diagnosis d = diagnose(c);
    verdict = verdictLine(d.verdict);
    benchmark::DoNotOptimize(d.evals);
  }
  st.SetLabel(verdict);
}
BENCHMARK(BM_DiagnoseOneShot)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
