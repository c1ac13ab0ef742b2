// Synthetic datasets (carom synth --dataset): the layout of a tracked dataset with the truth
// apart, the same files for the same seed; a tracker's time-correlated error with the law it
// states.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "carom/core/error.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/synth.h"
#include "carom/diagnose/synth_dataset.h"
#include "carom/io/simulate_scene.h"
#include "fixtures.h"
#include "synth_cases.h"

using namespace carom;
namespace fs = std::filesystem;

namespace {
const char* const kTemplate = test::kSynthTemplate;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path makeDataset(const std::string& name, std::uint64_t seed, int shots) {
  const fs::path dir = test::tempDir(name) / "data";
  const Scene sc = test::scene(kTemplate);
  const SynthDatasetOptions o = test::trackingLike(shots, seed, 1.0, 2.0);
  const std::vector<std::string> specs = {"mu_cloth=0.16", "rail_constant:e=0.84,mu=0.22"};
  std::vector<HiddenEffect> hidden;
  for (const std::string& s : specs) hidden.push_back(parseHiddenEffect(s));
  const std::vector<SynthShot> made = synthesizeDataset(sc, hidden, o);
  writeSynthDataset(dir.string(), kTemplate, "template.json", sc, specs, hidden, o, made);
  return dir;
}
}  // namespace

TEST_CASE("synth --dataset: a tracked dataset's layout, scenes without strikes, the truth apart", "[diagnose][synth]") {
  const fs::path dir = makeDataset("synth_ds_a", 5, 3);
  REQUIRE(fs::exists(dir / "truth.json"));
  REQUIRE(fs::exists(dir / "shots.csv"));
  std::vector<FitCase> cases = loadDataset(dir.string());
  REQUIRE(cases.size() == 3);
  for (const FitCase& c : cases) {
    const nlohmann::json sc = nlohmann::json::parse(slurp(dir / "shots" / c.name / "scene.json"));
    CHECK_FALSE(sc.contains("shot"));  // nothing of the strike is told
    CHECK(sc["physics"]["preset"] == "match");
    CHECK_FALSE(sc["physics"].contains("params"));
    // the balls rest at their scene positions until the strike, and the analysis sees the told physics
    CHECK(c.model.params.mu_cloth == Approx(0.069));  // the match preset's, not the hidden 0.16
    for (const BallState& b : c.before.balls) CHECK(b.v.norm() == 0.0);
    // tracking-like rows: on the 1 mm grid
    for (const Track& tr : c.measured.tracks)
      for (const TrackSample& q : tr.samples) CHECK(std::abs(q.p.x() * 1000 - std::round(q.p.x() * 1000)) < 1e-6);
  }
  const nlohmann::json truth = nlohmann::json::parse(slurp(dir / "truth.json"));
  CHECK(truth["physics"]["mu_cloth"] == 0.16);
  CHECK(truth["physics"]["rail_constant"]["e"] == 0.84);
  REQUIRE(truth["shots"].size() == 3);
  // the strike stated in the truth reproduces the measurement: simulated under the truth physics
  const nlohmann::json& st = truth["shots"]["001"]["strike"];
  Model m = cases[0].model;
  applyHiddenEffects(m, {parseHiddenEffect("mu_cloth=0.16"), parseHiddenEffect("rail_constant:e=0.84,mu=0.22")});
  Strike s;
  s.ball = cases[0].before.indexOf(st["ball"].get<std::string>());
  s.speed = st["speed"].get<double>();
  s.aimDeg = st["aim_deg"].get<double>();
  s.side = st["side"].get<double>();
  s.height = st["height"].get<double>();
  State after = cases[0].before;
  applyStrike(m, s, after);
  const Simulation shot = simulateStruck(m, after, s.ball);
  double worst = 0.0;
  for (const Track& tr : cases[0].measured.tracks) {
    const int b = cases[0].before.indexOf(tr.ball);
    for (const TrackSample& q : tr.samples)
      worst = std::max(worst, (shot.stateAt(m, b, std::max(0.0, q.t)).p - q.p).norm());
  }
  CHECK(worst < 0.004);  // noise 0.5 mm RMS and 1 mm rounding
}

TEST_CASE("synth --dataset: the same seed gives the same files, another seed other shots; no overwrite",
          "[diagnose][synth]") {
  const fs::path a = makeDataset("synth_ds_b1", 9, 2), b = makeDataset("synth_ds_b2", 9, 2),
                 c = makeDataset("synth_ds_b3", 10, 2);
  CHECK(slurp(a / "shots" / "002" / "measured.csv") == slurp(b / "shots" / "002" / "measured.csv"));
  CHECK(slurp(a / "shots" / "002" / "measured.csv") != slurp(c / "shots" / "002" / "measured.csv"));
  const Scene sc = test::scene(kTemplate);
  CHECK_THROWS_AS(writeSynthDataset(a.string(), kTemplate, "t.json", sc, {}, {}, SynthDatasetOptions{}, {}), InputError);
  // nothing half-made beside it
  for (const auto& e : fs::directory_iterator(a.parent_path()))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("synth: a tracker's AR(1) error has the stated spread and correlation time", "[diagnose][synth]") {
  // a ball at rest seen for 200 s: what the track shows is the error alone
  const Scene sc = test::scene(R"({
    "table": {"preset": "match"},
    "balls": [ {"id": "white", "pos": [1.0, 0.7]}, {"id": "red", "pos": [2.0, 1.0]} ],
    "physics": {"preset": "match"}
  })");
  const Simulation shot = simulate(sc);
  SynthOptions o;
  o.fps = 50, o.arSd = 0.0015, o.arTau = 0.3, o.before = 0.0, o.after = 200.0;
  const Measurement m = synthesize(sc.model, shot, o);
  const Track* tr = nullptr;
  for (const Track& t : m.tracks)
    if (t.ball == "white") tr = &t;
  REQUIRE(tr);
  const std::vector<TrackSample>& q = tr->samples;
  REQUIRE(q.size() > 9000);
  double ss = 0.0, lag = 0.0;
  for (size_t k = 0; k < q.size(); ++k) {
    const double e = q[k].p.x() - 1.0;
    ss += e * e;
    if (k + 1 < q.size()) lag += e * (q[k + 1].p.x() - 1.0);
  }
  const double sd = std::sqrt(ss / double(q.size())), rho = lag / ss;
  CHECK(sd == Approx(0.0015).epsilon(0.15));
  CHECK(rho == Approx(std::exp(-0.02 / 0.3)).margin(0.03));
}
