// carom diagnose --dataset as a user runs it: bad datasets refused with one line naming the
// shot, --skip-bad going on and listing what it left out, and every output written.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "cli_helpers.h"

using namespace carom::test;
namespace fs = std::filesystem;

namespace {
// DIR/shots/NAME/ with the scene and a measurement synthesized from it
void addShot(const fs::path& dir, const std::string& name, const std::string& scene, const fs::path& work) {
  const fs::path shot = dir / "shots" / name;
  fs::create_directories(shot);
  fs::copy_file(sceneFile(scene), shot / "scene.json", fs::copy_options::overwrite_existing);
  REQUIRE(runCarom("synth " + (shot / "scene.json").string() + " --noise 0.001 --fps 60 --seed 3 -o " +
                       (shot / "measured.csv").string(),
                   work)
              .rc == 0);
}
}  // namespace

TEST_CASE("diagnose --dataset: a bad dataset is one line naming the shot, exit 1, no report", "[cli][dataset]") {
  const fs::path dir = tempDir("diag_dataset_bad");
  const fs::path data = dir / "data";
  fs::create_directories(data);
  // no shots/ folder at all
  CliRun r = runCarom("diagnose --dataset " + data.string() + " --report " + (dir / "out").string(), dir);
  CHECK(r.rc == 1);
  CHECK(r.err.find("shots/") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(!fs::exists(dir / "out"));
  // a shot without its measurement
  addShot(data, "001", "han2005_one_cushion.json", dir);
  fs::create_directories(data / "shots" / "002");
  fs::copy_file(sceneFile("han2005_two_cushion.json"), data / "shots" / "002" / "scene.json");
  r = runCarom("diagnose --dataset " + data.string() + " --report " + (dir / "out").string(), dir);
  CHECK(r.rc == 1);
  CHECK(r.err.find("002") != std::string::npos);
  CHECK(r.err.find("measured.csv") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(!fs::exists(dir / "out"));
  // a shot whose scene does not load
  std::ofstream(data / "shots" / "002" / "measured.csv") << "t,ball,x,y\n0,white,0.5,0.5\n";
  std::ofstream(data / "shots" / "002" / "scene.json") << "{\"balls\": [";
  r = runCarom("diagnose --dataset " + data.string() + " --report " + (dir / "out").string(), dir);
  CHECK(r.rc == 1);
  CHECK(r.err.find("002") != std::string::npos);
  CHECK(!fs::exists(dir / "out"));
}

TEST_CASE("diagnose --dataset --skip-bad: goes on, lists the shot left out, writes every output", "[cli][dataset]") {
  const fs::path dir = tempDir("diag_dataset_skip");
  const fs::path data = dir / "data";
  addShot(data, "001", "han2005_one_cushion.json", dir);
  addShot(data, "002", "han2005_two_cushion.json", dir);
  fs::create_directories(data / "shots" / "003");  // empty shot folder
  const fs::path out = dir / "out";
  const CliRun r = runCarom(
      "diagnose --dataset " + data.string() + " --skip-bad --only e_rail --report " + out.string() + " -q", dir);
  INFO(r.err);
  REQUIRE(r.rc == 0);
  const std::string last = r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1);
  CHECK(last == "no missing effect\n");
  const nlohmann::json rep = readJson(out / "report.json");
  REQUIRE(rep["skipped"].size() == 1);
  CHECK(rep["skipped"][0].get<std::string>().rfind("003", 0) == 0);
  CHECK(rep["shots"] == 2);
  CHECK(rep["ladder"][0].contains("validation_cue_ball_rmse"));
  // fit.json holds every shot's strike: fit --physics reads it back
  const nlohmann::json fit = readJson(out / "fit.json");
  CHECK(fit["shots"].contains("001"));
  CHECK(fit["shots"].contains("002"));
  CHECK(fs::exists(out / "report.md"));
  CHECK(fs::exists(out / "worst" / "001" / "report.md"));
  if (hasRenderer(dir)) CHECK(fs::exists(out / "ladder_cdf.png"));
}
