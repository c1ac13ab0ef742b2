// carom compare: a fitted strike kept as a scene (--write-scene) reproduces the comparison;
// a fit's physics (--physics) is the one compared; a scene without a strike is refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/cli_helpers.h"

using namespace carom::test;

namespace {
// a synthetic measurement of the bundled three-cushion shot with a livelier ball-ball impact hidden
std::string synthMeasurement(const std::filesystem::path& dir, const std::string& hidden = "") {
  const std::string m = (dir / "measured.csv").string();
  const CliRun r = runCarom(
      "synth " + sceneFile("han2005_three_cushion.json") + hidden + " --noise 0.001 --fps 60 --seed 5 -o " + m, dir);
  REQUIRE(r.rc == 0);
  return m;
}
}  // namespace

TEST_CASE("compare --write-scene keeps the fitted strike: the scene reproduces the RMSE", "[cli]") {
  const auto dir = tempDir("cli_compare_write");
  const std::string m = synthMeasurement(dir);
  const std::string fitted = (dir / "fitted.json").string();
  const CliRun a = runCarom("compare " + sceneFile("han2005_three_cushion.json") + " " + m +
                                " --fit-initial --report " + (dir / "r1").string() + " --write-scene " + fitted,
                            dir);
  INFO(a.err);
  REQUIRE(a.rc == 0);
  const nlohmann::json r1 = readJson(dir / "r1" / "report.json");
  REQUIRE(r1["fit"].contains("speed_mps"));
  // the written scene carries the fitted strike as its shot
  const nlohmann::json s = readJson(fitted);
  CHECK(s["shot"]["speed"].get<double>() == r1["fit"]["speed_mps"].get<double>());
  CHECK(s["balls"] == readJson(sceneFile("han2005_three_cushion.json"))["balls"]);
  // compared again at the fit's clock offset, without any fitting: the same error
  char off[64];
  std::snprintf(off, sizeof off, "%.17g", r1["time_offset_s"].get<double>());
  const CliRun b =
      runCarom("compare " + fitted + " " + m + " --time-offset " + off + " --report " + (dir / "r2").string(), dir);
  REQUIRE(b.rc == 0);
  const nlohmann::json r2 = readJson(dir / "r2" / "report.json");
  CHECK(r2["rmse_m"].get<double>() == Approx(r1["rmse_m"].get<double>()).epsilon(1e-9));
  // and it simulates like any scene
  CHECK(runCarom("simulate " + fitted, dir).rc == 0);
}

TEST_CASE("compare --physics sets a fit.json's parameters on the scene's model", "[cli]") {
  const auto dir = tempDir("cli_compare_physics");
  // hidden: a constant rail restitution of 0.75; compared with and without being told
  const std::string m = synthMeasurement(dir, " --effect e_rail=0.75");
  std::ofstream(dir / "fit.json") << R"({"params": {"e_rail": {"value": 0.75, "unit": "-"}}})";
  const std::string scene = sceneFile("han2005_three_cushion.json");
  const CliRun base = runCarom("compare " + scene + " " + m + " --report " + (dir / "base").string(), dir);
  const CliRun told = runCarom("compare " + scene + " " + m + " --physics " + (dir / "fit.json").string() +
                                   " --report " + (dir / "told").string(),
                               dir);
  REQUIRE(base.rc == 0);
  REQUIRE(told.rc == 0);
  const double rmseBase = readJson(dir / "base" / "report.json")["rmse_m"].get<double>();
  const double rmseTold = readJson(dir / "told" / "report.json")["rmse_m"].get<double>();
  INFO("baseline " << rmseBase << " m, with the hidden physics " << rmseTold << " m");
  // the scene's own strike is the true one: with the true physics only the 1 mm noise is left
  CHECK(rmseTold < 0.0015);
  CHECK(rmseBase > 5 * rmseTold);
}

TEST_CASE("compare warns on a clock in ms and on a measurement of another scene", "[cli]") {
  const auto dir = tempDir("cli_compare_warn");
  const std::string scene = sceneFile("han2005_one_cushion.json");
  const std::string m = (dir / "measured.csv").string();
  REQUIRE(runCarom("synth " + scene + " --noise 0.001 --fps 20 -o " + m, dir).rc == 0);
  // the same rows with times in ms
  std::string ms;
  {
    std::istringstream in(slurp(m));
    std::string line;
    std::getline(in, line);
    ms = line + "\n";
    while (std::getline(in, line)) {
      const size_t c = line.find(',');
      ms += std::to_string(std::stod(line.substr(0, c)) * 1000.0) + line.substr(c) + "\n";
    }
  }
  std::ofstream(dir / "ms.csv") << ms;
  // (the shot lasts 10.8 s: in ms its times span 10 800 "s", past the hour a measurement may
  // span, so it is refused naming the line; a clock in ms over a span under the hour only warns)
  const CliRun a =
      runCarom("compare " + scene + " " + (dir / "ms.csv").string() + " --report " + (dir / "a").string(), dir);
  CHECK(a.rc == 1);
  CHECK(a.err.find("carom: error: ") != std::string::npos);
  CHECK(a.err.find("times in ms") != std::string::npos);
  CHECK(!std::filesystem::exists(dir / "a"));
  std::ofstream(dir / "ms_short.csv") << "t,ball,x,y\n0,white,0.5,0.35\n100,white,0.5,0.35\n";
  const CliRun a2 =
      runCarom("compare " + scene + " " + (dir / "ms_short.csv").string() + " --report " + (dir / "a2").string(), dir);
  CHECK(a2.rc == 0);
  CHECK(a2.err.find("carom: warning:") != std::string::npos);
  CHECK(a2.err.find("in ms") != std::string::npos);
  // the measurement against a scene with its balls elsewhere
  std::ofstream(dir / "other.json")
      << R"({"balls": [{"id": "white", "pos": [1.5, 0.9]}, {"id": "red", "pos": [0.5, 1.0]}],
    "shot": {"ball": "white", "speed": 2, "aim_deg": 180}})";
  const CliRun b =
      runCarom("compare " + (dir / "other.json").string() + " " + m + " --report " + (dir / "b").string(), dir);
  INFO(b.err);
  CHECK(b.rc == 0);
  CHECK(b.err.find("far from their scene positions") != std::string::npos);
  // the right scene: no warning
  const CliRun c = runCarom("compare " + scene + " " + m + " --report " + (dir / "c").string(), dir);
  CHECK(c.err.find("warning") == std::string::npos);
}

TEST_CASE("compare --fit-initial blames the first cushion when only the rail law is wrong", "[cli]") {
  // the shipped measurement: the bundled shot with the strike and the cloth exact and a
  // constant rail restitution hidden, so the model is right until white's first cushion
  const std::filesystem::path dir = tempDir("compare_blames_rail");
  const CliRun r = runCarom("compare " + sceneFile("han2005_three_cushion.json") + " " +
                                sceneFile("han2005_three_cushion_measured.csv") + " --fit-initial --report " +
                                (dir / "rep").string(),
                            dir);
  REQUIRE(r.rc == 0);
  const nlohmann::json j = readJson(dir / "rep" / "report.json");
  CHECK(j["first_divergence"]["event"] == "1st cushion of white (bottom)");
  CHECK(std::abs(j["time_offset_s"].get<double>()) < 0.002);  // the data's clock starts at the strike
}
