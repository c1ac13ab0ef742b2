// `carom empirical` writes its five figures into OUT.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "cli/cli_helpers.h"

TEST_CASE("empirical: the figures are written into OUT", "[cli][empirical][figures]") {
  namespace fs = std::filesystem;
  const fs::path dir = carom::test::tempDir("empirical_figures");
  const std::string scene = carom::test::sceneFile("han2005_three_cushion.json");
  const std::string meas = (dir / "m.csv").string(), out = (dir / "out").string();
  REQUIRE(carom::test::runCli("synth " + scene + " --noise 0.001 --seed 3 -o " + meas) == 0);
  const carom::test::CliRun run =
      carom::test::runCarom("empirical " + scene + " " + meas + " --out " + out + " --fit", dir);
  REQUIRE(run.rc == 0);
  const bool png = carom::test::hasRenderer(dir);
  for (const char* f : {"rebound_ratio", "rebound_angle", "throw", "deceleration"})
    CHECK(fs::is_regular_file(fs::path(out) / (std::string(f) + (png ? ".png" : ".svg"))));
  CHECK(fs::is_regular_file(fs::path(out) / "field.png") == png);
  CHECK(run.out.find("figures: rebound_ratio") != std::string::npos);
  // nothing but the folder itself next to OUT
  int left = 0;
  for (const auto& e : fs::directory_iterator(dir))
    left += e.path().filename().string().find(".tmp-") != std::string::npos;
  CHECK(left == 0);
}
