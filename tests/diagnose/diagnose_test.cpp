// Synthetic data with hidden effects, fitting, and the diagnosis that must find what was hidden.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "carom/core/error.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/diagnose.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "fixtures.h"
#include "measured_case.h"

using namespace carom;
using carom::test::runCli;
using carom::test::slurp;
using carom::test::tempDir;

namespace {
const std::string kScene = std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json";

// the bundled three-cushion shot measured with `hidden` switched on
FitCase syntheticCase(const std::string& hidden, double noise = 0.001, double fps = 120.0, double drop = 0.02,
                      std::uint64_t seed = 7) {
  FitCase c = carom::test::measuredCase("han2005_three_cushion.json", hidden, seed, noise, fps, drop);
  c.name = "synthetic";
  return c;
}

double paramOf(const Candidate& r, const std::string& name) {
  for (size_t k = 0; k < r.paramNames.size(); ++k)
    if (r.paramNames[k] == name) return r.values[k];
  return NAN;
}
}  // namespace

TEST_CASE("synth: noise, frame rate and drops are what was asked for", "[diagnose][synth]") {
  const Scene sc = loadScene(kScene);
  EvolveOptions eo;
  eo.strikeBall = 0;
  const Simulation shot = simulate(sc.model, sc.struck(), eo);
  SynthOptions so;
  so.noise = 0.002;
  so.fps = 240.0;
  so.drop = 0.1;
  so.seed = 3;
  so.strikeTime = 1.5;
  const Measurement m = synthesize(sc.model, shot, so);
  REQUIRE(m.tracks.size() == 3);
  double ss = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < m.tracks.size(); ++i)
    for (const TrackSample& s : m.tracks[i].samples) {
      const int b = sc.initial.indexOf(m.tracks[i].ball);
      ss += (s.p - shot.stateAt(sc.model, b, s.t - 1.5).p).squaredNorm();
      ++n;
    }
  CHECK(std::sqrt(ss / double(n)) == Approx(0.002).epsilon(0.05));  // 2-D RMS
  const double frames = std::floor((shot.restTime + so.after) * so.fps) + 1.0;
  CHECK(double(n) / (3.0 * frames) == Approx(0.9).margin(0.02));
  CHECK(m.t0() >= 1.5 - 1e-12);
}

TEST_CASE("synth: effect specs are parsed strictly", "[diagnose][synth]") {
  const HiddenEffect a = parseHiddenEffect("table_slope:slope_y=6e-4,slope_x=-1e-4");
  CHECK(a.law == "table_slope");
  REQUIRE(a.params.size() == 2);
  CHECK(a.params[0].second == Approx(6e-4));
  const HiddenEffect b = parseHiddenEffect("e_ball=0.85");
  CHECK(b.law.empty());
  CHECK(b.params[0].first == "e_ball");
  CHECK_THROWS_AS(parseHiddenEffect("table_slope:slope_y"), InputError);
  CHECK_THROWS_AS(parseHiddenEffect("e_ball=abc"), InputError);
  Model m = loadScene(kScene).model;
  CHECK_THROWS_AS(applyHiddenEffects(m, {parseHiddenEffect("table_slop:slope_y=1e-4")}), InputError);
  CHECK_THROWS_AS(applyHiddenEffects(m, {parseHiddenEffect("table_slope:slope_z=1e-4")}), InputError);
  CHECK_THROWS_AS(applyHiddenEffects(m, {parseHiddenEffect("e_bal=0.8")}), InputError);
}

TEST_CASE("fit recovers a hidden slope with its initial state, and fit.json holds it", "[diagnose][fit]") {
  std::vector<FitCase> cs = {syntheticCase("table_slope:slope_y=6e-4")};
  const std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, {"slope_y"});
  REQUIRE(ps.size() == 1);
  const FitResult r = fitPhysics(cs, ps);
  CHECK(r.value[0] == Approx(6e-4).epsilon(0.05));
  CHECK(r.stdErr[0] > 0.0);
  CHECK(std::abs(r.value[0] - 6e-4) < 5.0 * r.stdErr[0] + 1e-5);
  CHECK(r.rmse < 1.5e-3);  // at the noise (1 mm 2-D RMS)
  const nlohmann::json j = fitJson(r, cs);
  CHECK(j["params"]["slope_y"]["value"].get<double>() == Approx(r.value[0]));
  CHECK(j["params"]["slope_y"].contains("stderr"));
  CHECK(j["shots"]["synthetic"]["balls"]["white"]["rmse_m"].get<double>() < 2e-3);
  CHECK(j["shots"]["synthetic"]["initial_state"]["white"]["vel"].size() == 2);
}

TEST_CASE("diagnose: no hidden effect gives no verdict", "[diagnose][slow]") {
  const FitCase c = syntheticCase("");
  const Diagnosis d = diagnose(c);
  CHECK(verdictLine(d.verdict) == "no missing effect");
  CHECK(d.ladder.size() == 1);
  CHECK(d.baselineRmse < 1.5 * d.noiseFloor);
}

namespace {
struct Hidden {
  const char* spec;
  const char* name;   // the candidate to be ranked first
  const char* param;  // and its parameter
  double value;
};

// the hidden effect is ranked first, its parameter is recovered within 15 %, the verdict names
// it alone and the ladder ends within 1.5 noise floors
void checkFound(const Hidden& h) {
  INFO(h.spec);
  const FitCase c = syntheticCase(h.spec);
  const Diagnosis d = diagnose(c);
  REQUIRE_FALSE(d.ranking.empty());
  CHECK(d.ranking[0].name == h.name);
  CHECK(paramOf(d.ranking[0], h.param) == Approx(h.value).epsilon(0.15));
  CHECK(verdictLine(d.verdict) == std::string("most likely missing: ") + h.name);
  CHECK(d.ladder.back().fit.rmse < 1.5 * d.noiseFloor);
  CHECK(d.ladder.front().fit.rmse > 2.0 * d.noiseFloor);  // the baseline alone does not explain it
}
}  // namespace

TEST_CASE("diagnose finds each hidden motion effect", "[diagnose][slow]") {
  const Hidden cases[] = {
      {"table_slope:slope_y=6e-4", "table_slope", "slope_y", 6e-4},
      {"table_slope:slope_x=-1.2e-3", "table_slope", "slope_x", -1.2e-3},
      {"air_drag:c_drag=0.02", "air_drag", "c_drag", 0.02},
      {"rolling_resistance_speed:M_R_v=1e-3", "rolling_resistance_speed", "M_R_v", 1e-3},
      {"spin_decay_linear:k_spin=0.3", "spin_decay_linear", "k_spin", 0.3},
  };
  for (const Hidden& h : cases) checkFound(h);
}

TEST_CASE("diagnose finds each hidden impact law", "[diagnose][slow]") {
  const Hidden cases[] = {
      {"rail_constant:e=0.8,mu=0.2", "rail_constant", "e", 0.8},
      {"mathavan2010:e_e=0.9,mu_w=0.2", "mathavan2010", "e_e", 0.9},
      {"ball_friction_constant:mu_ball=0.1", "ball_friction_constant", "mu_ball", 0.1},
      {"ball_friction_alciatore:a=0.015,b=0.15,c=1.5", "ball_friction_alciatore", "b", 0.15},
  };
  for (const Hidden& h : cases) checkFound(h);
}

TEST_CASE("diagnose names a wrong baseline parameter", "[diagnose][slow]") {
  const Hidden cases[] = {
      {"e_ball=0.85", "e_ball", "e_ball", 0.85}, {"mu_cloth=0.08", "mu_cloth", "mu_cloth", 0.08},
      {"M_z=6e-4", "M_z", "M_z", 6e-4},          {"M_R=6e-4", "M_R", "M_R", 6e-4},
      {"eps=0.012", "eps", "eps", 0.012},
  };
  for (const Hidden& h : cases) checkFound(h);
}

TEST_CASE("carom synth, fit and diagnose through the CLI", "[diagnose][cli][slow]") {
  const auto dir = tempDir("diagnose_cli");
  const std::string csv = (dir / "m.csv").string();
  REQUIRE(runCli("synth " + kScene +
                 " --effect table_slope:slope_y=6e-4 --noise 0.001 --fps 120 --drop 0.02 --seed 4 -o " + csv) == 0);
  REQUIRE(std::filesystem::exists(csv));
  const std::string out = (dir / "out.txt").string();
  REQUIRE(runCli("diagnose " + kScene + " " + csv + " --report " + (dir / "rep").string() + " -q", out) == 0);
  const std::string text = slurp(out);
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  CHECK(last == "most likely missing: table_slope\n");
  const nlohmann::json j = nlohmann::json::parse(slurp((dir / "rep" / "report.json").string()));
  for (const char* key : {"verdict", "ranking", "ladder", "localization"}) CHECK(j.contains(key));
  CHECK(j["ranking"][0]["law"] == "table_slope");
  for (const char* key : {"law", "params", "rmse_before_m", "rmse_after_m", "delta_bic"})
    CHECK(j["ranking"][0].contains(key));
  CHECK(j["ladder"][0]["laws"].empty());
  CHECK(j["ladder"].back()["rmse_m"].get<double>() < 1.5e-3);
  CHECK(std::filesystem::exists(dir / "rep" / "report.md"));
  CHECK(std::filesystem::exists(dir / "rep" / "ladder.svg"));
  // fit, then hold its physics for a shot scored with the initial state only
  REQUIRE(runCli("fit " + kScene + " " + csv + " --params slope_y --initial -q --out " + (dir / "fit").string()) == 0);
  const nlohmann::json f = nlohmann::json::parse(slurp((dir / "fit" / "fit.json").string()));
  CHECK(f["params"]["slope_y"]["value"].get<double>() == Approx(6e-4).epsilon(0.15));
  CHECK(f.contains("rmse_m"));
  CHECK(f["shots"].begin().value().contains("initial_state"));
  REQUIRE(runCli("fit " + kScene + " " + csv + " --initial -q --physics " + (dir / "fit" / "fit.json").string() +
                 " --out " + (dir / "held").string()) == 0);
  const nlohmann::json h = nlohmann::json::parse(slurp((dir / "held" / "fit.json").string()));
  CHECK(h["rmse_m"].get<double>() < 1.5e-3);
  // the held physics goes along, so that fits chain (a ladder of --physics runs)
  REQUIRE(h["params"].contains("slope_y"));
  CHECK(h["params"]["slope_y"]["held"] == true);
  CHECK(h["params"]["slope_y"]["value"].get<double>() == f["params"]["slope_y"]["value"].get<double>());
  // bad input: an unknown effect is one line and no file
  const std::string err = (dir / "err.txt").string();
  CHECK(runCli("synth " + kScene + " --effect table_slop:slope_y=1 -o " + (dir / "bad.csv").string(), "/dev/null",
               err) != 0);
  CHECK_FALSE(std::filesystem::exists(dir / "bad.csv"));
  CHECK(slurp(err).find("did you mean \"table_slope\"") != std::string::npos);
}
