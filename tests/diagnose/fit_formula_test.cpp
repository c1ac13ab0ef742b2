// A fit over a formula law's parameters (rail_formula, carom/physics/rail_formula.h): optimiser
// trials that give e outside [0, 1] at an impact are scored as infeasible instead of ending the
// fit, so a fit from a far start reaches the hidden values; a scene whose own values are
// unphysical is still refused in one line.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "carom/core/error.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit.h"
#include "carom/diagnose/synth.h"
#include "carom/io/simulate_scene.h"
#include "carom/measure/formats.h"
#include "carom/physics/rail_formula.h"
#include "cli/cli_helpers.h"
#include "fixtures.h"

using namespace carom;

namespace {
// the bundled three-cushion shot with e = e0 - k vn on the rail
std::string formulaScene(double e0, double k) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"({"table": {"preset": "han2005"},
  "balls": [{"id": "white", "pos": [0.60, 0.40]}, {"id": "yellow", "pos": [1.90, 0.95]},
            {"id": "red", "pos": [0.95, 0.32]}],
  "shot": {"ball": "white", "stroke_force": 600, "aim_deg": 327, "cue_point": "LF", "stroke": "normal"},
  "physics": {"preset": "han2005", "effects": [{"name": "rail_formula", "params": {"e0": %.6g, "k": %.6g},
    "bounds": {"e0": [0, 1], "k": [-0.3, 0.5]}, "e": "e0 - k*vn"}]}})",
                e0, k);
  return buf;
}

constexpr double kE0 = 0.95, kK = 0.18;  // hidden: e falls to 0.35 at 3.3 m/s, below 0 above 5.3 m/s

const Measurement& measured() {
  static const Measurement m = [] {
    const Scene truth = test::scene(formulaScene(kE0, kK));
    SynthOptions so;
    so.noise = 0.001, so.fps = 60.0, so.seed = 5;
    return synthesize(truth.model, simulate(truth), so);
  }();
  return m;
}
}  // namespace

TEST_CASE("rail_formula: fits from a battery of far starts run to the end and reach the hidden e0 and k",
          "[diagnose][fit]") {
  // starts from a constant restitution to a slope that takes e below 0 at the shot's fastest
  // impacts: the trials beyond [0, 1] are infeasible, not bad input, so every fit runs to its
  // end. Most reach the truth; the others stop in a local minimum of the strike and physics
  // together (a profile grid point the refinement does not leave, 5-7 mm), which the battery
  // shows rather than hides.
  const std::pair<double, double> starts[] = {{0.7, 0.0}, {0.5, 0.0}, {0.99, 0.0}, {0.6, 0.1},
                                              {0.9, 0.45}, {0.5, 0.3}, {1.0, 0.2}};
  int reached = 0;
  double best = INFINITY;
  for (const auto& [e0, k] : starts) {
    INFO("start e0 = " << e0 << ", k = " << k);
    const Scene sc = test::scene(formulaScene(e0, k));
    std::vector<FitCase> cs(1);
    cs[0].name = "formula";
    cs[0].model = sc.model;
    cs[0].before = sc.initial;
    cs[0].measured = measured();
    const std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, {"e0", "k"});
    FitResult r;
    REQUIRE_NOTHROW(r = fitPhysics(cs, ps));
    CHECK(std::isfinite(r.rmse));
    CHECK(r.rmse < 0.01);  // never stuck at the start (hundreds of mm from a constant e)
    const bool there = std::abs(r.value[0] - kE0) < 0.005 && std::abs(r.value[1] - kK) < 0.005 && r.rmse < 0.0015;
    reached += there;
    best = std::min(best, r.rmse);
  }
  CHECK(reached * 2 >= int(std::size(starts)));
  CHECK(best < 0.0015);
}

TEST_CASE("diagnose rail_formula: from a constant restitution the fits of 8 noise seeds reach the hidden e0 and k",
          "[diagnose][fit]") {
  // the far start (0.7, 0): the strike fitted under it leaves 75 mm, and with that strike held
  // the global search saw a valley at 50 mm with no minimum near the truth; 4 of these 8 seeds
  // then ended at 5-10 mm. With the strike refitted at each trial physics (fit_search.cpp,
  // kSearchStrikeIterations) 7 of 8 reach the truth (seed 5 still ends at 5.3 mm).
  const Scene truth = test::scene(formulaScene(kE0, kK));
  const Simulation shot = simulate(truth);
  int reached = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SynthOptions so;
    so.noise = 0.001, so.fps = 60.0, so.seed = seed;
    const Scene sc = test::scene(formulaScene(0.7, 0.0));
    std::vector<FitCase> cs(1);
    cs[0].name = "formula";
    cs[0].model = sc.model;
    cs[0].before = sc.initial;
    cs[0].measured = synthesize(truth.model, shot, so);
    FitOptions fo;
    fo.refitStrikeInSearch = true;  // as carom fit asks
    const FitResult r = fitPhysics(cs, resolveFreeParams(cs[0].model, {"e0", "k"}), fo);
    reached += std::abs(r.value[0] - kE0) < 0.005 && std::abs(r.value[1] - kK) < 0.005 && r.rmse < 0.0015;
  }
  CHECK(reached >= 7);
}

TEST_CASE("rail_formula: an infeasible trial scores worse than any feasible one", "[diagnose][fit]") {
  const Scene sc = test::scene(formulaScene(0.3, 0.4));  // e < 0 above 0.75 m/s
  bool thrown = false;
  try {
    simulate(sc);
  } catch (const FormulaRangeError& e) {
    thrown = true;
    CHECK(e.excess() > 0.0);
    CHECK(std::string(e.what()).find("physics.effects[0].e") != std::string::npos);
  }
  REQUIRE(thrown);
  Eigen::VectorXd r;
  infeasibleResiduals(sc.model, 10, 0.1, r);
  REQUIRE(r.size() == 10);
  const double diagonal = std::hypot(sc.model.table.length, sc.model.table.width);
  CHECK(r.minCoeff() > diagonal);  // above any position error on the table
  Eigen::VectorXd r2;
  infeasibleResiduals(sc.model, 10, 0.2, r2);
  CHECK(r2.squaredNorm() > r.squaredNorm());  // further out scores worse
}

TEST_CASE("rail_formula: a scene whose own values are unphysical is refused by fit in one line", "[diagnose][cli]") {
  const auto dir = test::tempDir("fit_formula_refused");
  std::ofstream(dir / "scene.json") << formulaScene(0.3, 0.4);
  {
    std::ofstream out(dir / "m.csv");
    writeCaromCsv(out, measured());
  }
  const test::CliRun run = test::runCarom("fit " + (dir / "scene.json").string() + " " + (dir / "m.csv").string() +
                                              " --params e0,k --out " + (dir / "fit").string(),
                                          dir);
  CHECK(run.rc == 1);
  CHECK(run.err.rfind("carom: error: ", 0) == 0);
  CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  CHECK(run.err.find("physics.effects[0].e") != std::string::npos);
  CHECK(!std::filesystem::exists(dir / "fit"));
}
