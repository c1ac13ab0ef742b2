// carom simulate: the JSON summary against the library's own reading, and the warning on
// cushion impacts beyond the speeds where Han's Eq. 26 was measured.
#include <catch2/catch.hpp>

#include <fstream>

#include "carom/physics/rail_range.h"
#include "carom/physics/three_cushion.h"
#include "cli/cli_helpers.h"

using namespace carom;
using namespace carom::test;

TEST_CASE("simulate --json holds the summary: events, cushions with diamonds, hits, point, rest", "[cli]") {
  const auto dir = tempDir("cli_sim_json");
  const std::string scene = sceneFile("han2005_three_cushion.json");
  const CliRun r = runCarom("simulate " + scene + " --json " + (dir / "s.json").string(), dir);
  REQUIRE(r.rc == 0);
  const nlohmann::json j = readJson(dir / "s.json");
  // the same shot through the library
  const Scene sc = loadScene(scene);
  const Simulation shot = test::run(sc);
  const ThreeCushionReading rd = readThreeCushion(sc.model, shot, sc.cueBall);
  CHECK(j["events"] == shot.events.size());
  CHECK(j["rest_time_s"].get<double>() == Approx(shot.restTime).margin(1e-12));
  CHECK(j["cue_ball"] == "white");
  REQUIRE(j["cushions"].size() == rd.cushions.size());
  for (size_t k = 0; k < rd.cushions.size(); ++k) {
    CHECK(j["cushions"][k]["cushion"] == cushionName(rd.cushions[k].cushion));
    CHECK(j["cushions"][k]["diamond"].get<double>() == Approx(rd.cushions[k].diamond));
  }
  CHECK(j["balls_hit"].size() == rd.ballsHit.size());
  CHECK(j["point"] == rd.scored);
  CHECK(j["cushions_before_second"] == rd.cushionsBeforeSecond);
  CHECK(j["rail_law"]["eq26"] == true);
  // the bundled shot stays inside the range where Eq. 26 was measured above, so no warning
  CHECK(j["rail_law"]["above_range"] == 0);
  CHECK(r.err.find("warning") == std::string::npos);
}

TEST_CASE("a power shot into the rail is warned about, with the alternatives named", "[cli][physics]") {
  const auto dir = tempDir("cli_sim_power");
  // 7 m/s straight into the right rail: Eq. 26 gives e = 0 there
  auto write =
      [&](const std::string& name, const std::string& physics) {
        std::ofstream((dir / name).string())
            << R"({"balls": [{"id": "white", "pos": [1.0, 0.6]}, {"id": "red", "pos": [0.5, 1.0]}],
      "shot": {"ball": "white", "speed": 7, "aim_deg": 0, "cue_point": "C"}, "physics": )"
            << physics << "}";
        return (dir / name).string();
      };
  const CliRun hard = runCarom("simulate " + write("power.json", "{}") + " --json " + (dir / "p.json").string(), dir);
  REQUIRE(hard.rc == 0);
  INFO(hard.err);
  CHECK(hard.err.find("carom: warning:") != std::string::npos);
  CHECK(hard.err.find("rail_constant") != std::string::npos);
  CHECK(hard.err.find("mathavan2010") != std::string::npos);
  CHECK(hard.err.find("e_rail") != std::string::npos);
  CHECK(hard.out.find("rail law:") != std::string::npos);
  const nlohmann::json j = readJson(dir / "p.json");
  CHECK(j["rail_law"]["above_range"].get<int>() >= 1);
  CHECK(j["rail_law"]["fastest_m_per_s"].get<double>() > RailLawRange{}.vHigh);
  // a constant rail restitution is not Eq. 26: nothing to warn about
  const CliRun soft = runCarom("simulate " + write("constant.json", R"({"params": {"e_rail": 0.8}})"), dir);
  CHECK(soft.rc == 0);
  CHECK(soft.err.find("warning") == std::string::npos);
}

TEST_CASE("the range of Eq. 26 is where it gives Han's measured restitutions 0.6-0.95", "[physics]") {
  const RailLawRange range;
  auto e26 = [](double v) { return 0.39 + 0.257 * v - 0.044 * v * v; };
  CHECK(e26(range.vLow) == Approx(0.6).margin(1e-4));
  CHECK(e26(range.vHigh) == Approx(0.6).margin(1e-4));
  CHECK(e26(0.257 / 0.088) < 0.95);  // the peak stays below Table 1's upper value
  CHECK(e26(6.0) == Approx(0.35).margin(0.01));
}
