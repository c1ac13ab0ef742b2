// The exact evolver: invariants, symmetry, determinism, and agreement of samples and events.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <sstream>
#include <thread>

#include "carom/io/trajectory_csv.h"
#include "carom/physics/sample.h"
#include "carom/stress/invariants.h"
#include "fixtures.h"

using namespace carom;

namespace {
const char* kThree = R"({
  "table": {"preset": "han2005"},
  "balls": [{"id": "white", "pos": [0.60, 0.40]}, {"id": "yellow", "pos": [1.90, 0.95]},
            {"id": "red", "pos": [0.95, 0.32]}],
  "shot": {"ball": "white", "speed": 2.5, "aim_deg": 30, "cue_point": "RF"}
})";

void requireClean(const Model& m, const Simulation& shot) {
  StressOutcome r = checkShotExact(m, shot);
  CHECK(r.maxOverlap < 1e-9);
  CHECK(r.maxOffTable < 1e-9);
  CHECK(r.maxEnergyGain < 1e-12);
  CHECK_FALSE(r.nonFinite);
  CHECK(shot.final.warnings.total() == 0);
}

// mirror a state: across x = L/2 (mirrorX) and/or y = W/2 (mirrorY); w is a pseudovector
State mirrored(const Model& m, State s, bool mx, bool my) {
  for (BallState& b : s.balls) {
    if (mx) b.p.x() = m.table.length - b.p.x(), b.v.x() = -b.v.x(), b.w = Vec3(b.w.x(), -b.w.y(), -b.w.z());
    if (my) b.p.y() = m.table.width - b.p.y(), b.v.y() = -b.v.y(), b.w = Vec3(-b.w.x(), b.w.y(), -b.w.z());
  }
  return s;
}

Cushion mirrorCushion(Cushion c, bool mx, bool my) {
  if (mx && c == Cushion::Left) return Cushion::Right;
  if (mx && c == Cushion::Right) return Cushion::Left;
  if (my && c == Cushion::Top) return Cushion::Bottom;
  if (my && c == Cushion::Bottom) return Cushion::Top;
  return c;
}
}  // namespace

TEST_CASE("a three-cushion shot keeps every invariant and ends", "[physics]") {
  Scene sc = test::scene(kThree);
  Simulation shot = test::run(sc);
  REQUIRE(shot.events.size() > 5);
  CHECK(shot.events.front().type == EventType::Strike);
  requireClean(sc.model, shot);
  for (const auto& b : shot.final.balls) CHECK(b.phase == Phase::Stationary);
}

TEST_CASE("mirror images across both axes give mirrored shots", "[physics]") {
  Scene sc = test::scene(kThree);
  State s0 = sc.struck();
  Simulation base = evolveExact(sc.model, s0);
  for (auto [mx, my] : {std::pair{true, false}, {false, true}, {true, true}}) {
    Simulation m = evolveExact(sc.model, mirrored(sc.model, s0, mx, my));
    REQUIRE(m.events.size() == base.events.size());
    for (size_t k = 0; k < base.events.size(); ++k) {
      const Event &a = base.events[k], &b = m.events[k];
      CHECK(a.type == b.type);
      CHECK(a.t == Approx(b.t).margin(1e-9));
      CHECK(a.ball == b.ball);
      if (a.type == EventType::BallCushion) CHECK(b.cushion == mirrorCushion(a.cushion, mx, my));
      double ex = mx ? sc.model.table.length - a.p.x() : a.p.x();
      double ey = my ? sc.model.table.width - a.p.y() : a.p.y();
      CHECK(b.p.x() == Approx(ex).margin(1e-9));
      CHECK(b.p.y() == Approx(ey).margin(1e-9));
    }
  }
}

TEST_CASE("same input gives the same output, bit for bit", "[physics]") {
  Scene sc = test::scene(kThree);
  auto csv = [&] {
    Simulation s = test::run(sc);
    std::ostringstream o;
    writeEventsCsv(o, s);
    writeTrajectoryCsv(o, s.ids, sampleFrames(sc.model, s, 100.0));
    return o.str();
  };
  std::string a = csv();
  CHECK(a == csv());
  CHECK(a.size() > 1000);
}

TEST_CASE("fixed-rate samples equal the evolver's state stopped at the same instant", "[physics]") {
  Scene sc = test::scene(kThree);
  State s0 = sc.struck();
  Simulation shot = evolveExact(sc.model, s0);
  auto frames = sampleFrames(sc.model, shot, 7.0);  // an odd rate: frames fall between events
  REQUIRE(frames.size() > 10);
  for (size_t k = 1; k < frames.size(); k += 3) {
    EvolveOptions o;
    o.maxTime = frames[k].t;
    Simulation cut = evolveExact(sc.model, s0, o);
    if (cut.final.warnings.timeCap == 0) continue;  // already at rest
    for (size_t i = 0; i < frames[k].balls.size(); ++i) {
      CHECK((cut.final.balls[i].p - frames[k].balls[i].p).norm() < 1e-9);
      CHECK((cut.final.balls[i].v - frames[k].balls[i].v).norm() < 1e-9);
    }
  }
  // the last frame is at or after rest, one frame interval at most
  CHECK(frames.back().t >= shot.restTime - 1e-12);
  CHECK(frames.back().t < shot.restTime + 1.0 / 7.0);
}

TEST_CASE("a rolling ball turns its markings by distance / R", "[physics]") {
  Scene sc = test::scene(R"({"balls":[{"id":"white","pos":[0.5,0.6],"vel":[1.0,0],"spin":[0,30.534351145038165,0]}]})");
  Simulation shot = test::run(sc);
  auto frames = sampleFrames(sc.model, shot, 100.0, 0.3);
  const BallState& b = frames.back().balls[0];
  double dist = b.p.x() - 0.5;
  Eigen::AngleAxisd aa(b.q);
  double angle = aa.angle();
  CHECK(std::fmod(dist / sc.model.ball.R, 2 * M_PI) == Approx(angle).margin(2e-3));
  CHECK(std::abs(aa.axis().y()) == Approx(1.0).margin(1e-6));
}

TEST_CASE("degenerate contacts: cradle, corner, parallel rolling, touching at rest", "[physics]") {
  SECTION("a row of touching balls passes the motion along") {
    Scene sc = test::scene(R"({"balls":[{"id":"a","pos":[0.5,0.6],"vel":[1.5,0]},
      {"id":"b","pos":[1.0,0.6]},{"id":"c","pos":[1.0655,0.6]},{"id":"d","pos":[1.131,0.6]}]})");
    Simulation shot = test::run(sc);
    requireClean(sc.model, shot);
    int bb = 0;
    for (const Event& e : shot.events) bb += e.type == EventType::BallBall;
    CHECK(bb >= 3);
    // the last ball of the row leaves with most of the striker's speed (e = 0.98 per contact)
    const double vStrike = shot.stateAt(sc.model, 0, shot.events.front().t - 1e-9).v.x();
    CHECK(shot.stateAt(sc.model, 3, shot.events.front().t + 1e-6).v.x() > 0.9 * vStrike);
    CHECK(shot.stateAt(sc.model, 1, shot.events.front().t + 1e-6).v.norm() < 0.1 * vStrike);
  }
  SECTION("a ball driven exactly into a corner hits both cushions and stays on the table") {
    Scene sc = test::scene(R"({"balls":[{"id":"a","pos":[2.0,0.8],"vel":[2.0,1.8]}]})");
    // aim at the corner (L-R, W-R) exactly
    sc.initial.balls[0].v = 2.0 * (Vec2(2.54 - 0.03275, 1.27 - 0.03275) - Vec2(2.0, 0.8)).normalized();
    Simulation shot = test::run(sc);
    requireClean(sc.model, shot);
    int cushions = 0;
    for (const Event& e : shot.events) cushions += e.type == EventType::BallCushion;
    CHECK(cushions >= 2);
  }
  SECTION("two balls rolling side by side at the same speed never touch") {
    Scene sc = test::scene(R"({"balls":[{"id":"a","pos":[0.3,0.5],"vel":[1.0,0],"spin":[0,30.534351145038165,0]},
      {"id":"b","pos":[0.3,0.5655],"vel":[1.0,0],"spin":[0,30.534351145038165,0]}]})");
    Simulation shot = test::run(sc);
    requireClean(sc.model, shot);
    for (const Event& e : shot.events) CHECK(e.type != EventType::BallBall);
  }
  SECTION("balls touching at rest stay at rest") {
    Scene sc = test::scene(R"({"balls":[{"id":"a","pos":[0.5,0.5]},{"id":"b","pos":[0.5655,0.5]}]})");
    Simulation shot = test::run(sc);
    CHECK(shot.events.empty());
    CHECK(shot.restTime == 0.0);
  }
  SECTION("a ball grazing a cushion at a tiny angle runs along it") {
    Scene sc = test::scene(R"({"balls":[{"id":"a","pos":[0.3,0.0335],"vel":[2.0,-0.0005]}]})");
    Simulation shot = test::run(sc);
    requireClean(sc.model, shot);
  }
}

TEST_CASE("randomized sweep: thousands of shots keep every invariant", "[physics][sweep]") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Scene base = test::scene(kThree);
  int shots = 0, events = 0;
  double worstOverlap = 0, worstOff = 0, worstGain = 0;
  int warnings = 0, nonFinite = 0;
  for (int k = 0; k < 2500; ++k) {
    Scene sc = base;
    const bool match = k % 2;
    if (match) {
      sc.model.table = tablePreset("match");
      sc.model.ball = ballPreset("match");
      sc.model.params = physicsPreset("match");
    }
    const double R = sc.model.ball.R, L = sc.model.table.length, W = sc.model.table.width;
    // random non-overlapping placement
    for (size_t i = 0; i < 3; ++i) {
      for (;;) {
        Vec2 p(R + U(rng) * (L - 2 * R), R + U(rng) * (W - 2 * R));
        bool ok = true;
        for (size_t j = 0; j < i; ++j) ok = ok && (p - sc.initial.balls[j].p).norm() >= 2 * R;
        if (ok) {
          sc.initial.balls[i].p = p;
          break;
        }
      }
    }
    Strike st;
    st.ball = 0;
    st.speed = 0.2 + 7.8 * U(rng);
    st.aimDeg = 360.0 * U(rng);
    double r = 0.7 * std::sqrt(U(rng)), a = 2 * M_PI * U(rng);
    st.side = r * std::cos(a);
    st.height = r * std::sin(a);
    st.elevationDeg = U(rng) < 0.2 ? 30.0 * U(rng) : 0.0;
    sc.strike = st;
    Simulation shot = test::run(sc);
    StressOutcome rep = checkShotExact(sc.model, shot);
    worstOverlap = std::max(worstOverlap, rep.maxOverlap);
    worstOff = std::max(worstOff, rep.maxOffTable);
    worstGain = std::max(worstGain, rep.maxEnergyGain);
    nonFinite += rep.nonFinite ? 1 : 0;
    warnings += shot.final.warnings.total();
    events += int(shot.events.size());
    ++shots;
  }
  INFO("shots " << shots << ", events " << events);
  CHECK(worstOverlap < 1e-9);
  CHECK(worstOff < 1e-9);
  CHECK(worstGain < 1e-12);
  CHECK(nonFinite == 0);
  CHECK(warnings == 0);
}

TEST_CASE("shots on two threads at once give the serial results bit for bit", "[physics]") {
  // fits run shots on worker threads: simulate() must keep no mutable state outside its
  // arguments. The models are copies of one another (a copied formula effect shares its
  // compiled expressions), run on both threads at once, and every event time and final
  // position must be the serial one exactly.
  const std::string dir = std::string(CAROM_SOURCE_DIR) + "/scenes/";
  struct Case {
    Scene sc;
  };
  std::vector<Case> cases;
  auto add = [&](Scene sc) { cases.push_back({std::move(sc)}); };
  add(loadScene(dir + "han2005_three_cushion.json"));  // the exact evolver
  Scene sloped = loadScene(dir + "han2005_three_cushion.json");
  ActiveLaw slope = activate("table_slope");
  slope.params = {-2e-4, 6e-4};
  sloped.model.laws.push_back(slope);
  add(sloped);  // the general evolver
  add(test::scene(R"J({
    "table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "yellow", "pos": [1.9, 0.95]}, {"id": "red", "pos": [0.95, 0.32]}],
    "shot": {"ball": "white", "speed": 2.0, "aim_deg": 25, "cue_point": "RF"},
    "physics": {"preset": "han2005", "effects": [{"name": "formula", "params": {"c": 0.02, "ay": 0.0004},
      "force": ["-m*c*speed*vx", "m*g*ay - m*c*speed*vy"], "torque": ["0", "0", "-0.0001*wz"]}]}})J"));
  REQUIRE(cases[0].sc.model.laws.empty());
  REQUIRE(cases[1].sc.model.hasMotionEffects());

  struct Outcome {
    std::vector<double> times;
    std::vector<double> finals;  // x, y of each ball
    bool operator==(const Outcome&) const = default;
  };
  // the cue strike, the shot, and its samples, all on the calling thread
  auto outcome = [](const Model& m, const Scene& sc) {
    State s0 = sc.initial;
    applyStrike(m, *sc.strike, s0, "test");
    EvolveOptions eo;
    eo.strikeBall = 0;
    const Simulation shot = simulate(m, s0, eo);
    Outcome o;
    for (const Event& e : shot.events) o.times.push_back(e.t);
    for (const BallState& b : shot.final.balls) o.finals.insert(o.finals.end(), {b.p.x(), b.p.y()});
    // and the path read back halfway (the stateAt path)
    for (size_t i = 0; i < shot.ids.size(); ++i) {
      const Vec2 p = shot.stateAt(m, int(i), 0.5 * shot.restTime).p;
      o.finals.insert(o.finals.end(), {p.x(), p.y()});
    }
    for (const Frame& f : sampleFrames(m, shot, 10.0))
      for (const BallState& b : f.balls) o.finals.insert(o.finals.end(), {b.p.x(), b.p.y(), b.q.w()});
    return o;
  };
  std::vector<Outcome> serial;
  for (const Case& c : cases) serial.push_back(outcome(c.sc.model, c.sc));

  // each thread runs every case a few times, the formula shot first, on its own model copies
  // (thread 0) or on the shared originals (thread 1)
  constexpr int kRounds = 3;
  std::vector<Outcome> got[2];
  auto work = [&](int id) {
    std::vector<Model> models;
    for (const Case& c : cases) models.push_back(c.sc.model);
    for (int r = 0; r < kRounds; ++r)
      for (size_t k = cases.size(); k-- > 0;)
        got[id].push_back(outcome(id == 0 ? models[k] : cases[k].sc.model, cases[k].sc));
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  for (int id = 0; id < 2; ++id) {
    REQUIRE(got[id].size() == kRounds * cases.size());
    for (size_t q = 0; q < got[id].size(); ++q) {
      const size_t k = cases.size() - 1 - q % cases.size();
      INFO("thread " << id << ", case " << k);
      CHECK(got[id][q] == serial[k]);
    }
  }
}
