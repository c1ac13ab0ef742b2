// `carom compare` end to end: a trajectory written by `carom simulate`, noise added here, the
// report's files and the keys other tools rely on, and the errors bad input gives.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "carom/measure/formats.h"
#include "fixtures.h"

using namespace carom;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
const char* kScene = R"({"table": {"preset": "match"},
  "balls": [{"id": "white", "pos": [0.45, 1.05]}, {"id": "red", "pos": [1.55, 1.20]},
            {"id": "yellow", "pos": [2.40, 0.30]}],
  "shot": {"ball": "white", "stroke_force": 400, "aim_deg": 37, "cue_point": "RF"},
  "physics": {"preset": "match"}})";
const char* kBlank = R"({"table": {"preset": "match"},
  "balls": [{"id": "white", "pos": [0.45, 1.05]}, {"id": "red", "pos": [1.55, 1.20]},
            {"id": "yellow", "pos": [2.40, 0.30]}], "physics": {"preset": "match"}})";

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// simulate with the CLI at `fps`, then noise (1 mm), every 7th frame dropped, clock shifted
fs::path measured(const fs::path& dir, double fps) {
  write(dir / "scene.json", kScene);
  REQUIRE(test::runCli("simulate " + (dir / "scene.json").string() + " --fps " + std::to_string(fps) + " --out " +
                       (dir / "traj.csv").string()) == 0);
  Measurement traj = readMeasurement((dir / "traj.csv").string());  // extra columns are ignored
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.001);
  for (Track& t : traj.tracks) {
    std::vector<TrackSample> kept;
    for (size_t i = 0; i < t.samples.size(); ++i)
      if (i % 7 != 3) kept.push_back({t.samples[i].t + 0.25, t.samples[i].p + Vec2(n(rng), n(rng))});
    t.samples = kept;
  }
  std::ofstream out(dir / "measured.csv");
  writeCaromCsv(out, traj);
  return dir / "measured.csv";
}

json readJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}
}  // namespace

TEST_CASE("carom compare writes report.md, report.json and the figures", "[diagnose][cli]") {
  const fs::path dir = test::tempDir("compare_report");
  const fs::path m = measured(dir, 120.0);
  write(dir / "blank.json", kBlank);
  const std::string out = (dir / "out.txt").string(), err = (dir / "err.txt").string();
  REQUIRE(test::runCli("compare " + (dir / "blank.json").string() + " " + m.string() +
                           " --fit-initial --fit-window -1 --report " + (dir / "rep").string(),
                       out, err) == 0);
  for (const char* f : {"report.md", "report.json"}) CHECK(fs::exists(dir / "rep" / f));
  const json j = readJson(dir / "rep" / "report.json");
  // the interface of the report
  REQUIRE(j.contains("rmse_m"));
  CHECK(j["rmse_m"].is_number());
  CHECK(j["rmse_m"].get<double>() > 0.0);
  for (const char* b : {"white", "red", "yellow"}) {
    REQUIRE(j["balls"].contains(b));
    CHECK(j["balls"][b]["rmse_m"].is_number());
    REQUIRE(j["initial_state"].contains(b));
    CHECK(j["initial_state"][b]["pos"].size() == 2);
    CHECK(j["initial_state"][b]["vel"].size() == 2);
    CHECK(j["initial_state"][b]["spin"].size() == 3);
  }
  CHECK(j["noise_floor_m"].get<double>() == Approx(std::sqrt(2.0) * 0.001).epsilon(0.15));
  CHECK(j["rmse_m"].get<double>() < 1.2 * j["noise_floor_m"].get<double>());
  REQUIRE(j.contains("first_divergence"));
  CHECK(j["first_divergence"].is_null());
  REQUIRE(j["events"].is_array());
  REQUIRE(!j["events"].empty());
  int matched = 0;
  for (const json& e : j["events"]) {
    CHECK(e.contains("measured"));
    CHECK(e.contains("simulated"));
    matched += e["matched"].get<bool>();
  }
  CHECK(matched >= 4);
  CHECK(j["three_cushion"]["sequence_matches"].get<bool>());
  // the fitted white leaves in the scene's direction (37 deg)
  const json v = j["initial_state"]["white"]["vel"];
  CHECK(std::atan2(v[1].get<double>(), v[0].get<double>()) * 180 / M_PI == Approx(37.0).margin(0.5));
  const std::string md = test::slurp((dir / "rep" / "report.md").string());
  CHECK(md.find("RMSE") != std::string::npos);
  CHECK(md.find("Initial state") != std::string::npos);
  CHECK(md.find("noise floor") != std::string::npos);
  // figures: drawn when carom has the renderer, else the report says why there are none
  if (!fs::exists(dir / "rep" / "paths.png")) CHECK(md.find("without the renderer") != std::string::npos);
  else
    for (const char* f : {"error.png", "error.svg"}) CHECK(fs::exists(dir / "rep" / f));
}

TEST_CASE("a perturbed model is reported as diverging, with exit code 0", "[diagnose][cli]") {
  const fs::path dir = test::tempDir("compare_diverge");
  const fs::path m = measured(dir, 60.0);
  write(dir / "bouncy.json",
        std::string(kScene).replace(std::string(kScene).find("\"preset\": \"match\"}}"),
                                    std::string("\"preset\": \"match\"}}").size(),
                                    "\"preset\": \"match\", \"params\": {\"e_rail\": 0.9}}}"));
  REQUIRE(test::runCli("compare " + (dir / "bouncy.json").string() + " " + m.string() +
                       " --time-offset 0.25 --report " + (dir / "rep").string()) == 0);
  const json j = readJson(dir / "rep" / "report.json");
  REQUIRE(j["first_divergence"].is_object());
  CHECK(j["first_divergence"]["event"].get<std::string>().find("1st cushion of white") == 0);
  CHECK(j["first_divergence"]["ball"] == "white");
  CHECK(j["first_divergence"]["t"].is_number());
  CHECK(j["rmse_m"].get<double>() > 3 * j["noise_floor_m"].get<double>());
}

TEST_CASE("bad measurement input: a clear error or a reported gap, never a crash", "[diagnose][cli]") {
  const fs::path dir = test::tempDir("compare_bad");
  write(dir / "scene.json", kBlank);
  const std::string scene = (dir / "scene.json").string();
  auto run = [&](const std::string& csv, const std::string& extra = "") {
    write(dir / "m.csv", csv);
    const int rc = test::runCli(
        "compare " + scene + " " + (dir / "m.csv").string() + " " + extra + " --report " + (dir / "rep").string(),
        (dir / "out.txt").string(), (dir / "err.txt").string());
    return std::make_pair(rc, test::slurp((dir / "err.txt").string()));
  };
  auto [rc1, e1] = run("t,ball,x,y\n0,white,0.45,1.05\n0,pink,1,1\n");
  CHECK(rc1 == 1);
  CHECK(e1.find("unknown ball id \"pink\"") != std::string::npos);
  auto [rc2, e2] = run("t,ball,x,y\n0,white,45,105\n0.1,white,46,105\n");
  CHECK(rc2 == 1);
  CHECK(e2.find("outside") != std::string::npos);
  auto [rc3, e3] = run("t,ball,u,v\n0,white,1,2\n", "--format pixel --corners 0,0,100,0,200,0,0,100");
  CHECK(rc3 == 1);
  CHECK(e3.find("collinear") != std::string::npos);
  auto [rc4, e4] = run("t,ball,x,y\n0,white,NaN,NaN\n");
  CHECK(rc4 == 1);
  CHECK(e4.find("no usable") != std::string::npos);
  // unsorted rows, duplicates and a ball never seen: the comparison runs and says so
  fs::remove_all(dir / "rep");
  auto [rc5, e5] =
      run("t,ball,x,y\n0.2,white,0.45,1.05\n0,white,0.45,1.05\n0,white,0.45,1.05\n0.1,red,1.55,1.2\n"
          "0.3,red,NaN,\n0.1,white,0.45,1.05\n");
  CHECK(rc5 == 0);
  const json j = readJson(dir / "rep" / "report.json");
  std::string notes;
  for (const json& n : j["notes"]) notes += n.get<std::string>() + "\n";
  CHECK(notes.find("not in time order") != std::string::npos);
  CHECK(notes.find("duplicated") != std::string::npos);
  CHECK(notes.find("yellow") != std::string::npos);  // no track for yellow
  CHECK(j["balls"]["white"]["rmse_m"].get<double>() < 1e-9);
  CHECK_FALSE(j["balls"].contains("yellow"));
}
