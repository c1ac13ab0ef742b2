// Events read from measured tracks: synthetic tracks made of straight pieces whose contacts are
// known in closed form (no friction, no noise), sampled like a tracker at 100 Hz off the
// contact times.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

#include "carom/diagnose/detect_events.h"
#include "fixtures.h"

using namespace carom;

namespace {
const char* kTable = R"({
  "table": {"preset": "han2005"},
  "balls": [{"id": "white", "pos": [0.5, 0.7]}, {"id": "yellow", "pos": [1.0, 0.7]}]
})";

Track sampled(const std::string& ball, const std::function<Vec2(double)>& p, double t1, double fps = 100.0) {
  Track tr;
  tr.ball = ball;
  for (int k = 0; k / fps <= t1 + 1e-12; ++k) tr.samples.push_back({k / fps, p(k / fps)});
  return tr;
}
}  // namespace

TEST_CASE("detect events: a cushion contact at its time, place and diamond", "[diagnose][detect_events]") {
  const Scene sc = test::scene(kTable);
  const double R = sc.model.ball.R, L = sc.model.table.length, W = sc.model.table.width;
  // in at (1, 0.2) m/s from (2.0, 0.4) towards the right cushion, out at (-0.6, 0.2) m/s
  const Vec2 p0(2.0, 0.4), vin(1.0, 0.2), vout(-0.6, 0.2);
  const double tc = (L - R - p0.x()) / vin.x();  // centre reaches the contact line x = L - R
  const Vec2 pc = p0 + vin * tc;
  Measurement m;
  m.tracks.push_back(sampled(
      "white", [&](double t) { return t < tc ? Vec2(p0 + vin * t) : Vec2(pc + vout * (t - tc)); }, 1.0));
  REQUIRE(std::fmod(tc, 0.01) > 1e-3);  // the contact falls between samples

  auto events = detectEvents(m, sc.model, {"white", "yellow"}, 0.0);
  REQUIRE(events.size() == 1);
  const Event& e = events[0];
  CHECK(e.type == EventType::BallCushion);
  CHECK(e.cushion == Cushion::Right);
  CHECK(e.ball == 0);
  CHECK(e.t == Approx(tc).margin(1e-9));
  CHECK(e.p.x() == Approx(L - R).margin(1e-9));
  CHECK(e.p.y() == Approx(pc.y()).margin(1e-9));
  CHECK(e.diamond == Approx(pc.y() / (W / 4.0)).margin(1e-8));
  CHECK(e.speed == Approx(vin.x()).margin(1e-9));
}

TEST_CASE("detect events: both cushions of a corner and the bottom cushion", "[diagnose][detect_events]") {
  const Scene sc = test::scene(kTable);
  const double R = sc.model.ball.R;
  // towards the bottom cushion at (0.5, -1) m/s, back up at (0.5, 0.7) m/s
  const Vec2 p0(1.0, 0.6), vin(0.5, -1.0), vout(0.5, 0.7);
  const double tc = (p0.y() - R) / -vin.y();
  const Vec2 pc = p0 + vin * tc;
  Measurement m;
  m.tracks.push_back(sampled(
      "yellow", [&](double t) { return t < tc ? Vec2(p0 + vin * t) : Vec2(pc + vout * (t - tc)); }, 1.2));
  auto events = detectEvents(m, sc.model, {"white", "yellow"}, 0.0);
  REQUIRE(events.size() == 1);
  CHECK(events[0].cushion == Cushion::Bottom);
  CHECK(events[0].ball == 1);
  CHECK(events[0].t == Approx(tc).margin(1e-9));
  CHECK(events[0].p.x() == Approx(pc.x()).margin(1e-9));
  CHECK(events[0].p.y() == Approx(R).margin(1e-9));
  CHECK(events[0].diamond == Approx(pc.x() / (sc.model.table.length / 8.0)).margin(1e-8));
}

TEST_CASE("detect events: a head-on ball-ball contact, striker first", "[diagnose][detect_events]") {
  const Scene sc = test::scene(kTable);
  const double R = sc.model.ball.R;
  // white at 1 m/s along +x into yellow at rest 0.5 m ahead; equal masses, head-on, e = 1: white
  // stops at contact, yellow leaves at 1 m/s
  const Vec2 pa0(0.5, 0.7), pb0(1.0, 0.7), v(1.0, 0.0);
  const double tc = (pb0.x() - 2.0 * R - pa0.x()) / v.x();
  Measurement m;
  m.tracks.push_back(sampled(
      "white", [&](double t) { return Vec2(pa0 + v * std::min(t, tc)); }, 1.0));
  m.tracks.push_back(sampled(
      "yellow", [&](double t) { return Vec2(pb0 + v * std::max(t - tc, 0.0)); }, 1.0));
  REQUIRE(std::fmod(tc, 0.01) > 1e-3);

  auto events = detectEvents(m, sc.model, {"white", "yellow"}, 0.0);
  REQUIRE(events.size() == 1);
  const Event& e = events[0];
  CHECK(e.type == EventType::BallBall);
  CHECK(e.ball == 0);   // white strikes
  CHECK(e.other == 1);  // yellow is struck
  CHECK(e.t == Approx(tc).margin(1e-9));
  CHECK(e.p.x() == Approx(pb0.x() - 2.0 * R).margin(1e-9));
  CHECK(e.p.y() == Approx(0.7).margin(1e-12));
  CHECK(e.speed == Approx(1.0).margin(1e-9));
}

TEST_CASE("detect events: a straight roll past everything gives none", "[diagnose][detect_events]") {
  const Scene sc = test::scene(kTable);
  Measurement m;
  m.tracks.push_back(sampled(
      "white", [](double t) { return Vec2(0.5 + 1.2 * t, 0.7); }, 1.0));
  CHECK(detectEvents(m, sc.model, {"white", "yellow"}, 0.0).empty());
}

TEST_CASE("detect events: trackVelocity is the slope of a straight track", "[diagnose][detect_events]") {
  const Track tr = sampled(
      "white", [](double t) { return Vec2(0.3 + 0.8 * t, 0.2 - 0.4 * t); }, 1.0);
  Vec2 v, p;
  REQUIRE(trackVelocity(tr, 0.2, 0.6, v, &p));
  CHECK(v.x() == Approx(0.8).margin(1e-12));
  CHECK(v.y() == Approx(-0.4).margin(1e-12));
  CHECK(p.x() == Approx(0.3 + 0.8 * 0.2).margin(1e-12));
  CHECK(p.y() == Approx(0.2 - 0.4 * 0.2).margin(1e-12));
  CHECK_FALSE(trackVelocity(tr, 0.201, 0.205, v));  // no two samples in the window
}
