// Cushion contacts read at every speed (empirical_locate.cpp, empirical_contacts.cpp): shots whose
// truth is the simulator's own events, at 600 fps with 1 mm noise. A fixed subset of the contact
// table bench/empirical_contacts.cpp writes (docs/empirical.md, "How well contacts are read"):
// slow rebounds the cloth turns within millimetres of the cushion, and two corners.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "carom/diagnose/empirical.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "diagnose/empirical_common.h"

using namespace carom;

namespace {
constexpr double kDeg = M_PI / 180.0;

std::string shotScene(double x, double y, double speed, double aim, const char* cp) {
  char b[512];
  std::snprintf(b, sizeof b,
                R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [%.4f, %.4f]}],
                    "shot": {"ball": "white", "speed": %.3f, "aim_deg": %.2f, "cue_point": "%s"},
                    "physics": {"preset": "han2005"}})",
                x, y, speed, aim, cp);
  return b;
}

bool close(const Vec2& m, const Vec2& t) {
  const double ang = std::abs(std::atan2(m.x() * t.y() - m.y() * t.x(), m.dot(t)));
  return std::abs(m.norm() / t.norm() - 1.0) < 0.03 && ang < 2.0 * kDeg;
}

struct Reading {
  int total = 0, good = 0, corners = 0;
  double clothScale = 0.0;  // the last shot's
};

// the three shots below at 600 fps, 1 mm noise, the data made with `hidden` on (the analysis is
// not told); every true cushion contact from 0.2 m/s matched to its reading
Reading readShots(const std::string& hidden, bool strict) {
  Reading out;
  const struct {
    std::string scene;
    std::uint64_t seed;
  } shots[] = {{shotScene(0.3914, 0.6839, 1.243, 284.27, "R"), 1002},
               {shotScene(0.4422, 0.3038, 2.615, 24.88, "R"), 1005},
               {shotScene(1.9028, 0.6301, 2.714, 198.28, "RD"), 1010}};
  for (const auto& sh : shots) {
    const Scene sc = parseScene(sh.scene, "test.json");
    Scene tsc = sc;
    if (!hidden.empty()) applyHiddenEffects(tsc.model, {parseHiddenEffect(hidden)});
    EvolveOptions eo;
    eo.strikeBall = sc.strike->ball;
    const Simulation truth = simulate(tsc.model, tsc.struck(), eo);
    SynthOptions so;
    so.fps = 600.0, so.noise = 0.001, so.seed = sh.seed;
    FitCase c;
    c.name = "shot";
    c.model = sc.model;
    c.before = sc.initial;
    c.measured = synthesize(tsc.model, truth, so);
    const ShotEmpirics e = measureShot(c, {}, &*sc.strike);
    out.clothScale = e.clothScale;
    for (const Event& ev : truth.events) {
      if (ev.type != EventType::BallCushion) continue;
      const Vec2 vin = truth.stateBefore(tsc.model, ev.ball, ev.t).v, vout = truth.stateAt(tsc.model, ev.ball, ev.t).v;
      if (vin.norm() < 0.2) continue;
      ++out.total;
      int rows = 0;
      bool ok = false;
      for (const MeasuredCushionContact& k : e.cushions) {
        if (k.ball != ev.ball || k.cushion != ev.cushion || std::abs(k.t - ev.t) > 0.1) continue;
        ++rows;
        out.corners += k.corner;
        INFO("contact at " << ev.t << " s read at " << k.t << " s, in " << k.in.v.transpose() << " (truth "
                           << vin.transpose() << "), out " << k.out.v.transpose() << " (truth " << vout.transpose()
                           << ")");
        ok = k.in.ok && k.out.ok && std::abs(k.t - ev.t) < 0.005 && close(k.in.v, vin) && close(k.out.v, vout);
        if (strict) {
          CHECK(std::abs(k.t - ev.t) < 0.005);
          CHECK(!k.flagged());
          CHECK(ok);
        }
      }
      if (strict) CHECK(rows == 1);  // found, and once (not split into two rows)
      out.good += ok && rows == 1;
    }
    // no reading without a true contact
    for (const MeasuredCushionContact& k : e.cushions) {
      bool real = false;
      for (const Event& ev : truth.events)
        real |= ev.type == EventType::BallCushion && ev.cushion == k.cushion && std::abs(ev.t - k.t) < 0.1;
      if (strict) CHECK(real);
    }
  }
  return out;
}
}  // namespace

TEST_CASE("empirical: slow and corner cushion contacts read within 3 %, 2 deg and 5 ms at 600 fps",
          "[diagnose][empirical]") {
  // before the joint fit of both sides: the slow contact at 3.79 s (0.25 m/s in, 0.14 m/s along
  // the normal) was not found, the corners' middle sides were empty, and contact times at 600 fps
  // were placed on detection's first noisy minimum (9-49 ms early)
  const Reading r = readShots("", true);
  CHECK(r.total == 12);
  CHECK(r.good == r.total);
  CHECK(r.corners == 4);  // both corners read as two contacts with both sides
}

TEST_CASE("empirical: contacts read on a cloth twice the preset's", "[diagnose][empirical]") {
  // real cloth pulls 1.8-2.3 times the han2005 preset's mu_cloth g; the scene keeps the preset
  // on it: once for the shot, by all its contacts' sides, not per side (a penalty per side kept the
  // preset and read the rebounds' normal speed 10 % low: 7 of 11)
  const Reading r = readShots("mu_cloth=0.14", false);
  INFO(r.good << " of " << r.total << " within 3 %, 2 deg and 5 ms");
  CHECK(r.clothScale == 2.0);
  CHECK(r.total >= 10);
  CHECK(double(r.good) >= 0.8 * double(r.total));
}

TEST_CASE("empirical: a reading outside the physical range is flagged and kept out of the fits",
          "[diagnose][empirical]") {
  MeasuredCushionContact k;
  k.in.ok = k.out.ok = true;
  k.in.sigma = k.out.sigma = 0.005;
  k.vnIn = 0.5, k.ratio = 1.4;
  const EmpiricalTuning tu;
  const Model model = parseScene(shotScene(1.0, 0.5, 1.0, 0.0, "C"), "t.json").model;
  // a ratio of 1.4 (0.2 m/s too fast against a 0.014 sigma) is broken
  k.cushion = Cushion::Top;
  k.p = Vec2(1.0, 1.27 - 0.03275);
  k.in.v = Vec2(0.0, 0.5), k.out.v = Vec2(0.0, -0.7);
  empirical::predictCushionContact(model, k, tu);
  CHECK(k.flag == "ratio");
  // a ratio of 0.62 is not
  k.out.v = Vec2(0.0, -0.31);
  k.vnOut = -0.31, k.ratio = 0.62;
  empirical::predictCushionContact(model, k, tu);
  CHECK(k.flag.empty());
  // and a side without a reading is flagged as such
  k.out.ok = false;
  empirical::predictCushionContact(model, k, tu);
  CHECK(k.flag == "side");
}

TEST_CASE("empirical: a dip hidden with bed_dip is a hotspot at its place with its depth", "[diagnose][empirical]") {
  // six rolling balls crossing the table near (1.60, 0.55), 120 fps, 1 mm noise; the dip 1.5 mm
  // deep, sigma 12 cm, made by the bed_dip law (the hotspot's depth is that of a dip giving its pull)
  std::vector<ShotEmpirics> shots;
  Model model;
  std::uint64_t seed = 41;
  const double v[][4] = {{0.4, 0.50, 0.9, 0.05},   {2.3, 0.70, -0.8, -0.12}, {1.5, 0.15, 0.1, 0.8},
                         {1.8, 1.10, -0.15, -0.9}, {0.6, 1.00, 0.85, -0.4},  {2.4, 0.20, -0.9, 0.3}};
  for (const auto& b : v) {
    const double R = 0.03275;
    char balls[256];
    std::snprintf(balls, sizeof balls,
                  R"({"id": "white", "pos": [%.4f, %.4f], "vel": [%.4f, %.4f], "spin": [%.4f, %.4f, 0]})", b[0], b[1],
                  b[2], b[3], -b[3] / R, b[2] / R);
    const std::string scene = std::string(R"({"table": {"preset": "han2005"}, "balls": [)") + balls +
        R"(], "physics": {"preset": "han2005"}})";
    const Scene sc = parseScene(scene, "test.json");
    Scene truth = sc;
    applyHiddenEffects(truth.model, {parseHiddenEffect("bed_dip:depth=0.0015,x0=1.60,y0=0.55,sigma=0.12")});
    const Simulation sim = simulate(truth.model, truth.struck(), {});
    SynthOptions so;
    so.fps = 120.0, so.noise = 0.001, so.seed = seed++;
    FitCase c;
    c.name = "shot" + std::to_string(seed);
    c.model = sc.model;
    c.before = sc.initial;
    c.measured = synthesize(truth.model, sim, so);
    model = sc.model;
    shots.push_back(measureShot(c));
  }
  const MotionField f = motionField(shots, model);
  REQUIRE(!f.hotspots.empty());
  const Hotspot& h = f.hotspots[0];
  INFO("hotspot at (" << h.x << ", " << h.y << "), depth " << h.depth << " m, width " << h.scale << " m, z " << h.z);
  CHECK(h.dip);
  CHECK(std::hypot(h.x - 1.60, h.y - 0.55) < 0.15);
  CHECK(h.depth == Approx(0.0015).epsilon(0.3));
}

TEST_CASE("empirical: slow rebounds read from the point where both sides meet (600 fps, 1 mm)", "[diagnose][empirical]") {
  // six contacts of the contact table (bench/empirical_contacts.cpp --seed 7, shots 3, 6, 12, 20,
  // 22, 37) leaving the cushion at 0.13-0.21 m/s, each side then held to the located point with a
  // noise sigma of slack along the cushion: every outgoing velocity 2-3 deg or 3.8-4.1 % off (a
  // 1 mm error in where a 0.07 s slide began is 0.014 m/s). Read from the point the incoming roll
  // and the contact line give, at the time the joint cost of both sides puts it
  const struct {
    double x, y, speed, aim;
    const char* cp;
    int shot;
    double t;
  } cases[] = {{0.8506, 1.0659, 3.113, 357.71, "R", 3, 7.7703},  {1.2701, 0.2155, 2.639, 97.51, "C", 6, 4.0267},
               {0.4056, 0.8869, 1.472, 191.81, "RF", 12, 4.8882}, {0.2993, 0.2068, 2.337, 300.63, "D", 20, 4.6495},
               {2.3144, 0.2223, 2.074, 233.10, "LF", 22, 5.2499}, {1.1635, 0.8130, 1.250, 91.47, "RD", 37, 3.6032}};
  int good = 0;
  for (const auto& cs : cases) {
    const Scene sc = parseScene(shotScene(cs.x, cs.y, cs.speed, cs.aim, cs.cp), "test.json");
    EvolveOptions eo;
    eo.strikeBall = sc.strike->ball;
    const Simulation truth = simulate(sc.model, sc.struck(), eo);
    SynthOptions so;
    so.fps = 600.0, so.noise = 0.001, so.seed = 7000 + std::uint64_t(cs.shot);
    FitCase c;
    c.name = "shot";
    c.model = sc.model;
    c.before = sc.initial;
    c.measured = synthesize(sc.model, truth, so);
    const ShotEmpirics e = measureShot(c, {}, &*sc.strike);
    for (const Event& ev : truth.events) {
      if (ev.type != EventType::BallCushion || std::abs(ev.t - cs.t) > 1e-3) continue;
      const Vec2 vin = truth.stateBefore(sc.model, ev.ball, ev.t).v, vout = truth.stateAt(sc.model, ev.ball, ev.t).v;
      for (const MeasuredCushionContact& k : e.cushions) {
        if (k.cushion != ev.cushion || std::abs(k.t - ev.t) > 0.1) continue;
        INFO("shot " << cs.shot << ": out " << k.out.v.transpose() << " (truth " << vout.transpose() << ")");
        const bool ok = k.in.ok && k.out.ok && std::abs(k.t - ev.t) < 0.005 && close(k.in.v, vin) && close(k.out.v, vout);
        CHECK(ok);
        good += ok;
      }
    }
  }
  CHECK(good == 6);
}
