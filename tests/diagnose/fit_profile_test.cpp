// The profile's standard errors and the stall flag: a value the refinement cannot move from its
// profile grid point says so and carries the profile's error, which covers the hidden truth; a
// smooth fit keeps its flag and its Gauss-Newton error.
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/diagnose/fit.h"
#include "carom/diagnose/tuning.h"
#include "fixtures.h"
#include "measured_case.h"

using namespace carom;
using carom::test::measuredCase;

namespace {

// the fit as it stands when every refinement step is rejected: the global search evaluates the
// start only, the profile's best point is the answer
FitOptions stalled() {
  FitOptions o;
  o.refine = false;
  o.starts = 1;
  o.globalEvals = 1;
  return o;
}

}  // namespace

TEST_CASE("fit: a value the refinement did not move from a profile grid point is flagged, with the profile's error",
          "[diagnose][fit][profile]") {
  const double truth = 6e-4;
  std::vector<FitCase> cs = {measuredCase("han2005_two_cushion.json", "M_R=6e-4")};
  const std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, {"M_R"});
  const FitResult r = fitPhysics(cs, ps, stalled());
  REQUIRE(r.status.size() == 1);
  CHECK(r.profiled);
  CHECK(r.status[0] == ParamStatus::OnGrid);
  CHECK(std::string(paramStatusName(r.status[0])) == "on_grid");
  // the reported error is the profile's: it covers the truth and is no wider than the grid
  REQUIRE(std::isfinite(r.stdErrProfile[0]));
  CHECK(r.stdErr[0] == r.stdErrProfile[0]);
  CHECK(std::abs(r.value[0] - truth) <= 2.0 * r.stdErr[0]);
  CHECK(r.stdErr[0] < 0.2 * truth);
}

TEST_CASE("fit: two parameters stalled on the profile's grid both get the surface's errors",
          "[diagnose][fit][profile]") {
  // M_R hidden, mu_cloth at the scene's value (Han's Table 1)
  std::vector<FitCase> cs = {measuredCase("han2005_two_cushion.json", "M_R=6e-4")};
  const std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, {"M_R", "mu_cloth"});
  const FitResult r = fitPhysics(cs, ps, stalled());
  REQUIRE(r.status.size() == 2);
  const double truth[2] = {6e-4, 0.069};
  for (int k = 0; k < 2; ++k) {
    INFO(ps[size_t(k)].name << " = " << r.value[k] << " +- " << r.stdErr[k] << " (Jacobian " << r.stdErrJacobian[k]
                            << ")");
    CHECK(r.status[size_t(k)] == ParamStatus::OnGrid);
    REQUIRE(std::isfinite(r.stdErr[k]));
    CHECK(r.stdErr[k] == r.stdErrProfile[k]);
    // a 3-sigma band: the coarser 5 x 5 grid leaves M_R near two of its errors from the truth
    CHECK(std::abs(r.value[k] - truth[k]) <= 3.0 * r.stdErr[k]);
  }
  CHECK(std::abs(r.corr(0, 1)) <= 1.0);
}

TEST_CASE("fit: a smooth fit the refinement moves keeps its flag and its Gauss-Newton error",
          "[diagnose][fit][profile]") {
  std::vector<FitCase> cs = {measuredCase("han2005_two_cushion.json", "M_R=6e-4")};
  const std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, {"M_R"});
  const FitResult r = fitPhysics(cs, ps);
  REQUIRE(r.status.size() == 1);
  CHECK(r.status[0] == ParamStatus::Free);
  CHECK(r.stdErr[0] == r.stdErrJacobian[0]);
  // the profile measures the same curvature, within the scatter of its short strike fits
  REQUIRE(std::isfinite(r.stdErrProfile[0]));
  CHECK(r.stdErrProfile[0] <= kFitTuning.profileSeFactor * r.stdErrJacobian[0]);
  CHECK(std::abs(r.value[0] - 6e-4) < 4.0 * r.stdErr[0] + 1e-6);
}
