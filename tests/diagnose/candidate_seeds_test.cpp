// A local law in the diagnosis: its fit starts at the data's hotspots and where the baseline
// leaves the data, a verdict naming it reads as a place, and a dip hidden in synthetic shots and
// in a small dataset is named as a local effect near its centre with its depth.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "carom/diagnose/candidate_seeds.h"
#include "carom/diagnose/dataset_diagnosis.h"
#include "carom/diagnose/diagnose.h"
#include "carom/physics/law.h"
#include "measured_case.h"

using namespace carom;

namespace {
// the bed_dip of a model's laws (nullptr when it is off)
const ActiveLaw* dipOf(const Model& m) {
  for (const ActiveLaw& a : m.laws)
    if (a.law == findLaw("bed_dip")) return &a;
  return nullptr;
}

// the model with bed_dip on at (x0, y0), depth, sigma
Model withDip(Model m, double x0, double y0, double depth, double sigma) {
  std::vector<std::string> names = {"bed_dip"};
  resolveFreeParams(m, names, "test");
  for (ActiveLaw& a : m.laws)
    if (a.law == findLaw("bed_dip")) a.params = {depth, x0, y0, sigma};
  return m;
}

// the local effect `d` names is the dip hidden at (x0, y0) with `depth`: within 15 cm, depth
// within 30 %
void checkNamed(const std::vector<LocalEffect>& local, double x0, double y0, double depth) {
  REQUIRE(local.size() == 1);
  const LocalEffect& e = local[0];
  INFO(e.sentence);
  CHECK(e.law == "bed_dip");
  CHECK(e.dip == (depth > 0));
  CHECK(std::hypot(e.x - x0, e.y - y0) < 0.15);
  CHECK(e.depth == Approx(std::abs(depth)).epsilon(0.3));
}
}  // namespace

TEST_CASE("candidate seeds: a local law starts at each hint with its centre, width and depth", "[diagnose][seeds]") {
  CHECK(seededCandidate("bed_dip"));
  CHECK_FALSE(seededCandidate("table_slope"));
  CHECK_FALSE(seededCandidate("mu_cloth"));
  const Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json");
  const Model start = withDip(sc.model, 1.27, 0.635, 0.0, 0.12);
  CandidateHints h;
  h.local.push_back({Vec2(0.8, 0.4), 0.09, 0.0012, 20.0, "hotspot"});
  h.local.push_back({Vec2(2.0, 1.0), 0.25, -0.002, 0.0, "localisation"});
  h.local.push_back({Vec2(9.0, -3.0), 0.01, 0.02, 0.0, "hotspot"});  // outside every bound
  const std::vector<Model> starts = candidateStarts(start, "bed_dip", h);
  REQUIRE(starts.size() == 3);
  const ActiveLaw* a = dipOf(starts[0]);
  REQUIRE(a);
  CHECK(a->params == std::vector<double>{0.0012, 0.8, 0.4, 0.09});
  CHECK(dipOf(starts[1])->params == std::vector<double>{-0.002, 2.0, 1.0, 0.25});
  // clamped into the law's bounds
  const ActiveLaw* far = dipOf(starts[2]);
  for (size_t k = 0; k < far->params.size(); ++k) {
    CHECK(far->params[k] >= far->info[k].lo);
    CHECK(far->params[k] <= far->info[k].hi);
  }
  // a global candidate has no starts of its own
  CHECK(candidateStarts(start, "table_slope", h).empty());
}

TEST_CASE("candidate seeds: a shot with a hidden dip gives a hint at the dip", "[diagnose][seeds]") {
  // the white rolls over (1.45, 0.76) between its second and third second
  const FitCase c = carom::test::measuredCase("han2005_three_cushion.json",
                                              "bed_dip:depth=0.0013,x0=1.45,y0=0.76,sigma=0.12", 3, 0.001, 120.0, 0.0);
  const CandidateHints h = hintsFromData({c});
  REQUIRE_FALSE(h.local.empty());
  CHECK(h.local[0].from == "hotspot");
  CHECK(std::hypot(h.local[0].c.x() - 1.45, h.local[0].c.y() - 0.76) < 0.15);
  CHECK(h.local[0].depth > 0.0);  // a dip
  // the same shot without the dip: no hotspot
  const FitCase flat = carom::test::measuredCase("han2005_three_cushion.json", "", 3, 0.001, 120.0, 0.0);
  CHECK(hintsFromData({flat}).local.empty());
}

TEST_CASE("local effects: a verdict naming bed_dip reads as a place with its depth", "[diagnose][seeds]") {
  const Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json");
  const Model m = withDip(sc.model, 1.452, 0.761, 0.00131, 0.118);
  std::vector<LocalEffect> e = localEffects(m, {"bed_dip"});
  REQUIRE(e.size() == 1);
  CHECK(e[0].dip);
  CHECK(e[0].x == 1.452);
  CHECK(e[0].depth == Approx(0.00131));
  CHECK(e[0].sentence == "a local dip near (1.45, 0.76) m, depth 1.3 mm (width 12 cm)");
  const nlohmann::json j = localEffectsJson(e);
  CHECK(j[0]["kind"] == "dip");
  CHECK(j[0]["x_m"].get<double>() == 1.452);
  CHECK(j[0]["depth_m"].get<double>() == Approx(0.00131));
  CHECK(j[0]["depth_stderr_m"].is_null());
  // a bump, and a verdict without a local law
  e = localEffects(withDip(sc.model, 0.5, 0.4, -0.001, 0.1), {"bed_dip", "mu_cloth"});
  REQUIRE(e.size() == 1);
  CHECK_FALSE(e[0].dip);
  CHECK(e[0].sentence == "a local bump near (0.50, 0.40) m, height 1.0 mm (width 10 cm)");
  CHECK(localEffects(sc.model, {"table_slope"}).empty());
}

namespace {
// the global candidates the diagnosis named on dip shots before bed_dip was one, beside it
const std::vector<std::string> kRivals = {"bed_dip", "table_slope", "mu_cloth", "M_R", "air_drag"};
}  // namespace

TEST_CASE("diagnose: a dip hidden in single shots is named as a local effect near its centre", "[diagnose][slow]") {
  struct Shot {
    const char* scene;
    double x0, y0, depth, fps;
    std::uint64_t seed;
  };
  // balls roll over or beside each dip; 1 mm noise; depths 1-1.5 mm, sigma 12 cm
  const Shot shots[] = {
      {"han2005_three_cushion.json", 1.45, 0.76, 0.0013, 120.0, 3},
      {"han2005_one_cushion.json", 1.60, 0.78, 0.0015, 120.0, 4},
      {"han2005_two_cushion.json", 1.30, 0.31, 0.0012, 240.0, 5},
  };
  // Each dip must be named, where it is and as deep as it is. (Before the localisation's
  // segment centres were starts, the two-cushion shot's fit stopped in a wrong minimum and the
  // one-cushion shot's verdict was M_R.)
  int named = 0;
  for (const Shot& s : shots) {
    char spec[120];
    std::snprintf(spec, sizeof spec, "bed_dip:depth=%g,x0=%g,y0=%g,sigma=0.12", s.depth, s.x0, s.y0);
    INFO(s.scene << " " << spec);
    const FitCase c = carom::test::measuredCase(s.scene, spec, s.seed, 0.001, s.fps, 0.0);
    DiagnoseOptions o;
    o.only = kRivals;
    const Diagnosis d = diagnose(c, o);
    const bool dip = std::find(d.verdict.set.begin(), d.verdict.set.end(), "bed_dip") != d.verdict.set.end();
    CHECK(dip);
    if (!dip) continue;
    CHECK(verdictLine(d.verdict) == "most likely missing: bed_dip");
    checkNamed(d.local, s.x0, s.y0, s.depth);
    ++named;
  }
  CHECK(named == 3);
}

TEST_CASE("diagnose: a shot with nothing hidden does not name bed_dip", "[diagnose][slow]") {
  const FitCase c = carom::test::measuredCase("han2005_one_cushion.json", "", 4, 0.001, 120.0, 0.0);
  DiagnoseOptions o;
  o.only = kRivals;
  const Diagnosis d = diagnose(c, o);
  CHECK(d.local.empty());
  CHECK(std::find(d.verdict.set.begin(), d.verdict.set.end(), "bed_dip") == d.verdict.set.end());
}

TEST_CASE("diagnose a dataset: a dip hidden in a few shots is named as a local effect near its centre",
          "[diagnose][dataset]") {
  // four shots; the white of two of them rolls over the dip at (1.50, 0.78)
  const char* spec = "bed_dip:depth=0.0014,x0=1.50,y0=0.78,sigma=0.12";
  std::vector<FitCase> cases;
  std::uint64_t seed = 31;
  for (const char* scene :
       {"han2005_one_cushion.json", "han2005_two_cushion.json", "han2005_three_cushion.json", "han2005_carom.json"})
    cases.push_back(carom::test::measuredCase(scene, spec, seed++, 0.001, 120.0, 0.0));
  DatasetDiagnoseOptions opt;
  opt.outerFolds = 0;
  opt.only = {"bed_dip", "table_slope", "mu_cloth"};
  opt.maxRungs = 2;
  opt.jobs = 2;
  const DatasetDiagnosis d = diagnoseDataset(cases, opt);
  CHECK(d.set == std::vector<std::string>{"bed_dip"});
  checkNamed(d.local, 1.50, 0.78, 0.0014);
}
