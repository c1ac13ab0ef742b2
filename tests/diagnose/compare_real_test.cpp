// The comparison on real tracked three-cushion shots (shared/data/real3c, not part of carom):
// reading, strike fit and its speed. Skipped with a message when the data is absent.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/measure/formats.h"
#include "fixtures.h"

using namespace carom;
namespace fs = std::filesystem;

namespace {
// CAROM_REAL3C, else ../shared/data/real3c beside the source tree
fs::path real3c() {
  if (const char* e = std::getenv("CAROM_REAL3C")) return e;
  return fs::path(CAROM_SOURCE_DIR) / ".." / "shared" / "data" / "real3c";
}

// the cue ball of a shot from shots.csv ("" when not listed)
std::string cueBall(const fs::path& dir, const std::string& shot) {
  std::ifstream in(dir / "shots.csv");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(shot + ",", 0) == 0) {
      std::istringstream s(line);
      std::string id, cue;
      std::getline(s, id, ',');
      std::getline(s, cue, ',');
      return cue;
    }
  return "";
}

// a real shot's scene and its measurement, checked against the scene
struct RealShot {
  Scene sc;
  Measurement m;
};
RealShot loadRealShot(const fs::path& d) {
  RealShot r{loadScene((d / "scene.json").string()), readMeasurement((d / "measured.csv").string())};
  checkAgainstScene(r.m, r.sc.model, r.sc.initial.ids);
  return r;
}
}  // namespace

TEST_CASE("real shots: the strike is fitted to the cue ball, fast", "[diagnose][real3c]") {
  const fs::path dir = real3c();
  if (!fs::exists(dir / "shots")) {
    WARN("real3c data not found at " << dir.string() << " (set CAROM_REAL3C): skipped");
    return;
  }
  // a long shot (16.5 s) and two ordinary ones, white and yellow cue balls
  for (const std::string shot : {"058", "001", "011"}) {
    const auto [sc, m] = loadRealShot(dir / "shots" / shot);
    CompareRunOptions ro;
    ro.fitInitial = true;
    const CompareRun run = compareScene(sc, m, ro);
    REQUIRE(run.fit.has_value());
    REQUIRE(run.fit->ok);
    INFO("shot " << shot << ": cue rmse " << run.comparison.rmse << " m, fit " << run.fit->seconds << " s");
    CHECK(sc.initial.ids[size_t(run.fit->ball)] == cueBall(dir, shot));
    CHECK(run.usedFit);
    CHECK(run.fit->rmse < run.fit->rmseGuess);
    CHECK(run.comparison.noiseFloor > 0.0);
    CHECK(run.comparison.noiseFloor < 0.003);  // positions rounded to about 1 mm
#if !defined(__SANITIZE_ADDRESS__) && defined(NDEBUG)
    CHECK(run.fit->seconds < 0.5);
#endif
  }
}

// The ring of aims is one more start, never a replacement: where the first moving rows show the
// aim, a wrong aim that fits the first events better under the model's approximate physics must
// not win over the rows' aim on the whole window. On these shots it did (40-100 mm with the
// rows' aim, 260-400 mm with the ring's).
TEST_CASE("real shots: the ring of aims never leaves the strike fit worse", "[diagnose][real3c]") {
  const fs::path dir = real3c();
  if (!fs::exists(dir / "shots")) {
    WARN("real3c data not found at " << dir.string() << " (set CAROM_REAL3C): skipped");
    return;
  }
  for (const std::string shot : {"013", "079", "170"}) {
    const auto [sc, m] = loadRealShot(dir / "shots" / shot);
    InitialFitOptions withRing, without;
    without.aimRing = false;
    const InitialFit a = fitInitialState(sc.model, sc.initial, m, withRing);
    const InitialFit b = fitInitialState(sc.model, sc.initial, m, without);
    REQUIRE(a.ok);
    REQUIRE(b.ok);
    INFO("shot " << shot << ": with the ring " << a.rmse << " m (aim " << a.strike.aimDeg << "), without " << b.rmse
                 << " m (aim " << b.strike.aimDeg << ")");
    CHECK(a.rmse <= b.rmse * (1.0 + 1e-9));
  }
}
