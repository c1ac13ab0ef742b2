// The strike fit over many random shots with nothing hidden (tests/diagnose/strike_cases.h):
// both presets, 50/120/600 fps with 1 mm noise and drops, and tracking-like rows. For each shot
// the fitted strike's RMSE over the whole shot is divided by the noise floor estimateNoise()
// gives, and the fitted clock offset is compared with the truth.
//
// CAROM_STRIKE_SWEEP sets the number of shots (default 40); CAROM_STRIKE_SWEEP_VERBOSE=1 prints
// one line per shot to stderr.
//
// BM_StrikeFitRealShots fits the strike alone (baseline `match` physics, the whole shot) to each
// real shot of CAROM_REAL3C or ../shared/data/real3c and reports the median cue-ball RMSE, as
// `carom compare --fit-initial` would give it (skipped when the data is absent);
// CAROM_STRIKE_NO_HOLD=1 turns the first-run guard off (InitialFitOptions::holdFirstRun).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "../tests/diagnose/strike_cases.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/diagnose/noise.h"
#include "carom/io/simulate_scene.h"

using namespace carom;

static void BM_StrikeFitSweep(benchmark::State& st) {
  const char* e = std::getenv("CAROM_STRIKE_SWEEP");
  const int n = e ? std::max(1, std::atoi(e)) : 40;
  const bool verbose = std::getenv("CAROM_STRIKE_SWEEP_VERBOSE") != nullptr;
  std::vector<double> ratio, dtMs;
  double evals = 0.0, maxEvals = 0.0;
  for (auto _ : st) {
    ratio.clear(), dtMs.clear(), evals = 0.0, maxEvals = 0.0;
    for (int i = 0; i < n; ++i) {
      if (const char* only = std::getenv("CAROM_STRIKE_SWEEP_ONLY"); only && std::atoi(only) != i + 1) continue;
      const auto sampling = test::Sampling(i / 2 % 4);
      const test::StrikeCase c = test::makeStrikeCase(std::uint64_t(i + 1), i % 2 == 1, sampling);
      const InitialFit f = fitInitialState(c.scene.model, c.scene.initial, c.measured);
      // rounding to 1 mm alone leaves 1 mm / sqrt(6) (2-D RMS); the estimate scatters around it
      const double floor =
          std::max(estimateNoise(c.measured).rms, sampling == test::Sampling::Tracking ? 0.001 / std::sqrt(6.0) : 0.0);
      ratio.push_back(f.rmse / floor);
      dtMs.push_back(std::abs(f.timeOffset - c.strikeTime) * 1e3);
      evals += f.evals, maxEvals = std::max(maxEvals, double(f.evals));
      if (verbose)
        std::fprintf(stderr,
                     "%-28s rmse %7.2f mm floor %.2f mm (x%6.2f) dt %+7.2f ms sims %d; first run %.2f mm%s; "
                     "fitted %.3f m/s %.2f deg side %.2f height %.2f, truth %.3f m/s %.2f deg side %.2f height %.2f\n",
                     c.name.c_str(), f.rmse * 1e3, floor * 1e3, ratio.back(), (f.timeOffset - c.strikeTime) * 1e3,
                     f.evals, f.rmseFirstRun * 1e3, f.basinKept ? " (basin kept)" : "", *f.strike.speed,
                     f.strike.aimDeg, f.strike.side, f.strike.height, *c.scene.strike->speed, c.scene.strike->aimDeg,
                     c.scene.strike->side, c.scene.strike->height);
    }
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
  };
  st.counters["shots"] = n;
  st.counters["ratio_median"] = quantile(ratio, 0.5);
  st.counters["ratio_max"] = quantile(ratio, 1.0);
  st.counters["over_1.3"] = double(std::count_if(ratio.begin(), ratio.end(), [](double r) { return r > 1.3; }));
  st.counters["dt_ms_median"] = quantile(dtMs, 0.5);
  st.counters["dt_ms_max"] = quantile(dtMs, 1.0);
  st.counters["sims_mean"] = evals / n;
  st.counters["sims_max"] = maxEvals;
}
BENCHMARK(BM_StrikeFitSweep)->Unit(benchmark::kSecond)->Iterations(1);

static void BM_StrikeFitRealShots(benchmark::State& st) {
  namespace fs = std::filesystem;
  const fs::path dir = std::getenv("CAROM_REAL3C") ? fs::path(std::getenv("CAROM_REAL3C"))
                                                   : fs::path(CAROM_SOURCE_DIR) / ".." / "shared" / "data" / "real3c";
  if (!fs::exists(dir / "shots")) {
    st.SkipWithError(("real3c data not found at " + dir.string() + " (set CAROM_REAL3C)").c_str());
    return;
  }
  const bool verbose = std::getenv("CAROM_STRIKE_SWEEP_VERBOSE") != nullptr;
  std::vector<FitCase> cases = loadDataset(dir.string());
  std::vector<double> cue, seconds;
  double evals = 0.0;
  for (auto _ : st) {
    cue.clear(), seconds.clear(), evals = 0.0;
    for (FitCase& c : cases) {
      InitialFitOptions io;
      io.holdFirstRun = !std::getenv("CAROM_STRIKE_NO_HOLD");
      const InitialFit f = fitInitialState(c.model, c.before, c.measured, io);
      if (!f.ok) continue;
      const Simulation shot = simulateStruck(c.model, f.state, f.ball);
      const SampleSet all = flattenSamples(c.measured, c.before.ids);
      std::vector<double> w(c.before.ids.size(), 0.0);
      w[size_t(f.ball)] = 1.0;
      Eigen::VectorXd r;
      positionResiduals(c.model, shot, all, f.timeOffset, r, w);
      const double n = double(all.begin[size_t(f.ball) + 1] - all.begin[size_t(f.ball)]);
      cue.push_back(std::sqrt(r.squaredNorm() / std::max(n, 1.0)));
      seconds.push_back(f.seconds);
      evals += f.evals;
      if (verbose)
        std::fprintf(stderr, "%s cue %.1f cm strike at %.3f s sims %d first run %.2f mm (to %.2f s) floor %.2f mm%s\n",
                     c.name.c_str(), cue.back() * 100.0, f.timeOffset, f.evals, f.rmseFirstRun * 1e3, f.firstRunEnd,
                     estimateNoise(c.measured).rms * 1e3, f.basinKept ? " (basin kept)" : "");
    }
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v.empty() ? NAN : v[std::min(v.size() - 1, size_t(q * double(v.size())))];
  };
  st.counters["shots"] = double(cue.size());
  st.counters["cue_rmse_cm_median"] = quantile(cue, 0.5) * 100.0;
  st.counters["cue_rmse_cm_q1"] = quantile(cue, 0.25) * 100.0;
  st.counters["cue_rmse_cm_q3"] = quantile(cue, 0.75) * 100.0;
  st.counters["fit_s_median"] = quantile(seconds, 0.5);
  st.counters["sims_mean"] = evals / double(std::max<size_t>(1, cue.size()));
}
BENCHMARK(BM_StrikeFitRealShots)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
