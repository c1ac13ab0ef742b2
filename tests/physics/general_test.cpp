// The general evolver (adaptive Dormand-Prince with dense output): it must reproduce the exact
// evolver on the baseline, and follow closed forms where an effect has one.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

#include "carom/physics/evolve.h"
#include "carom/physics/law.h"
#include "carom/physics/motion.h"
#include "fixtures.h"

using namespace carom;
using carom::test::scene;

// every allocation of the test program is counted (array and nothrow forms call this one);
// not under AddressSanitizer, whose allocator owns new and delete
#ifndef __SANITIZE_ADDRESS__
namespace {
std::atomic<long> gAllocations{0};
}
// (kept out of line: inlined, GCC would pair the malloc and free it sees with new and delete)
[[gnu::noinline]] void* operator new(std::size_t size) {
  ++gAllocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace {
// largest centre distance between two shots of the same scene over [0, tEnd], checked at the
// events of both and on a fine grid
double maxPathGap(const Model& model, const Simulation& a, const Simulation& b, double tEnd) {
  double gap = 0.0;
  for (size_t i = 0; i < a.ids.size(); ++i)
    for (int k = 0; k <= 4000; ++k) {
      const double t = tEnd * k / 4000.0;
      gap = std::max(gap, (a.stateAt(model, int(i), t).p - b.stateAt(model, int(i), t).p).norm());
    }
  return gap;
}

std::string threeBalls(double speed, double aim, const char* cue, const char* preset = "han2005") {
  char buf[900];
  std::snprintf(buf, sizeof buf, R"({
    "table": {"preset": "%s"},
    "balls": [{"id": "white", "pos": [0.55, 0.40]}, {"id": "yellow", "pos": [1.95, 0.90]},
              {"id": "red", "pos": [0.95, 0.30]}],
    "shot": {"ball": "white", "speed": %g, "aim_deg": %g, "cue_point": "%s"},
    "physics": {"preset": "%s"}})",
                preset, speed, aim, cue, preset);
  return buf;
}
}  // namespace

TEST_CASE("the general evolver agrees with the exact one on the baseline to 1e-6 m", "[physics][general]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> aim(0.0, 360.0), speed(0.8, 5.0);
  const char* cues[] = {"C", "RF", "LD", "F", "D", "R"};
  for (int k = 0; k < 12; ++k) {
    const Scene sc = scene(threeBalls(speed(rng), aim(rng), cues[k % 6], k % 2 ? "match" : "han2005"));
    EvolveOptions opt;
    opt.strikeBall = 0;
    const Simulation exact = evolveExact(sc.model, sc.struck(), opt);
    const Simulation general = evolveGeneral(sc.model, sc.struck(), opt);
    INFO("shot " << k << ": " << exact.events.size() << " events, rest " << exact.restTime);
    // the same events, in the same order, at the same times; events at one instant (two balls
    // of a collision changing phase together) in either order
    REQUIRE(general.events.size() == exact.events.size());
    for (size_t e = 0; e < exact.events.size(); ++e) {
      size_t a = e, b = e + 1;  // the exact run's events at this one's instant: [a, b)
      while (a > 0 && std::abs(exact.events[a - 1].t - exact.events[e].t) < 1e-9) --a;
      while (b < exact.events.size() && std::abs(exact.events[b].t - exact.events[e].t) < 1e-9) ++b;
      bool matched = false;
      for (size_t q = a; q < b; ++q)
        matched = matched ||
            (general.events[e].type == exact.events[q].type && general.events[e].ball == exact.events[q].ball);
      CHECK(matched);
      // a grazing contact's time is ill-conditioned (dt = dx / v_n): there only the path counts
      bool grazing = false;  // this event, or one within 10 ms after a grazing contact
      for (size_t q = 0; q <= e; ++q)
        grazing = grazing ||
            (exact.events[q].type == EventType::BallCushion && exact.events[q].speed < 0.05 &&
             exact.events[e].t - exact.events[q].t < 0.01);
      CHECK(general.events[e].t == Approx(exact.events[e].t).margin(grazing ? 1e-3 : 1e-6));
    }
    CHECK(general.restTime == Approx(exact.restTime).margin(1e-5));
    CHECK(maxPathGap(sc.model, exact, general, exact.restTime + 0.1) < 1e-6);
  }
}

TEST_CASE("simulate() keeps the exact evolver for the baseline and switches for motion effects", "[physics][general]") {
  Scene sc = scene(threeBalls(3.0, 30.0, "C"));
  CHECK_FALSE(sc.model.hasMotionEffects());
  sc.model.laws.push_back(activate("table_slope"));
  CHECK(sc.model.hasMotionEffects());
  const Simulation s = simulate(sc.model, sc.struck());
  CHECK_FALSE(s.knots.empty());  // dense output only comes from the general evolver
}

TEST_CASE("a ball rolling down a sloped bed accelerates by 5/7 g sin(alpha)", "[physics][general]") {
  // rolling without slip on an incline: m a = m g sin(a) - f, I alpha = f R, a = alpha R
  // => a = g sin(a) / (1 + I / (m R^2)) = (5/7) g sin(a); the rolling resistance M_R opposes it
  Scene sc = scene(R"({
    "table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [0.3, 0.7], "vel": [0.5, 0.0], "spin": [0, 17.543859649122805, 0]}],
    "physics": {"preset": "han2005", "params": {"M_R": 0.0, "M_z": 0.0},
                "effects": [{"name": "table_slope", "params": {"slope_x": 0.004}}]}})");
  const double R = sc.model.ball.R;
  sc.initial.balls[0].w = Vec3(0.0, 0.5 / R, 0.0);
  sc.initial.balls[0].phase = Phase::Rolling;
  const Simulation s = simulate(sc.model, sc.initial);
  const double a = 5.0 / 7.0 * sc.model.params.g * std::sin(0.004);
  for (double t : {0.2, 0.6, 1.0}) {
    const BallState b = s.stateAt(sc.model, 0, t);
    CHECK(b.v.x() == Approx(0.5 + a * t).epsilon(1e-6));
    CHECK(b.p.x() == Approx(0.3 + 0.5 * t + 0.5 * a * t * t).epsilon(1e-6));
    CHECK(b.v.y() == Approx(0.0).margin(1e-9));
    CHECK(b.w.y() * R == Approx(b.v.x()).epsilon(1e-6));  // still rolling
  }
}

TEST_CASE("a slow roll down the fall line, in held steps, follows its closed form", "[physics][general]") {
  // slower than 5 cm/s the rolling resistance keeps one direction over a step, and under a
  // uniform push such a step is its exact quadratic; along the fall line the direction never
  // turns, so the ball decelerates at (5/7) (M_R / (m R) - g alpha) (Han Eq. 7/8 with the pull
  // m g alpha) until it rests, held by the cloth (m g alpha R < M_R)
  Scene sc = scene(R"({
    "table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [0.5, 0.6]}],
    "physics": {"preset": "han2005", "effects": [{"name": "table_slope", "params": {"slope_x": -0.004}}]}})");
  const Model& m = sc.model;
  const double R = m.ball.R, v0 = 0.03, alpha = 0.004;
  sc.initial.balls[0].v = Vec2(-v0, 0.0);
  sc.initial.balls[0].w = Vec3(0.0, -v0 / R, 0.0);
  sc.initial.balls[0].phase = Phase::Rolling;
  REQUIRE(m.ball.m * m.params.g * alpha * R < m.params.M_R);
  const double d = 5.0 / 7.0 * (m.params.M_R / (m.ball.m * R) - m.params.g * alpha);
  const Simulation s = simulate(m, sc.initial);
  for (double t : {0.5, 1.5, 3.0}) {
    const BallState b = s.stateAt(m, 0, t);
    CHECK(b.v.x() == Approx(-(v0 - d * t)).margin(1e-12));
    CHECK(b.p.x() == Approx(0.5 - (v0 * t - 0.5 * d * t * t)).margin(1e-12));
    CHECK(b.v.y() == 0.0);
    CHECK(b.w.y() * R == Approx(b.v.x()).margin(1e-12));  // still rolling
  }
  // it rests once slower than 1 um/s (cloth_hold.h), 1e-6 / d = 1.2e-4 s before the closed form
  CHECK(s.restTime == Approx(v0 / d).margin(2e-4));
  CHECK(s.final.balls[0].phase == Phase::Stationary);
  CHECK(s.final.balls[0].p.x() == Approx(0.5 - v0 * v0 / (2.0 * d)).margin(1e-9));
  CHECK(s.final.warnings.total() == 0);
}

TEST_CASE("a resting ball on a slope stays put while static friction can hold it", "[physics][general]") {
  // the hold rule (docs/conventions.md §2): a ball at rest stays at rest while the pull, m g sin(alpha) R,
  // is below the rolling resistance moment M_R
  Scene sc = scene(R"({
    "table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [1.0, 0.6]}, {"id": "red", "pos": [0.4, 0.3], "vel": [0.3, 0.0]}],
    "physics": {"preset": "han2005",
                "effects": [{"name": "table_slope", "params": {"slope_y": 0.0001}}]}})");
  const double pull = sc.model.ball.m * sc.model.params.g * std::sin(0.0001) * sc.model.ball.R;
  REQUIRE(pull < sc.model.params.M_R);
  const Simulation s = simulate(sc.model, sc.initial);
  CHECK((s.final.balls[0].p - Vec2(1.0, 0.6)).norm() == 0.0);
}

TEST_CASE("a push just above the hold threshold starts a ball from rest along the push", "[physics][general]") {
  // pull m g alpha above M_R / R by 1 %: the ball rolls off along the fall line at
  // a = (5/7) (m g alpha - M_R / R) / m (near zero speed the resistance's direction is stiff)
  Scene sc = scene(R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [1.27, 0.635]}],
                       "physics": {"preset": "han2005"}})");
  const Model& m0 = sc.model;
  const double thr = m0.params.M_R / (m0.ball.R * m0.ball.m * m0.params.g);
  const double alpha = 1.01 * thr;
  ActiveLaw slope = activate("table_slope");
  slope.params = {alpha / std::sqrt(2.0), alpha / std::sqrt(2.0)};  // slope_x, slope_y
  sc.model.laws.push_back(slope);
  const Model& m = sc.model;
  const Simulation s = simulate(m, sc.initial);
  const double a = 5.0 / 7.0 * (m.ball.m * m.params.g * alpha - m.params.M_R / m.ball.R) / m.ball.m;
  for (double t : {0.5, 2.0, 5.0}) {
    const BallState b = s.stateAt(m, 0, t);
    CHECK(b.v.norm() == Approx(a * t).epsilon(1e-3));
    CHECK(std::abs(b.v.x() - b.v.y()) < 1e-6 * b.v.norm());  // along the fall line
  }
  CHECK(s.final.warnings.total() == 0);
  CHECK(s.events.size() < 40);
  const BallState& f = s.final.balls[0];
  CHECK(f.phase == Phase::Stationary);
  // it reaches the top cushion first; along it the pull is alpha / sqrt 2, below the threshold,
  // so it stops leaning on that cushion
  CHECK(f.p.y() == Approx(m.table.width - m.ball.R).margin(1e-9));
  CHECK(f.p.x() > 1.27 + (m.table.width - m.ball.R - 0.635));
}

TEST_CASE("a ball a slope presses on a cushion leans on it instead of bouncing for ever", "[physics][general]") {
  // rolled slowly up to the top cushion with the bed falling towards it: without a resting
  // contact it would bounce ever lower and faster (Zeno); it must lean, roll along the nose
  // and stop there, never through it
  Scene sc = scene(R"({"table": {"preset": "han2005"},
                       "balls": [{"id": "white", "pos": [0.8, 1.0], "vel": [0.4, 0.3]}],
                       "physics": {"preset": "han2005",
                                   "effects": [{"name": "table_slope", "params": {"slope_y": 0.003}}]}})");
  const Model& m = sc.model;
  const double R = m.ball.R;
  sc.initial.balls[0].w = Vec3(-0.3 / R, 0.4 / R, 0.0);
  sc.initial.balls[0].phase = Phase::Rolling;
  const Simulation s = simulate(m, sc.initial);
  CHECK(s.final.warnings.total() == 0);
  CHECK(s.events.size() < 40);
  const double top = m.table.width - R;
  double worst = -1.0;
  for (int k = 0; k <= 20000; ++k) worst = std::max(worst, s.stateAt(m, 0, s.restTime * k / 20000.0).p.y() - top);
  CHECK(worst < 1e-9);
  CHECK(s.final.balls[0].p.y() == Approx(top).margin(1e-9));
  CHECK(s.final.balls[0].p.x() > 1.0);  // it rolled on along the cushion
}

TEST_CASE("on sloped beds nothing leaves the table and no ball passes into another", "[physics][general]") {
  // random strikes on beds tilted below the hold threshold, and two shots that once let a ball
  // through a cushion: a push bringing it back within one step (from 68 nm inside the nose),
  // and an impact that left no rebound under the push
  struct Case {
    double sx, sy, speed, aim, side, height;
  };
  std::vector<Case> cases = {{5.14616e-05, -0.00163176, 3.62, 142.5, 0.21, 0.37},
                             {-0.000254396, -0.00106885, 6.06, 37.1, 0.18, -0.37}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 40; ++k)
    cases.push_back({(2 * u(rng) - 1) * 0.0035, (2 * u(rng) - 1) * 0.0035, 0.3 + 5.7 * u(rng), 360 * u(rng),
                     (2 * u(rng) - 1) * 0.5, (2 * u(rng) - 1) * 0.5});
  for (const Case& c : cases) {
    Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json");
    ActiveLaw slope = activate("table_slope");
    slope.params = {c.sx, c.sy};
    sc.model.laws.push_back(slope);
    Strike st = *sc.strike;  // the scene's (its stroke force), then these
    st.speed = c.speed, st.aimDeg = c.aim, st.side = c.side, st.height = c.height;
    State s0 = sc.initial;
    applyStrike(sc.model, st, s0, "test");
    EvolveOptions eo;
    eo.strikeBall = 0;
    const Simulation shot = simulate(sc.model, s0, eo);
    INFO("slope " << c.sx << ", " << c.sy << ", speed " << c.speed << ", aim " << c.aim);
    CHECK(shot.final.warnings.total() == 0);
    const Model& m = sc.model;
    const double R = m.ball.R;
    double out = -1.0, over = -1.0;
    for (double t = 0.0; t < shot.restTime; t += 0.002) {
      std::vector<Vec2> p;
      for (size_t i = 0; i < shot.ids.size(); ++i) {
        const Vec2 q = shot.stateAt(m, int(i), t).p;
        out = std::max({out, R - q.x(), q.x() - (m.table.length - R), R - q.y(), q.y() - (m.table.width - R)});
        p.push_back(q);
      }
      for (size_t i = 0; i < p.size(); ++i)
        for (size_t j = i + 1; j < p.size(); ++j) over = std::max(over, 2 * R - (p[i] - p[j]).norm());
    }
    CHECK(out < 1e-6);
    CHECK(over < 1e-6);
  }
}

TEST_CASE("air drag only takes energy and shortens the roll", "[physics][general]") {
  Scene base = scene(R"({
    "table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [0.3, 0.7]}],
    "shot": {"ball": "white", "speed": 0.3, "aim_deg": 0, "cue_point": "F"},
    "physics": {"preset": "han2005"}})");
  Scene drag = base;
  ActiveLaw l = activate("air_drag");
  l.params[0] = 0.05;
  drag.model.laws.push_back(l);
  const Simulation a = simulate(base.model, base.struck());
  const Simulation b = simulate(drag.model, drag.struck());
  REQUIRE_FALSE(b.knots.empty());
  // kinetic energy of the struck ball never rises between events
  double last = INFINITY;
  const double m = base.model.ball.m, I = base.model.ball.inertia();
  double tPrevEvent = 0.0;
  for (const Knot& k : b.knots[0]) {
    const double E = 0.5 * m * k.s.v.squaredNorm() + 0.5 * I * k.s.w.squaredNorm();
    bool eventBetween = false;
    for (const Event& e : b.events)
      if (e.t > tPrevEvent && e.t <= k.t) eventBetween = true;
    // (within the integration tolerance, 1e-10 of the state per step)
    if (!eventBetween) CHECK(E <= last * (1.0 + 1e-7) + 1e-12);
    last = E;
    tPrevEvent = k.t;
  }
  // a single ball rolling straight: drag stops it sooner and shorter
  REQUIRE(a.events.size() == b.events.size());
  CHECK(b.restTime < a.restTime);
  CHECK(b.final.balls[0].p.x() < a.final.balls[0].p.x());
  CHECK(b.final.balls[0].p.y() == Approx(0.7).margin(1e-9));
}

TEST_CASE("a formula effect equal to a built-in law gives the same shot", "[physics][general]") {
  // the table slope written as a formula: F = m g (sin ax, sin ay, 0)
  const Scene builtin = scene(R"({
    "table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "yellow", "pos": [1.9, 0.95]}, {"id": "red", "pos": [0.95, 0.32]}],
    "shot": {"ball": "white", "speed": 2.0, "aim_deg": 25, "cue_point": "RF"},
    "physics": {"preset": "han2005", "effects": [{"name": "table_slope", "params": {"slope_x": 0.0005, "slope_y": -0.0003}}]}})");
  const Scene formula = scene(R"J({
    "table": {"preset": "han2005"},
    "balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "yellow", "pos": [1.9, 0.95]}, {"id": "red", "pos": [0.95, 0.32]}],
    "shot": {"ball": "white", "speed": 2.0, "aim_deg": 25, "cue_point": "RF"},
    "physics": {"preset": "han2005", "effects": [{"name": "formula",
      "params": {"ax": 0.0005, "ay": -0.0003},
      "force": ["m*g*sin(ax)", "m*g*sin(ay)", "0"], "torque": ["0", "0", "0"]}]}})J");
  const Simulation a = simulate(builtin.model, builtin.struck());
  const Simulation b = simulate(formula.model, formula.struck());
  REQUIRE(a.events.size() == b.events.size());
  CHECK(maxPathGap(builtin.model, a, b, a.restTime) < 1e-6);
}

#ifndef __SANITIZE_ADDRESS__
TEST_CASE("the general evolver allocates per shot, not per step", "[physics][general]") {
  // the sloped three-cushion shot with steps ten times shorter: many more steps, and only the
  // growth of the shot's own record (its knot lists double in size) adds allocations
  Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json");
  ActiveLaw slope = activate("table_slope");
  slope.params = {0.0, 6e-4};
  sc.model.laws.push_back(slope);
  const State s0 = sc.struck();
  auto run = [&](double maxStep, long& knots) {
    GeneralOptions go;
    go.maxStep = maxStep;
    const long before = gAllocations.load();
    const Simulation shot = evolveGeneral(sc.model, s0, {}, go);
    const long count = gAllocations.load() - before;
    knots = 0;
    for (const auto& k : shot.knots) knots += long(k.size());
    CHECK(shot.final.warnings.total() == 0);
    return count;
  };
  long coarseKnots = 0, fineKnots = 0;
  const long coarse = run(GeneralOptions{}.maxStep, coarseKnots);
  const long fine = run(0.1 * GeneralOptions{}.maxStep, fineKnots);
  INFO("allocations " << coarse << " for " << coarseKnots << " knots, " << fine << " for " << fineKnots);
  REQUIRE(fineKnots > coarseKnots + 1000);
  // three knot lists, each doubling log2(fine / coarse) more times, and a margin of a few
  const double doublings = std::ceil(std::log2(double(fineKnots) / double(coarseKnots)));
  CHECK(double(fine - coarse) <= 3.0 * (doublings + 1.0) + 4.0);
}
#endif
