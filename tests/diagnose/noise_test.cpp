// The noise floor read from the data alone, against the error the data really carry (the
// measurement against the true shot it was made from).
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/noise.h"
#include "carom/diagnose/synth.h"
#include "fixtures.h"

using namespace carom;

namespace {
// white runs two rails and slows to rest: long slow stretches, where a tracker that keeps a row
// only when the ball moved far enough skips rows
const char* kTwoRails = R"({
  "table": {"preset": "han2005"},
  "balls": [ {"id": "white", "pos": [0.50, 0.30]}, {"id": "red", "pos": [2.00, 1.10]} ],
  "shot": {"ball": "white", "speed": 2.5, "aim_deg": 20, "cue_point": "C"},
  "physics": {"preset": "han2005"}
})";

// RMS of the 2-D error of the measurement against the shot it was made from, m
double trueError(const Simulation& shot, const Measurement& m, const Model& model) {
  const SampleSet ss = flattenSamples(m, shot.ids);
  Eigen::VectorXd r;
  positionResiduals(model, shot, ss, 0.0, r);
  return std::sqrt(r.squaredNorm() / double(ss.t.size()));
}
}  // namespace

TEST_CASE("noise floor of tracking-like rows: the error the kept rows carry", "[diagnose][noise]") {
  const Scene sc = test::scene(kTwoRails);
  const Simulation shot = test::run(sc);
  double sumRatio = 0.0;
  int n = 0;
  for (const double noise : {0.8e-3, 1.5e-3, 2.0e-3})
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      SynthOptions so;
      so.noise = noise;
      so.fps = 50.0;
      so.round = 0.001;
      so.minMove = 0.002;
      so.seed = seed;
      const Measurement m = synthesize(sc.model, shot, so);
      const double truth = trueError(shot, m, sc.model);
      const NoiseEstimate e = estimateNoise(m);
      INFO("noise " << noise * 1e3 << " mm, seed " << seed << ": estimate " << e.rms * 1e3 << " mm, true error "
                    << truth * 1e3 << " mm");
      // one estimate: the mean square on the grid (the median of residuals of positions on 1 mm
      // steps took few distinct values, steps of a quarter of a millimetre, and missed by up to
      // 25 %; measured now: 0.95-1.07 of the true error)
      CHECK(e.rms == Approx(truth).epsilon(0.10));
      sumRatio += e.rms / truth;
      ++n;
    }
  // on average unbiased (the rows a slow ball keeps were chosen by their noise: counted, they put
  // the estimate 5-19 % above the true error on every one of these nine)
  CHECK(sumRatio / n == Approx(1.0).epsilon(0.06));
}
