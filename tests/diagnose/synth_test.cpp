// Synthetic measurements that look like a tracker's: positions on a grid, rows only when a ball
// moved.
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/diagnose/noise.h"
#include "carom/diagnose/synth.h"
#include "fixtures.h"

using namespace carom;

namespace {
// white runs along y = 0.30 between the short rails; red rests far from its path
const char* kAlongTheRail = R"({
  "table": {"preset": "han2005"},
  "balls": [ {"id": "white", "pos": [0.50, 0.30]}, {"id": "red", "pos": [2.00, 1.10]} ],
  "shot": {"ball": "white", "speed": 2.0, "aim_deg": 0, "cue_point": "C"},
  "physics": {"preset": "han2005"}
})";

bool onGrid(double c, double grid) { return std::abs(c / grid - std::round(c / grid)) < 1e-6; }
}  // namespace

TEST_CASE("synth: rounding and a minimum move make tracking-like rows", "[diagnose][synth]") {
  const Scene sc = test::scene(kAlongTheRail);
  const Simulation shot = test::run(sc);
  const double noise = GENERATE(0.0, 0.001);
  SynthOptions so;
  so.noise = noise;
  so.fps = 50.0;
  so.seed = 5;
  so.round = 0.001;
  so.minMove = 0.002;
  const Measurement m = synthesize(sc.model, shot, so);
  const SynthOptions every = [&] {
    SynthOptions e = so;
    e.minMove = 0.0;
    return e;
  }();
  const Measurement all = synthesize(sc.model, shot, every);
  REQUIRE(m.tracks.size() == 2);
  for (const Track& tr : m.tracks) {
    const Track* full = all.find(tr.ball);
    REQUIRE(full);
    // the first and last rows are always kept
    CHECK(tr.t0() == full->t0());
    CHECK(tr.t1() == full->t1());
    for (size_t k = 0; k < tr.samples.size(); ++k) {
      CHECK(onGrid(tr.samples[k].p.x(), so.round));
      CHECK(onGrid(tr.samples[k].p.y(), so.round));
      // every kept step but the one to the last row is at least minMove long
      if (k > 0 && k + 1 < tr.samples.size())
        CHECK((tr.samples[k].p - tr.samples[k - 1].p).norm() >= so.minMove - 1e-12);
    }
  }
  // noise-free, the ball at rest has exactly its first and last rows; the moving one has many
  if (noise == 0.0) {
    CHECK(m.find("red")->samples.size() == 2);
    CHECK(m.find("white")->samples.size() > 20);
  }
}

TEST_CASE("synth: without rounding and minimum move every frame is kept", "[diagnose][synth]") {
  const Scene sc = test::scene(kAlongTheRail);
  const Simulation shot = test::run(sc);
  SynthOptions so;
  so.fps = 50.0;
  const Measurement m = synthesize(sc.model, shot, so);
  // frames k = 0 .. ceil((rest + after) fps)
  const double frames = std::ceil((shot.restTime + so.after) * so.fps) + 1.0;
  CHECK(double(m.find("red")->samples.size()) == frames);
  CHECK(double(m.find("white")->samples.size()) == frames);
}

TEST_CASE("noise floor of rounded positions: at least the grid's own error", "[diagnose][synth]") {
  const Scene sc = test::scene(kAlongTheRail);
  const Simulation shot = test::run(sc);
  SynthOptions so;
  so.noise = 0.0;  // nothing but the rounding
  so.fps = 50.0;
  so.round = 0.001;
  so.minMove = 0.002;
  const Measurement m = synthesize(sc.model, shot, so);
  const NoiseEstimate e = estimateNoise(m);
  CHECK(e.grid == Approx(0.001).epsilon(1e-6));
  // a uniform error on a 1 mm grid: 1 mm / sqrt(12) per axis, 1 mm / sqrt(6) as 2-D RMS
  CHECK(e.rms >= 0.001 / std::sqrt(6.0) * (1.0 - 1e-9));
  CHECK(e.rms < 0.0006);
  // positions off any grid: none found
  so.round = 0.0;
  so.noise = 0.001;
  CHECK(estimateNoise(synthesize(sc.model, shot, so)).grid == 0.0);
}
