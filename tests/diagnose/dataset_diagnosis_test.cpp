// diagnoseDataset on shots made with a known truth: the shared effect is named with its value,
// the held-out error falls with it, and the answer is the same on any number of threads.
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/diagnose/dataset.h"
#include "carom/diagnose/dataset_diagnosis.h"
#include "carom/diagnose/dataset_diagnosis_report.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "fixtures.h"
#include "measured_case.h"

using namespace carom;

namespace {
std::vector<FitCase> dataset(const std::string& hidden) {
  return {carom::test::measuredCase("han2005_one_cushion.json", hidden, 11),
          carom::test::measuredCase("han2005_two_cushion.json", hidden, 12),
          carom::test::measuredCase("han2005_three_cushion.json", hidden, 13),
          carom::test::measuredCase("han2005_carom.json", hidden, 14)};
}
}  // namespace

TEST_CASE("diagnose a dataset: a hidden shared rail restitution is named with its value, and the held-out error falls",
          "[diagnose][dataset]") {
  DatasetDiagnoseOptions opt;
  opt.only = {"e_rail", "M_R"};
  opt.maxRungs = 2;
  std::vector<FitCase> one = dataset("e_rail=0.85");
  opt.jobs = 2;
  const DatasetDiagnosis a = diagnoseDataset(one, opt);
  REQUIRE(a.verdict == "most likely missing: e_rail");
  REQUIRE(a.ladder.size() == 2);
  const DatasetRung& last = a.ladder.back();
  REQUIRE(last.fit.params.size() == 1);
  CHECK(last.fit.value[0] == Approx(0.85).margin(0.02));
  // the held-out error fell too, and every shot was held out once
  CHECK(last.cueHeldOut.median < a.ladder.front().cueHeldOut.median);
  for (const ShotScore& s : last.shots) CHECK(std::isfinite(s.cueHeldOut));
  CHECK(a.fold == std::vector<int>{0, 1, 0, 1});
  // M_R was tried and not taken: nothing spurious beside the truth
  CHECK(a.set == std::vector<std::string>{"e_rail"});
}

TEST_CASE("dataset fit: the same fit.json on one thread and on three", "[diagnose][dataset]") {
  auto once = [](int jobs) {
    std::vector<FitCase> cs = dataset("M_R=6e-4");
    std::vector<FreeParam> ps;
    for (FitCase& c : cs) ps = resolveFreeParams(c.model, {"M_R"});
    FitOptions fo;
    fo.jobs = jobs;
    const FitResult r = fitPhysics(cs, ps, fo);
    return fitJson(r, cs).dump();
  };
  CHECK(once(1) == once(3));
}

TEST_CASE("diagnose a dataset: shots with nothing hidden get no missing effect", "[diagnose][dataset]") {
  DatasetDiagnoseOptions opt;
  opt.only = {"e_rail", "mu_cloth"};
  opt.jobs = 2;
  std::vector<FitCase> cs = dataset("");
  cs.resize(3);
  const DatasetDiagnosis d = diagnoseDataset(cs, opt);
  CHECK(d.verdict == "no missing effect");
  CHECK(d.ladder.size() == 1);
}

TEST_CASE("dataset diagnosis: quartiles interpolate between order statistics", "[diagnose][dataset]") {
  const Quartiles q = quartilesOf({4.0, 1.0, 3.0, 2.0, NAN});
  CHECK(q.median == Approx(2.5));
  CHECK(q.q1 == Approx(1.75));
  CHECK(q.q3 == Approx(3.25));
  CHECK(std::isnan(quartilesOf({}).median));
}
