// carom diagnose on one shot: --hold-initial keeps the scene's given start, the report folder gets a
// fit.json like carom fit's, --write-scene writes the scene with the verdict's physics, and a
// tracker's time-correlated error is part of the floor.
#include <catch2/catch.hpp>

#include <fstream>

#include "cli/cli_helpers.h"

using namespace carom::test;

namespace {
// the last line of a command's output
std::string lastLine(const std::string& out) {
  std::string s = out;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  return s.substr(s.rfind('\n') + 1);
}
}  // namespace

TEST_CASE("diagnose --hold-initial on given velocities and spins; fit.json and --write-scene apply the verdict",
          "[cli][diagnose]") {
  const auto dir = tempDir("cli_diagnose_held");
  // white starts with a velocity and spin as given (no strike): a strike refitted from scratch
  // could absorb part of the slope, the held start cannot
  const std::string scene = (dir / "given.json").string();
  std::ofstream(scene) << R"({
    "table": {"preset": "han2005"},
    "balls": [ {"id": "white", "pos": [0.60, 0.40], "vel": [1.7, 0.8], "spin": [-12, 30, 25]},
               {"id": "yellow", "pos": [1.90, 0.95]}, {"id": "red", "pos": [0.95, 1.0]} ],
    "physics": {"preset": "han2005"}
  })";
  const std::string m = (dir / "measured.csv").string();
  REQUIRE(runCarom("synth " + scene + " --effect table_slope:slope_y=8e-4 --noise 0.0007 --fps 100 --seed 5 -o " + m,
                   dir)
              .rc == 0);
  const std::string out = (dir / "verdict.json").string();
  const CliRun r = runCarom("diagnose " + scene + " " + m + " --hold-initial --only table_slope,mu_cloth,e_ball -q "
                                "--report " + (dir / "report").string() + " --write-scene " + out,
                            dir);
  INFO(r.out << r.err);
  REQUIRE(r.rc == 0);
  CHECK(lastLine(r.out) == "most likely missing: table_slope");
  CHECK(r.out.find("the scene's initial state held") != std::string::npos);
  // fit.json of the last rung, as carom fit writes it
  const nlohmann::json fit = readJson(dir / "report" / "fit.json");
  CHECK(fit["params"]["slope_y"]["value"].get<double>() == Approx(8e-4).epsilon(0.1));
  CHECK(fit["worse_than_baseline"] == false);
  const nlohmann::json rep = readJson(dir / "report" / "report.json");
  CHECK(rep["worse_than_baseline"] == false);
  // the written scene: the given start kept, the verdict's law on at its fitted value
  const nlohmann::json s = readJson(out);
  CHECK_FALSE(s.contains("shot"));
  CHECK(s["balls"][0]["spin"][2].get<double>() == 25.0);
  REQUIRE(s["physics"]["effects"].size() == 1);
  CHECK(s["physics"]["effects"][0]["name"] == "table_slope");
  CHECK(s["physics"]["effects"][0]["params"]["slope_y"].get<double>() ==
        fit["params"]["slope_y"]["value"].get<double>());
  // one command to the applied verdict: fitting the clock offset alone on it gives the last rung's error
  const CliRun f = runCarom("fit " + out + " " + m + " --hold-initial --params none -q --out " + (dir / "again").string(), dir);
  INFO(f.out << f.err);
  REQUIRE(f.rc == 0);
  CHECK(readJson(dir / "again" / "fit.json")["rmse_m"].get<double>() ==
        Approx(rep["final_rmse_m"].get<double>()).epsilon(0.02));
}

TEST_CASE("diagnose: a control with a tracker's time-correlated error reads no missing effect", "[cli][diagnose]") {
  const auto dir = tempDir("cli_diagnose_ar_control");
  const std::string scene = sceneFile("han2005_three_cushion.json");
  const std::string m = (dir / "measured.csv").string();
  // tracking-like rows with an AR(1) error of 1.5 mm per axis and 0.3 s on every ball
  REQUIRE(runCarom("synth " + scene + " --fps 50 --noise 0.0005 --round 0.001 --min-move 0.002 --ar-sd 0.0015 "
                   "--ar-tau 0.3 --seed 2 -o " + m,
                   dir)
              .rc == 0);
  // the strike held as the scene gives it (the drift of the balls at rest would mislead a strike fit)
  const CliRun r = runCarom("diagnose " + scene + " " + m + " --hold-initial -q --report " + (dir / "report").string(), dir);
  INFO(r.out << r.err);
  REQUIRE(r.rc == 0);
  CHECK(lastLine(r.out) == "no missing effect");
  const nlohmann::json rep = readJson(dir / "report" / "report.json");
  REQUIRE(rep.contains("correlated_noise"));
  CHECK(rep["correlated_noise"]["sd_m"].get<double>() == Approx(1.5e-3).epsilon(0.4));
}
