// diagnoseDataset on shots made with a known truth: the shared effect is named with its value,
// the held-out error falls with it, and the answer is the same on any number of threads.
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/diagnose/dataset.h"
#include "carom/diagnose/dataset_diagnosis.h"
#include "carom/diagnose/dataset_diagnosis_report.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "carom/io/simulate_scene.h"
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
  opt.outerFolds = 0;  // four shots: the choice folds only
  opt.only = {"e_rail", "M_R"};
  opt.maxRungs = 2;
  std::vector<FitCase> one = dataset("e_rail=0.85");
  opt.jobs = 2;
  const DatasetDiagnosis a = diagnoseDataset(one, opt);
  REQUIRE(verdictLine(a.verdict) == "most likely missing: e_rail");
  REQUIRE(a.ladder.size() == 2);
  const Rung& last = a.ladder.back();
  REQUIRE(last.fit.params.size() == 1);
  CHECK(last.fit.value[0] == Approx(0.85).margin(0.02));
  // the held-out error fell too, and every shot was held out once
  CHECK(last.cueHeldOut.median < a.ladder.front().cueHeldOut.median);
  for (const ShotScore& s : last.shots) CHECK(std::isfinite(s.cueHeldOut));
  CHECK(a.fold == std::vector<int>{0, 0, 1, 1});  // contiguous blocks in name order
  // M_R was tried and not taken: nothing spurious beside the truth
  CHECK(a.set == std::vector<std::string>{"e_rail"});
}

TEST_CASE("diagnose a dataset: an earlier rung's parameter is profiled again when a later one comes in",
          "[diagnose][dataset]") {
  // two shared effects hidden at once: the first rung profiles e_rail with the cloth at the
  // scene's friction; once mu_cloth comes in, e_rail is profiled again with it
  auto shots = [] {
    std::vector<FitCase> cs;
    std::uint64_t seed = 21;
    for (const char* scene :
         {"han2005_one_cushion.json", "han2005_two_cushion.json", "han2005_three_cushion.json", "han2005_carom.json"}) {
      Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/" + scene);
      FitCase c;
      c.name = std::string(scene).substr(0, std::string(scene).size() - 5);
      c.model = sc.model;
      c.before = sc.initial;
      applyHiddenEffects(sc.model, {parseHiddenEffect("e_rail=0.80"), parseHiddenEffect("mu_cloth=0.30")});
      EvolveOptions eo;
      eo.strikeBall = sc.strike->ball;
      SynthOptions so;
      so.noise = 0.001, so.fps = 120.0, so.drop = 0.02, so.seed = seed++;
      c.measured = synthesize(sc.model, simulate(sc.model, sc.struck(), eo), so);
      cs.push_back(std::move(c));
    }
    return cs;
  };
  auto value = [](const DatasetDiagnosis& d, const std::string& name) -> double {
    const FitResult& f = d.ladder.back().fit;
    for (size_t k = 0; k < f.params.size(); ++k)
      if (f.params[k].name == name) return f.value[Eigen::Index(k)];
    return NAN;
  };
  DatasetDiagnoseOptions opt;
  opt.outerFolds = 0;  // four shots: the choice folds only
  opt.only = {"e_rail", "mu_cloth"};
  opt.jobs = 2;
  std::vector<FitCase> cs = shots();
  const DatasetDiagnosis d = diagnoseDataset(cs, opt);
  REQUIRE(d.ladder.size() == 3);
  const Rung& last = d.ladder.back();
  INFO(verdictLine(d.verdict) << ": e_rail " << value(d, "e_rail") << ", mu_cloth " << value(d, "mu_cloth") << ", RMSE "
                 << last.rmseBeforeReprofile << " -> " << last.fit.rmse << " m");
  CHECK(d.set.size() == 2);
  // the first member was profiled again once the second came in, and that lowered the error
  REQUIRE(last.reprofiled.size() == 1);
  CHECK(last.reprofiled.front() == d.set.front());
  CHECK(last.fit.rmse < last.rmseBeforeReprofile);
  CHECK(std::abs(value(d, "e_rail") - 0.80) < 0.02);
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
  opt.outerFolds = 0;  // four shots: the choice folds only
  opt.only = {"e_rail", "mu_cloth"};
  opt.jobs = 2;
  std::vector<FitCase> cs = dataset("");
  cs.resize(3);
  const DatasetDiagnosis d = diagnoseDataset(cs, opt);
  CHECK(verdictLine(d.verdict) == "no missing effect");
  CHECK(d.ladder.size() == 1);
}

TEST_CASE("dataset diagnosis: quartiles interpolate between order statistics", "[diagnose][dataset]") {
  const Quartiles q = quartilesOf({4.0, 1.0, 3.0, 2.0, NAN});
  CHECK(q.median == Approx(2.5));
  CHECK(q.q1 == Approx(1.75));
  CHECK(q.q3 == Approx(3.25));
  CHECK(std::isnan(quartilesOf({}).median));
}
