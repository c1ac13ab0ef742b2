// rail_formula (src/physics/laws/rail_formula.cpp): the formulas against the laws they spell
// out (Han Eq. 26 / 27, rail_constant, rail_quadratic), bad formulas and out-of-range values as
// bad input naming the key, and shots on two threads at once.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "carom/core/error.h"
#include "carom/io/scene_writer.h"
#include "carom/physics/impact.h"
#include "carom/physics/law.h"
#include "carom/physics/rail_formula.h"
#include "carom/physics/strike.h"
#include "fixtures.h"

using namespace carom;

namespace {
const BallSpec kBall{};
const PhysicsParams kBase{};

// a three-ball shot on the han2005 table with `rail` as its only effect
std::string shotScene(const std::string& rail) {
  return R"({"table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "yellow", "pos": [1.9, 0.95]}, {"id": "red", "pos": [0.95, 0.32]}],
    "shot": {"ball": "white", "speed": 2.4, "aim_deg": 25, "cue_point": "RF"},
    "physics": {"preset": "han2005", "effects": [)" +
      rail + "]}}";
}

const ActiveLaw& railOf(const Scene& sc) {
  const ActiveLaw* a = sc.model.activeImpact(LawKind::CushionImpact);
  REQUIRE(a);
  return *a;
}

// every law gets the same incoming states: speeds, incidences, spins, towards the top cushion
template <class F>
void overStates(F&& f) {
  for (double speed : {0.002, 0.3, 1.2, 2.5, 4.0})
    for (double ang : {0.0, 0.4, 1.0, 1.45})
      for (double wz : {-40.0, 0.0, 25.0}) {
        BallState b;
        b.v = speed * Vec2(std::sin(ang), std::cos(ang));
        b.w = Vec3(-b.v.y() / kBall.R, b.v.x() / kBall.R, wz);
        f(b);
      }
}

void apply(const ActiveLaw& a, BallState& b) {
  a.law->cushion(kBall, kBase, a.params.data(), a.data.get(), Vec2(0, 1), b);
}
}  // namespace

TEST_CASE("rail_formula: Han's formulas, and no formula at all, are Han's Eq. 26 / 27 law", "[physics][laws]") {
  const Law* law = findLaw("rail_formula");
  REQUIRE(law);
  CHECK(law->kind == LawKind::CushionImpact);
  CHECK(!law->candidate);
  const ActiveLaw han = makeRailFormulaLaw({}, "test");  // empty e and mu: Han's
  const ActiveLaw bare = activate("rail_formula");       // no scene data (carom law)
  overStates([&](const BallState& in) {
    BallState a = in, b = in, c = in;
    apply(han, a);
    apply(bare, c);
    hanCushionImpact(kBall, kBase.eps, NAN, NAN, b.v, b.w, Vec2(0, 1));
    CHECK((a.v - b.v).norm() == 0.0);  // the same hanRailRestitution / hanRailFriction
    CHECK((a.w - b.w).norm() == 0.0);
    CHECK((c.v - b.v).norm() == 0.0);
  });
}

TEST_CASE("rail_formula: constants and named parameters spell out rail_constant and rail_quadratic",
          "[physics][laws]") {
  const Scene constant = test::scene(shotScene(R"({"name": "rail_formula", "e": "0.82", "mu": "0.17"})"));
  const Scene quad = test::scene(shotScene(
      R"({"name": "rail_formula", "params": {"a": 0.7, "b": 0.12, "c": -0.03, "m0": 0.3, "m1": -0.1},
          "bounds": {"a": [0, 1]}, "e": "a + b*vn + c*vn^2", "mu": "m0 + m1*theta"})"));
  const ActiveLaw& fq = railOf(quad);
  REQUIRE(fq.info.size() == 5);
  CHECK(fq.info[0].name == "a");
  CHECK(fq.info[0].hi == 1.0);
  const Law* rc = findLaw("rail_constant");
  const Law* rq = findLaw("rail_quadratic");
  const double pc[] = {0.82, 0.17};
  const double pq[] = {0.7, 0.12, -0.03, 0.3, -0.1, 0.0};
  overStates([&](const BallState& in) {
    BallState a = in, b = in, c = in, d = in;
    apply(railOf(constant), a);
    rc->cushion(kBall, kBase, pc, nullptr, Vec2(0, 1), b);
    CHECK((a.v - b.v).norm() == 0.0);
    apply(fq, c);
    rq->cushion(kBall, kBase, pq, nullptr, Vec2(0, 1), d);
    CHECK((c.v - d.v).norm() < 1e-12);
    CHECK((c.w - d.w).norm() < 1e-9);
  });
  // the parameter values the law is given are the ones used (a fit changes them)
  ActiveLaw moved = fq;
  moved.params[0] = 0.9;
  const double pm[] = {0.9, 0.12, -0.03, 0.3, -0.1, 0.0};
  BallState a, b;
  a.v = b.v = Vec2(0.3, 1.1);
  apply(moved, a);
  rq->cushion(kBall, kBase, pm, nullptr, Vec2(0, 1), b);
  CHECK((a.v - b.v).norm() < 1e-12);
}

TEST_CASE("rail_formula: a bad formula is bad input naming its key", "[physics][laws]") {
  auto message = [](const std::string& rail) {
    try {
      test::scene(shotScene(rail));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message(R"({"name": "rail_formula", "e": "0.9 - 0.1*"})").find("physics.effects[0].e:") != std::string::npos);
  CHECK(message(R"({"name": "rail_formula", "mu": "0.2 + k*theta"})").find("physics.effects[0].mu:") !=
        std::string::npos);
  CHECK(message(R"({"name": "rail_formula", "params": {"vn": 1}, "e": "vn"})").find("physics.effects[0].params.vn") !=
        std::string::npos);
  CHECK(message(R"({"name": "rail_formula", "e": 0.8})").find("physics.effects[0].e: expected a string") !=
        std::string::npos);
  CHECK(message(R"({"name": "rail_formula", "eps": "0.8"})").find("unknown key \"eps\"") != std::string::npos);
}

TEST_CASE("rail_formula: a value outside [0, 1] at an impact is bad input naming its key", "[physics][laws][cli]") {
  // e > 1 below 0.5 m/s normal speed: the shot runs until the first slow impact
  const Scene sc = test::scene(shotScene(R"({"name": "rail_formula", "e": "1.5 - vn"})"));
  std::string msg;
  try {
    test::run(sc);
  } catch (const InputError& e) {
    msg = e.what();
  }
  CHECK(msg.find("test.json: physics.effects[0].e: formula \"1.5 - vn\" gives e = ") != std::string::npos);
  CHECK(msg.find("it must lie in [0, 1]") != std::string::npos);
  // on the command line: one line, exit 1, no trajectory written
  const auto dir = test::tempDir("rail_formula_range");
  const std::string scene = (dir / "scene.json").string(), out = (dir / "t.csv").string();
  std::ofstream(scene) << shotScene(R"({"name": "rail_formula", "mu": "theta - 0.3"})");
  const std::string err = (dir / "err.txt").string();
  CHECK(test::runCli("simulate " + scene + " --out " + out, "/dev/null", err) == 1);
  const std::string text = test::slurp(err);
  CHECK(text.find("physics.effects[0].mu:") != std::string::npos);
  CHECK(std::count(text.begin(), text.end(), '\n') == 1);
  CHECK(!std::filesystem::exists(out));
}

TEST_CASE("rail_formula: shots on two threads at once give the serial results bit for bit", "[physics][laws]") {
  // the models are copies of one another (they share the compiled expressions) and the
  // original; each thread evaluates its own copy of the parsers
  const Scene sc = test::scene(shotScene(
      R"J({"name": "rail_formula", "params": {"a": 0.93}, "e": "a - 0.08*vn", "mu": "0.12 + 0.1*sin(theta)"})J"));
  auto events = [&](const Model& m) {
    std::vector<double> t;
    State s0 = sc.initial;
    applyStrike(m, *sc.strike, s0, "test");
    EvolveOptions eo;
    eo.strikeBall = 0;
    for (const Event& e : simulate(m, s0, eo).events) t.push_back(e.t);
    return t;
  };
  const std::vector<double> serial = events(sc.model);
  REQUIRE(serial.size() > 6);
  std::vector<std::vector<double>> got[2];
  auto work = [&](int id) {
    const Model copy = sc.model;
    for (int r = 0; r < 4; ++r) got[id].push_back(events(id == 0 ? copy : sc.model));
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  for (int id = 0; id < 2; ++id)
    for (const auto& t : got[id]) CHECK(t == serial);
}

TEST_CASE("rail_formula: a scene written back keeps its formulas", "[physics][laws]") {
  const std::string text = shotScene(R"({"name": "rail_formula", "params": {"a": 0.9}, "e": "a - 0.05*vn"})");
  Scene sc = test::scene(text);
  Model fitted = sc.model;
  fitted.laws[0].params[0] = 0.85;  // as a fit would leave it
  const nlohmann::json j = sceneWithStrike(text, "test.json", fitted, sc.initial.ids, *sc.strike);
  const nlohmann::json& rail = j["physics"]["effects"][0];
  CHECK(rail["name"] == "rail_formula");
  CHECK(rail["e"] == "a - 0.05*vn");
  CHECK(rail["params"]["a"] == 0.85);
  CHECK(railOf(test::scene(j.dump())).params[0] == 0.85);
}
