// carom fit --out writes a report of the fit and each shot's comparison under the fitted physics;
// --write-scenes keeps each fitted strike as a scene that reproduces the fit's error.
#include <catch2/catch.hpp>

#include <fstream>

#include "cli/cli_helpers.h"

using namespace carom::test;

TEST_CASE("fit --out writes report.md and the shot's comparison; --write-scenes reproduces the RMSE", "[cli]") {
  const auto dir = tempDir("cli_fit_outputs");
  const std::string scene = sceneFile("han2005_three_cushion.json");
  const std::string m = (dir / "measured.csv").string();
  // hidden: a slower cloth; fitted with the scene's own strike held
  REQUIRE(runCarom("synth " + scene + " --effect mu_cloth=0.08 --noise 0.001 --fps 60 --seed 2 -o " + m, dir).rc == 0);
  const CliRun r = runCarom("fit " + scene + " " + m + " --params mu_cloth -q --out " + (dir / "fit").string() +
                                " --write-scenes " + (dir / "scenes").string(),
                            dir);
  INFO(r.out << r.err);
  REQUIRE(r.rc == 0);
  const nlohmann::json fit = readJson(dir / "fit" / "fit.json");
  CHECK(fit["params"]["mu_cloth"]["value"].get<double>() == Approx(0.08).margin(0.002));
  REQUIRE(fit["shots"].size() == 1);
  const std::string name = fit["shots"].begin().key();
  const nlohmann::json& shot = fit["shots"][name];
  // the report of the fit, and the shot compared under the fitted physics
  const std::string md = slurp((dir / "fit" / "report.md").string());
  CHECK(md.find("mu_cloth") != std::string::npos);
  CHECK(md.find("shots/" + name + "/report.md") != std::string::npos);
  const nlohmann::json rep = readJson(dir / "fit" / "shots" / name / "report.json");
  CHECK(rep["rmse_m"].get<double>() == Approx(shot["rmse_m"].get<double>()).epsilon(1e-6));
  // the written scene has the fitted physics and strike: compared at the fit's clock offset it
  // gives the fit's error with nothing fitted
  const auto written = dir / "scenes" / (name + ".json");
  const nlohmann::json s = readJson(written);
  CHECK(s["physics"]["params"]["mu_cloth"].get<double>() == fit["params"]["mu_cloth"]["value"].get<double>());
  char off[64];
  std::snprintf(off, sizeof off, "%.17g", shot["time_offset_s"].get<double>());
  const CliRun c = runCarom(
      "compare " + written.string() + " " + m + " --time-offset " + off + " --report " + (dir / "again").string(), dir);
  REQUIRE(c.rc == 0);
  CHECK(readJson(dir / "again" / "report.json")["rmse_m"].get<double>() ==
        Approx(shot["rmse_m"].get<double>()).epsilon(1e-6));
}
