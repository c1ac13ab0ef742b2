// Dataset fits and their validation on shots with a known shared truth: the joint fit reaches the
// hidden physics from the start values with intervals that hold it; the folds and the paired gate
// follow their stated rules; the nested validation's scored shots enter no choice.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "carom/core/error.h"
#include "carom/diagnose/dataset_diagnosis.h"
#include "carom/diagnose/prediction.h"
#include "carom/diagnose/synth.h"
#include "carom/diagnose/synth_dataset.h"
#include "fixtures.h"
#include "synth_cases.h"

using namespace carom;

namespace {
const char* const kTemplate = test::kSynthTemplate;

// shots as carom synth --dataset makes them (tracking-like), as the analysis gets them
std::vector<FitCase> synthCases(const std::vector<std::string>& hidden, int shots, std::uint64_t seed) {
  const Scene sc = test::scene(kTemplate);
  const SynthDatasetOptions o = test::trackingLike(shots, seed, 1.2, 2.2);
  std::vector<HiddenEffect> h;
  for (const std::string& s : hidden) h.push_back(parseHiddenEffect(s));
  std::vector<FitCase> out;
  for (SynthShot& s : synthesizeDataset(sc, h, o)) {
    FitCase c;
    c.name = s.name;
    c.model = sc.model;
    c.before = s.before;
    c.measured = std::move(s.measured);
    out.push_back(std::move(c));
  }
  return out;
}
}  // namespace

TEST_CASE("dataset fit: shared rail and cloth physics reached from the start values, intervals holding it",
          "[diagnose][dataset]") {
  // the start (rail_constant's defaults e 0.75, mu 0.25; the preset's mu_cloth 0.069) is far from
  // the truth; refining physics and strikes in turns left such a fit at its start
  std::vector<FitCase> cases = synthCases({"rail_constant:e=0.84,mu=0.22", "mu_cloth=0.16"}, 12, 21);
  std::vector<FreeParam> params;
  for (FitCase& c : cases) params = resolveFreeParams(c.model, {"rail_constant", "mu_cloth"});
  FitOptions fo;
  fo.jobs = 2;
  const FitResult r = fitPhysics(cases, params, fo);
  REQUIRE(r.params.size() == 3);
  const double truth[] = {0.84, 0.22, 0.16};
  for (int k = 0; k < 3; ++k) {
    INFO(r.params[size_t(k)].name << " = " << r.value[k] << " +- " << r.stdErr[k]);
    CHECK(r.value[k] == Approx(truth[k]).epsilon(0.10));
    // the shot-resampling error exists over 12 shots, and the reported one is at least it
    CHECK(std::isfinite(r.stdErrShots[k]));
    CHECK(r.stdErr[k] >= r.stdErrShots[k]);
  }
  // most shots at the noise floor (the median shot within 1.5 floors)
  std::vector<double> per;
  for (const CaseFit& c : r.cases) per.push_back(c.rmse);
  std::nth_element(per.begin(), per.begin() + long(per.size() / 2), per.end());
  CHECK(per[per.size() / 2] < 1.5 * r.noiseFloor);
}

TEST_CASE("dataset folds: contiguous blocks, mod, and groups of a field kept together", "[diagnose][dataset]") {
  CHECK(assignFolds(6, 3, "contiguous") == std::vector<int>{0, 0, 1, 1, 2, 2});
  CHECK(assignFolds(5, 2, "mod") == std::vector<int>{0, 1, 0, 1, 0});
  const std::vector<int> f = assignFolds(6, 2, "field", {"a", "b", "a", "c", "b", "a"});
  CHECK(f[0] == f[2]);
  CHECK(f[2] == f[5]);
  CHECK(f[1] == f[4]);
  CHECK(f[0] != f[1]);  // the largest group alone, the others dealt to the smaller fold
  CHECK_THROWS_AS(assignFolds(4, 3, "field", {"a", "a", "b", "b"}), InputError);
  CHECK_THROWS_AS(assignFolds(4, 2, "random"), InputError);
  CHECK_THROWS_AS(assignFolds(3, 5, "contiguous"), InputError);
}

TEST_CASE("paired gate: a sign test over shots with a margin; the median rule on few shots", "[diagnose][dataset]") {
  const std::vector<double> before = {10, 10, 10, 10, 10, 10, 10, 10};
  // 7 better by more than the margin, 1 worse: p = 9/256
  std::vector<double> after = {5, 5, 5, 5, 5, 5, 5, 12};
  PairedGate g = pairedGate(before, after, 1.0);
  CHECK(g.better == 7);
  CHECK(g.worse == 1);
  CHECK(g.p == Approx(9.0 / 256.0));
  CHECK(g.paired);
  CHECK(g.passed);
  // within the margin counts for neither side
  after = {9.5, 9.5, 9.5, 9.5, 9.5, 9.5, 9.5, 9.5};
  g = pairedGate(before, after, 1.0);
  CHECK(g.better == 0);
  CHECK_FALSE(g.passed);
  // 6 of 8 better: p = 37/256 > 0.05
  after = {5, 5, 5, 5, 5, 5, 12, 12};
  CHECK_FALSE(pairedGate(before, after, 1.0).passed);
  // few shots: the held-out median must fall
  g = pairedGate({10, 10, 10}, {9, 9, 11}, 0.1);
  CHECK_FALSE(g.paired);
  CHECK(g.passed);
}

TEST_CASE("diagnose a dataset, nested validation: each outer fold's physics comes from the other folds alone", "[diagnose][dataset]") {
  // a hidden rail restitution shared by 8 short shots; 2 outer folds
  std::vector<FitCase> cases = synthCases({"e_rail=0.86"}, 8, 5);
  DatasetDiagnoseOptions opt;
  opt.only = {"e_rail"};
  opt.maxRungs = 1;
  opt.outerFolds = 2;
  opt.jobs = 2;
  opt.reprofile = false;
  std::vector<FitCase> a = cases;
  const DatasetDiagnosis d = diagnoseDataset(a, opt);
  REQUIRE(d.nested.folds == 2);
  REQUIRE(d.nested.perFold.size() == 2);
  CHECK(d.nested.fold == std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1});
  // every shot scored held out, both ways
  for (size_t i = 0; i < cases.size(); ++i) {
    CHECK(std::isfinite(d.nested.refit[i]));
    CHECK(std::isfinite(d.nested.predict[i]));
  }
  // the folds' physics differs from the all-shot physics (trained on other shots)
  REQUIRE(d.set == std::vector<std::string>{"e_rail"});
  const double all = d.ladder.back().fit.value[0];
  for (const NestedValidation::Fold& f : d.nested.perFold) {
    REQUIRE(f.params.size() == 1);
    CHECK(f.params[0].second != all);
    CHECK(f.params[0].second == Approx(0.86).margin(0.03));
  }
  // no scored shot enters a choice: the second fold's shots replaced by other shots leave the
  // first fold's ladder (trained on the second fold) as it was... and the second fold's ladder,
  // trained on the first fold, exactly as it was
  std::vector<FitCase> b = cases;
  const std::vector<FitCase> other = synthCases({"e_rail=0.70"}, 8, 77);
  for (size_t i = 4; i < 8; ++i) b[i].measured = other[i].measured, b[i].before = other[i].before;
  const DatasetDiagnosis e = diagnoseDataset(b, opt);
  REQUIRE(e.nested.perFold.size() == 2);
  REQUIRE(e.nested.perFold[1].params.size() == d.nested.perFold[1].params.size());
  for (size_t k = 0; k < d.nested.perFold[1].params.size(); ++k)
    CHECK(e.nested.perFold[1].params[k].second == d.nested.perFold[1].params[k].second);
  for (size_t i = 4; i < 8; ++i) CHECK(e.nested.predict[i] != d.nested.predict[i]);
}

TEST_CASE("prediction score: at the noise floor under the true physics, far off under another", "[diagnose][dataset]") {
  std::vector<FitCase> cases = synthCases({"mu_cloth=0.16"}, 3, 8);
  PredictionOptions po;
  po.jobs = 2;
  std::vector<FitCase> right = cases;
  for (FitCase& c : right) c.model.params.mu_cloth = 0.16;
  const std::vector<ShotPrediction> good = predictShots(right, po), bad = predictShots(cases, po);
  std::vector<double> g, b;
  for (size_t i = 0; i < cases.size(); ++i) {
    REQUIRE(good[i].ok);
    // under the exact physics no prediction in a wrong basin (a small strike error still grows
    // over a long shot: above the floor is allowed, centimetres are not)
    CHECK(good[i].cue < 0.05);
    CHECK(good[i].windowEnd < cases[i].measured.t1());  // the strike saw only the opening
    g.push_back(good[i].cue), b.push_back(bad[i].cue);
  }
  std::sort(g.begin(), g.end());
  std::sort(b.begin(), b.end());
  CHECK(g[1] < 5 * 0.0007);  // the median within 5 noise floors (0.5 mm noise and 1 mm rounding)
  CHECK(b[1] > 5 * g[1]);    // the wrong cloth friction is far off
}
