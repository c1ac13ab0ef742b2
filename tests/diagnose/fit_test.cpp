// fitPhysics as a user relies on it: the same answer under any load, never worse than its start,
// reproducible from its own fit.json, and honest about what its standard errors mean.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "carom/core/error.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/diagnose.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "fixtures.h"
#include "measured_case.h"

using namespace carom;

namespace {

using carom::test::measuredCase;
}  // namespace

TEST_CASE("fit: the same input gives the same fit.json, with or without a busy machine", "[diagnose][fit]") {
  auto once = [] {
    std::vector<FitCase> cs = {measuredCase("han2005_two_cushion.json", "M_R=6e-4")};
    const std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, {"M_R"});
    const FitResult r = fitPhysics(cs, ps);
    return fitJson(r, cs).dump();
  };
  const std::string quiet = once();
  // a thread that keeps a core busy: a fit that looked at the clock would take another path
  std::atomic<bool> stop{false};
  std::thread busy([&] {
    volatile double x = 0.0;
    while (!stop.load()) x = x + std::sqrt(x + 1.0);
  });
  const std::string loaded = once();
  stop = true;
  busy.join();
  CHECK(quiet == loaded);
  CHECK(quiet.find("\"seconds\"") == std::string::npos);  // nothing in fit.json depends on the clock
}

TEST_CASE("fit: holding a dataset fit's physics reproduces its error from the strikes it stored", "[diagnose][fit]") {
  // two shots sharing a hidden constant rail restitution
  std::vector<FitCase> cs = {measuredCase("han2005_two_cushion.json", "e_rail=0.85", 3),
                             measuredCase("han2005_one_cushion.json", "e_rail=0.85", 4)};
  const std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, {"e_rail"});
  resolveFreeParams(cs[1].model, {"e_rail"});
  const FitResult r = fitPhysics(cs, ps);
  CHECK(r.value[0] == Approx(0.85).margin(0.02));
  CHECK(r.rmse <= r.startRmse);
  const auto dir = carom::test::tempDir("fit_reproduce");
  const std::string path = (dir / "fit.json").string();
  {
    std::ofstream o(path);
    o << fitJson(r, cs).dump(2);
  }
  // the shots as a new user loads them: the scene's physics, then the fit's
  std::vector<FitCase> again = {measuredCase("han2005_two_cushion.json", "e_rail=0.85", 3),
                                measuredCase("han2005_one_cushion.json", "e_rail=0.85", 4)};
  for (FitCase& c : again) applyFitPhysics(c.model, path);
  const std::vector<InitialFit> held = readFitStrikes(path, again);
  REQUIRE(held.size() == 2);
  CHECK(held[0].ok);
  CHECK(held[1].ok);
  const FitResult h = fitPhysics(again, {}, {}, &held);
  CHECK(h.rmse <= 1.01 * r.rmse);
  CHECK(h.rmse <= h.startRmse);
  CHECK(h.startRmse == Approx(r.rmse).epsilon(0.01));  // the stored strikes alone give the error back
}

TEST_CASE("fit: a value on its bound is flagged, and model error scales the standard errors", "[diagnose][fit]") {
  std::vector<FitCase> cs = {measuredCase("han2005_two_cushion.json", "M_R=8e-4")};
  std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, {"M_R"});
  ps[0].hi = 5e-4;  // the truth lies beyond the bound
  const FitResult r = fitPhysics(cs, ps);
  REQUIRE(r.status.size() == 1);
  CHECK(r.value[0] == Approx(5e-4).epsilon(0.01));
  CHECK(r.status[0] == ParamStatus::AtBound);
  // the model cannot follow the data: the residuals are smooth curves, not independent noise
  CHECK(r.modelError);
  CHECK(r.rho > 0.8);
  CHECK(r.seScale > 3.0);
  // with the right physics the residuals are the noise: nothing to scale
  std::vector<FitCase> ok = {measuredCase("han2005_two_cushion.json", "M_R=8e-4")};
  const FitResult g = fitPhysics(ok, resolveFreeParams(ok[0].model, {"M_R"}));
  CHECK(g.value[0] == Approx(8e-4).epsilon(0.05));
  CHECK(g.status[0] == ParamStatus::Free);
  CHECK_FALSE(g.modelError);
  CHECK(g.seScale < 1.3);
  CHECK(std::abs(g.value[0] - 8e-4) < 4.0 * g.stdErr[0] + 1e-6);
}

TEST_CASE("diagnose: an unknown --only name is an error naming the closest candidate", "[diagnose]") {
  const FitCase c = measuredCase("han2005_two_cushion.json", "");
  DiagnoseOptions opt;
  opt.only = {"tabel_slope"};
  try {
    diagnose(c, opt);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("table_slope") != std::string::npos);
  }
  // e_rail and mu_rail alone are candidates, besides the laws
  const std::vector<std::string> names = candidateNames(c.model);
  for (const char* n : {"e_rail", "mu_rail", "mu_cloth", "M_R", "M_z", "e_ball", "eps", "rail_constant"})
    CHECK(std::find(names.begin(), names.end(), n) != names.end());
}
