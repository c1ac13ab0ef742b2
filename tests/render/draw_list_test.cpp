// Draw lists, table geometry and cameras without GL: what a picture will show, checked against
// the shot and the table's geometry.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "carom/core/error.h"
#include "carom/core/homography.h"
#include "carom/physics/sample.h"
#include "carom/render/camera.h"
#include "carom/render/contact_sheet.h"
#include "carom/render/shot_drawing.h"
#include "fixtures.h"
#include "render/table_mesh.h"

using namespace carom;
using namespace carom::render;

namespace {
const char* kThreeCushion = R"({
  "table": {"preset": "han2005"},
  "balls": [ {"id": "white", "pos": [0.60, 0.40]}, {"id": "yellow", "pos": [1.90, 0.95]},
             {"id": "red", "pos": [0.95, 0.32]} ],
  "shot": {"ball": "white", "stroke_force": 600, "aim_deg": 327, "cue_point": "LF"}
})";

// distance from p to the polyline
double distanceTo(const std::vector<Vec2>& line, const Vec2& p) {
  double best = 1e9;
  for (size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec2 a = line[k], d = line[k + 1] - a;
    const double s = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + s * d - p).norm());
  }
  return best;
}

// a pinhole camera looking at `target` from `eye`, principal point at the image centre
Mat34 pinhole(const Vec3& eye, const Vec3& target, double f, int w, int h) {
  const Vec3 fwd = (target - eye).normalized();
  const Vec3 right = fwd.cross(Vec3::UnitZ()).normalized();
  const Vec3 down = fwd.cross(right);
  Mat3 R;
  R.row(0) = right;
  R.row(1) = down;
  R.row(2) = fwd;
  Mat3 K;
  K << f, 0, 0.5 * (w - 1), 0, f, 0.5 * (h - 1), 0, 0, 1;
  Mat34 Rt;
  Rt.leftCols<3>() = R;
  Rt.col(3) = -R * eye;
  return K * Rt;
}

Vec2 projectP(const Mat34& P, const Vec3& X) {
  const Vec3 h = P * X.homogeneous();
  return {h.x() / h.z(), h.y() / h.z()};
}
}  // namespace

TEST_CASE("diamonds sit at kL/8 and kW/4 on every rail, for both presets", "[render]") {
  for (const char* preset : {"han2005", "match"}) {
    Scene sc =
        test::scene(std::string(R"({"table":{"preset":")") + preset + R"("},"balls":[{"id":"white","pos":[1,0.6]}]})");
    const DrawList dl = tableDrawList(sc.model);
    REQUIRE(dl.table);
    const TableDraw& t = *dl.table;
    const double L = sc.model.table.length, W = sc.model.table.width;
    CHECK(t.table.length == L);
    CHECK(t.table.width == W);
    const std::vector<Vec3> d = diamondCentres(t);
    REQUIRE(d.size() == 20);
    const double off = t.style.diamondOffset();
    for (int k = 1; k <= 7; ++k) {
      CHECK(d[size_t(k - 1)].x() == Approx(k * L / 8).margin(1e-4));  // bottom
      CHECK(d[size_t(k - 1)].y() == Approx(-off).margin(1e-4));
      CHECK(d[size_t(9 + k)].x() == Approx(k * L / 8).margin(1e-4));  // top
      CHECK(d[size_t(9 + k)].y() == Approx(W + off).margin(1e-4));
    }
    for (int k = 1; k <= 3; ++k) {
      CHECK(d[size_t(6 + k)].y() == Approx(k * W / 4).margin(1e-4));  // right
      CHECK(d[size_t(6 + k)].x() == Approx(L + off).margin(1e-4));
      CHECK(d[size_t(16 + k)].y() == Approx(k * W / 4).margin(1e-4));  // left
      CHECK(d[size_t(16 + k)].x() == Approx(-off).margin(1e-4));
    }
    // the cushion nose stands at R + eps above the cloth, the rails above it
    CHECK(t.noseHeight == Approx(sc.model.ball.R + sc.model.params.eps));
    CHECK(railHeight(t) > t.noseHeight);
  }
}

TEST_CASE("the table mesh covers the bed exactly up to the nose lines", "[render]") {
  Scene sc = test::scene(R"({"table":{"preset":"match"},"balls":[{"id":"white","pos":[1,0.6]}]})");
  const DrawList dl = tableDrawList(sc.model);
  const std::vector<MeshVertex> m = tableMesh(*dl.table);
  REQUIRE(m.size() % 3 == 0);
  // bed triangles (z = 0, facing up) span [0, L] x [0, W]; their area is L W
  double area = 0, xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (size_t k = 0; k < m.size(); k += 3) {
    if (m[k].pos[2] != 0 || m[k + 1].pos[2] != 0 || m[k + 2].pos[2] != 0) continue;
    if (m[k].normal[2] < 0.99f) continue;
    const Vec2 a(m[k].pos[0], m[k].pos[1]), b(m[k + 1].pos[0], m[k + 1].pos[1]), c(m[k + 2].pos[0], m[k + 2].pos[1]);
    const double cr = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    CHECK(cr > 0);  // counter-clockwise seen from above
    area += 0.5 * cr;
    for (const Vec2& p : {a, b, c}) {
      xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
      ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
    }
  }
  CHECK(area == Approx(2.84 * 1.42).epsilon(1e-5));
  CHECK(xmin == Approx(0).margin(1e-6));
  CHECK(xmax == Approx(2.84).epsilon(1e-6));
  CHECK(ymin == Approx(0).margin(1e-6));
  CHECK(ymax == Approx(1.42).epsilon(1e-6));
}

TEST_CASE("paths follow the shot, dashed while sliding and solid while rolling", "[render]") {
  Scene sc = test::scene(kThreeCushion);
  Simulation shot = test::run(sc);
  DrawList dl = tableDrawList(sc.model);
  ShotStyle st;
  addShotPaths(dl, sc.model, shot, shot.restTime, st);
  REQUIRE(!dl.lines.empty());

  // every ball's path passes through its state at many times, and the line there is dashed
  // exactly when the ball slides
  for (size_t i = 0; i < shot.ids.size(); ++i) {
    const Rgba col = pathColour(shot.ids[i], int(i));
    std::vector<const Polyline*> mine;
    for (const Polyline& l : dl.lines)
      if (l.stroke.colour.r == col.r && l.stroke.colour.g == col.g && l.stroke.colour.b == col.b) mine.push_back(&l);
    for (int k = 1; k < 200; ++k) {
      const double t = shot.startTime() + (shot.restTime - shot.startTime()) * k / 200.0;
      const BallState s = shot.stateAt(sc.model, int(i), t);
      if (s.phase != Phase::Sliding && s.phase != Phase::Rolling) continue;
      double dSlide = 1e9, dRoll = 1e9;
      for (const Polyline* l : mine)
        (l->stroke.dash > 0 ? dSlide : dRoll) =
            std::min(l->stroke.dash > 0 ? dSlide : dRoll, distanceTo(l->points, s.p));
      INFO(shot.ids[i] << " at t = " << t << " " << phaseName(s.phase));
      // within 1 mm of the right kind of line
      CHECK(std::min(dSlide, dRoll) < 1e-3);
      if (s.phase == Phase::Sliding) CHECK(dSlide < 1e-3);
      else CHECK(dRoll < 1e-3);
    }
  }
  // a path drawn only up to t1 ends where the ball is at t1
  DrawList part;
  const double t1 = shot.startTime() + 0.4;
  addShotPaths(part, sc.model, shot, t1, st);
  const BallState cue = shot.stateAt(sc.model, sc.cueBall, t1);
  double dEnd = 1e9;
  for (const Polyline& l : part.lines) dEnd = std::min(dEnd, (l.points.back() - cue.p).norm());
  CHECK(dEnd < 1e-9);
}

TEST_CASE("sampled paths split by phase like the exact ones", "[render]") {
  Scene sc = test::scene(kThreeCushion);
  Simulation shot = test::run(sc);
  std::vector<Frame> frames = sampleFrames(sc.model, shot, 100.0);
  DrawList dl;
  addSampledPaths(dl, shot.ids, frames, frames.size() - 1);
  REQUIRE(!dl.lines.empty());
  size_t dashed = 0, solid = 0;
  for (const Polyline& l : dl.lines) (l.stroke.dash > 0 ? dashed : solid) += 1;
  CHECK(dashed > 0);
  CHECK(solid > 0);
  // each sample of a moving ball is a vertex of one of its lines
  for (size_t k = 1; k < frames.size(); k += 7)
    for (size_t i = 0; i < shot.ids.size(); ++i) {
      if ((frames[k].balls[i].p - frames[k - 1].balls[i].p).norm() < 1e-9) continue;
      double best = 1e9;
      for (const Polyline& l : dl.lines)
        for (const Vec2& p : l.points) best = std::min(best, (p - frames[k].balls[i].p).norm());
      CHECK(best < 1e-12);
    }
}

TEST_CASE("event markers: one per impact up to the frame time, labels with diamonds", "[render]") {
  Scene sc = test::scene(kThreeCushion);
  Simulation shot = test::run(sc);
  size_t impacts = 0, cueCushions = 0;
  for (const Event& e : shot.events) {
    if (e.type == EventType::BallCushion || e.type == EventType::BallBall) ++impacts;
    if (e.type == EventType::BallCushion && e.ball == sc.cueBall) ++cueCushions;
  }
  REQUIRE(cueCushions >= 3);
  DrawList dl;
  ShotStyle st;
  addEventMarkers(dl, sc.model, shot, shot.restTime, sc.cueBall, st);
  CHECK(dl.markers.size() == impacts);
  size_t rings = 0;
  for (const Marker& m : dl.markers) rings += m.shape == MarkerShape::Ring;
  size_t cushions = 0;
  for (const Event& e : shot.events) cushions += e.type == EventType::BallCushion;
  CHECK(rings == cushions);
  // the cue ball's cushion contacts carry their diamond reading
  std::set<std::string> texts;
  for (const Label& l : dl.labels) texts.insert(l.text);
  for (const Event& e : shot.events)
    if (e.type == EventType::BallCushion && e.ball == sc.cueBall) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.1f", e.diamond);
      CHECK(texts.count(buf) == 1);
    }
  // markers sit on the ball centres at the impacts
  for (const Event& e : shot.events)
    if (e.type == EventType::BallCushion) {
      bool found = false;
      for (const Marker& m : dl.markers) found |= (m.p - e.p).norm() < 1e-12;
      CHECK(found);
    }
  // before the first impact no marker is drawn; halfway, only the earlier ones
  double tFirst = 1e9, tMid = shot.startTime() + 0.5 * (shot.restTime - shot.startTime());
  size_t before = 0;
  for (const Event& e : shot.events)
    if (e.type == EventType::BallCushion || e.type == EventType::BallBall) {
      tFirst = std::min(tFirst, e.t);
      before += e.t <= tMid;
    }
  DrawList none, half;
  addEventMarkers(none, sc.model, shot, 0.5 * (shot.startTime() + tFirst), sc.cueBall, st);
  addEventMarkers(half, sc.model, shot, tMid, sc.cueBall, st);
  CHECK(none.markers.empty());
  CHECK(half.markers.size() == before);
}

TEST_CASE("frame and diagram draw lists hold the balls where the shot has them", "[render]") {
  Scene sc = test::scene(kThreeCushion);
  Simulation shot = test::run(sc);
  std::vector<Frame> frames = sampleFrames(sc.model, shot, 30.0);
  const Frame& f = frames[frames.size() / 2];
  DrawList dl = frameDrawList(sc.model, shot, f, sc.cueBall);
  REQUIRE(dl.balls.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK((dl.balls[i].p - f.balls[i].p).norm() == 0);
    CHECK(dl.balls[i].R == sc.model.ball.R);
    CHECK(dl.balls[i].q.coeffs() == f.balls[i].q.coeffs());
  }
  // a time stamp relative to the strike
  bool stamp = false;
  for (const Label& l : dl.labels) stamp |= l.text.rfind("t = ", 0) == 0;
  CHECK(stamp);

  DrawList d = diagramDrawList(sc.model, shot, sc.cueBall);
  REQUIRE(d.balls.size() == 6);  // faded start positions beneath, then the rest positions solid
  for (size_t i = 0; i < 3; ++i) {
    CHECK(d.balls[i].colour.a == Approx(kGhostAlpha));
    CHECK(d.balls[i].outline);
    CHECK((d.balls[i].p - sc.initial.balls[i].p).norm() < 1e-12);
    CHECK(d.balls[3 + i].colour.a == 1);
    CHECK_FALSE(d.balls[3 + i].outline);
    CHECK((d.balls[3 + i].p - shot.final.balls[i].p).norm() < 1e-12);
  }
}

TEST_CASE("path colours stay apart for colour-blind readers", "[render]") {
  // simulate protanopia and deuteranopia (Viénot, Brettel and Mollon 1999, linear RGB) and
  // require a visible difference between every pair of path colours, and against the cloth
  auto lin = [](float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); };
  auto simulate = [&](const Rgba& c, bool protan) {
    const double r = lin(c.r), g = lin(c.g), b = lin(c.b);
    Eigen::Vector3d out;
    if (protan) out << 0.11238 * r + 0.88762 * g, 0.11238 * r + 0.88762 * g, 0.00401 * r - 0.00401 * g + b;
    else out << 0.29275 * r + 0.70725 * g, 0.29275 * r + 0.70725 * g, -0.02234 * r + 0.02234 * g + b;
    return out;
  };
  std::vector<Rgba> cols = {pathColour("white", 0), pathColour("yellow", 1), pathColour("red", 2), TableStyle{}.cloth};
  for (bool protan : {true, false})
    for (size_t a = 0; a < cols.size(); ++a)
      for (size_t b = a + 1; b < cols.size(); ++b) {
        INFO((protan ? "protan " : "deutan ") << a << " vs " << b);
        CHECK((simulate(cols[a], protan) - simulate(cols[b], protan)).norm() > 0.15);
      }
}

TEST_CASE("top-down camera: table corners on the expected pixels, y up", "[render]") {
  Table t;
  t.length = 2.84, t.width = 1.42;
  const double border = 0.16;
  const Camera c = topDownCamera(t, border, 1280, 640);
  const double s = std::min(1280 / (2.84 + 0.32), 640 / (1.42 + 0.32));
  // the table centre is the image centre (pixel centres from 0 to size - 1)
  const Vec2 mid = c.project(Vec3(1.42, 0.71, 0.03));
  CHECK(mid.x() == Approx(639.5));
  CHECK(mid.y() == Approx(319.5));
  const Vec2 ll = c.project(Vec3(0, 0, 0)), ur = c.project(Vec3(2.84, 1.42, 0));
  CHECK(ur.x() - ll.x() == Approx(2.84 * s));
  CHECK(ll.y() - ur.y() == Approx(1.42 * s));  // v grows downwards
  // camera.json carries the same map at ball-centre height
  std::stringstream ss;
  writeCameraJson(ss, c, 0.03075);
  const nlohmann::json j = nlohmann::json::parse(ss.str());
  CHECK(j["image_size"][0] == 1280);
  CHECK(j["image_size"][1] == 640);
  Mat3 H;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) H(r, k) = j["table_to_pixel"][size_t(r)][size_t(k)].get<double>();
  const Vec3 p = H * Vec3(2.0, 0.3, 1.0);
  const Vec2 q = c.project(Vec3(2.0, 0.3, 0.03075));
  CHECK(p.x() / p.z() == Approx(q.x()).margin(1e-6));
  CHECK(p.y() / p.z() == Approx(q.y()).margin(1e-6));
}

TEST_CASE("a camera from four corners recovers the pinhole camera that saw them", "[render]") {
  Table t;
  t.length = 2.84, t.width = 1.42;
  const int w = 1280, h = 720;
  const double zc = 0.03075;  // corners taken at ball-centre height
  const Mat34 P = pinhole(Vec3(1.1, -1.9, 2.3), Vec3(1.5, 0.7, 0), 1100.0, w, h);
  std::array<Vec2, 4> px;
  const Vec2 tc[4] = {Vec2(0, 0), Vec2(2.84, 0), Vec2(2.84, 1.42), Vec2(0, 1.42)};
  for (size_t k = 0; k < 4; ++k) px[k] = projectP(P, lift(tc[k], zc));
  const Camera c = cameraFromCorners(t, zc, w, h, px);
  CHECK(c.perspective);
  // the corners land exactly on their pixels
  for (size_t k = 0; k < 4; ++k) {
    CHECK((c.project(lift(tc[k], zc)) - px[k]).norm() < 1e-6);
  }
  // points off the corner plane (the cloth, a ball top, the rail) land where the true camera
  // puts them
  for (const Vec3& X : {Vec3(0.7, 0.3, 0.0), Vec3(2.2, 1.1, 0.0615), Vec3(1.4, -0.1, 0.04), Vec3(2.9, 1.5, 0.1)}) {
    INFO(X.transpose());
    CHECK((c.project(X) - projectP(P, X)).norm() < 0.05);
  }
  // the plane map at the corner height is the homography of the corners
  const Mat3 H = homography4({tc[0], tc[1], tc[2], tc[3]}, px);
  CHECK((c.planeToPixel(zc) - H / H(2, 2)).norm() < 1e-6 * H.norm());

  // an overhead camera (no perspective in the corners) is taken as affine
  std::array<Vec2, 4> flat = {Vec2(100, 600), Vec2(1180, 600), Vec2(1180, 60), Vec2(100, 60)};
  const Camera a = cameraFromCorners(t, zc, w, h, flat);
  CHECK_FALSE(a.perspective);
  CHECK((a.project(Vec3(1.42, 0.71, zc)) - Vec2(640, 330)).norm() < 1e-9);

  // corners out of order are refused
  std::array<Vec2, 4> crossed = {flat[0], flat[2], flat[1], flat[3]};
  CHECK_THROWS_AS(cameraFromCorners(t, zc, w, h, crossed), InputError);
}

TEST_CASE("camera files: corners by name or in order, and errors naming the key", "[render]") {
  Table t;
  t.length = 2.84, t.width = 1.42;
  const Camera a = parseCamera(R"({"image_size":[800,450],
      "corners_px":[[60,400],[740,400],[700,80],[100,80]]})",
                               "cam.json", t, 0.03075);
  const Camera b = parseCamera(R"({"image_size":[800,450],
      "corners_px":{"bottom_left":[60,400],"bottom_right":[740,400],"top_right":[700,80],
                    "top_left":[100,80]}})",
                               "cam.json", t, 0.03075);
  CHECK(a.width == 800);
  CHECK(a.height == 450);
  CHECK((a.P - b.P).norm() < 1e-12);
  CHECK((a.project(Vec3(2.84, 1.42, 0.03075)) - Vec2(700, 80)).norm() < 1e-6);
  auto err = [&](const std::string& text) {
    try {
      parseCamera(text, "cam.json", t, 0.03);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(err(R"({"corners_px":[[60,400],[740,400],[700,80],[100,80]]})"), Catch::Contains("image_size"));
  CHECK_THAT(err(R"({"image_size":[800,450],"corners_px":[[60,400],[740,400]]})"), Catch::Contains("corners_px"));
  CHECK_THAT(err(R"({"image_size":[800,450]})"), Catch::Contains("corners_px"));
}

TEST_CASE("contact sheet tiles: evenly from strike to rest, or one per impact, each captioned", "[render]") {
  Scene sc = test::scene(kThreeCushion);
  Simulation shot = test::run(sc);
  const std::vector<SheetTile> even = sheetTiles(shot, 12, false);
  REQUIRE(even.size() == 12);
  CHECK(even.front().t == Approx(shot.startTime()));
  CHECK(even.back().t == Approx(shot.restTime));
  for (size_t k = 2; k < even.size(); ++k) CHECK(even[k].t - even[k - 1].t == Approx(even[1].t - even[0].t));
  for (const SheetTile& tl : even) CHECK(tl.label.rfind("t = ", 0) == 0);

  // the instants of the strike and the impacts, and of the phase changes
  std::set<double> impacts, phases;
  for (const Event& e : shot.events) {
    if (e.type == EventType::BallBall || e.type == EventType::BallCushion || e.type == EventType::Strike)
      impacts.insert(e.t);
    if (e.type == EventType::SlideToRoll || e.type == EventType::Stop) phases.insert(e.t);
  }
  REQUIRE(impacts.size() < 40);
  REQUIRE(!phases.empty());
  const std::vector<SheetTile> ev = sheetTiles(shot, 40, true);
  // one tile per instant, none at a phase change or at rest
  REQUIRE(ev.size() == impacts.size());
  for (const SheetTile& tl : ev) {
    INFO(tl.label);
    CHECK(impacts.count(tl.t) == 1);
    REQUIRE(!tl.kinds.empty());
    for (EventType k : tl.kinds)
      CHECK((k == EventType::BallBall || k == EventType::BallCushion || k == EventType::Strike));
  }
  // captions say the time since the strike and what happens
  CHECK(ev.front().label == "t = 0.00 s  strike (white)");
  for (const Event& e : shot.events) {
    if (e.type != EventType::BallCushion || e.ball != sc.cueBall) continue;
    char want[64];
    std::snprintf(want, sizeof want, "t = %.2f s  white - %s cushion", e.t - shot.startTime(), cushionName(e.cushion));
    bool found = false;
    for (const SheetTile& tl : ev) found |= tl.label.rfind(want, 0) == 0;
    CHECK(found);
    break;
  }
  bool hit = false;
  for (const SheetTile& tl : ev) hit |= tl.label.find("white hits ") != std::string::npos;
  CHECK(hit);
  // fewer tiles than events: the strike, the last impact and an even choice between
  const std::vector<SheetTile> few = sheetTiles(shot, 4, true);
  REQUIRE(few.size() == 4);
  CHECK(few.front().t == Approx(shot.startTime()));
  CHECK(few.back().t == Approx(*impacts.rbegin()));
  CHECK(std::is_sorted(few.begin(), few.end(), [](const SheetTile& a, const SheetTile& b) { return a.t < b.t; }));
  // phase changes only when asked
  const std::vector<SheetTile> all = sheetTiles(shot, 400, true, true);
  size_t slideToRoll = 0;
  for (const SheetTile& tl : all)
    for (EventType k : tl.kinds) slideToRoll += k == EventType::SlideToRoll;
  CHECK(slideToRoll > 0);
  CHECK(all.size() > ev.size());
  // with too few tiles for all of them, every impact keeps its tile before any phase change
  const std::vector<SheetTile> some = sheetTiles(shot, int(ev.size()) + 1, true, true);
  REQUIRE(some.size() == ev.size() + 1);
  size_t kept = 0;
  for (const SheetTile& tl : some) kept += impacts.count(tl.t);
  CHECK(kept == ev.size());
}

TEST_CASE("measured tracks: a dot per sample up to the time, a ring at the latest", "[render]") {
  Measurement m;
  Track w;
  w.ball = "white";
  for (int k = 0; k < 10; ++k) w.samples.push_back({0.1 * k, Vec2(0.5 + 0.02 * k, 0.4)});
  Track other;
  other.ball = "blue";  // not a scene ball: skipped
  other.samples.push_back({0.0, Vec2(1.0, 0.5)});
  m.tracks = {w, other};
  DrawList dl;
  addMeasuredTracks(dl, m, {"white", "yellow", "red"}, 0.45, 0.03275);
  // samples at 0.0 .. 0.4 (5 dots) and one ring at the one at 0.4
  REQUIRE(dl.markers.size() == 6);
  CHECK(dl.markers.back().shape == MarkerShape::Ring);
  CHECK(dl.markers.back().p.x() == Approx(0.58));
  for (size_t k = 0; k < 5; ++k) CHECK(dl.markers[k].p.x() == Approx(0.5 + 0.02 * double(k)));
  // a legend in pixels says what the dots, the ring and the lines are
  auto has = [&](const std::string& t) {
    for (const Label& l : dl.labels)
      if (l.text.find(t) != std::string::npos && l.space == Space::Pixel) return true;
    return false;
  };
  CHECK(has("measured (tracked samples)"));
  CHECK(has("latest measured position"));
  CHECK(has("simulated"));
  // a dense track (1 mm apart) keeps one dot every kTrailSpacing, so the path shows between them
  Measurement dense;
  Track d;
  d.ball = "white";
  for (int k = 0; k <= 1000; ++k) d.samples.push_back({0.001 * k, Vec2(0.5 + 0.001 * k, 0.4)});
  dense.tracks = {d};
  DrawList dd;
  addMeasuredTracks(dd, dense, {"white"}, 1.0, 0.03275);
  CHECK(dd.markers.size() <= size_t(1.0 / kTrailSpacing) + 3);
  CHECK(dd.markers.size() >= size_t(1.0 / kTrailSpacing) / 2);
  // before the first sample nothing is drawn
  DrawList none;
  addMeasuredTracks(none, m, {"white"}, -1.0, 0.03275);
  CHECK(none.markers.empty());
}

TEST_CASE("makeMarker sets every field it is given and leaves the rest at the defaults", "[render]") {
  const Rgba fill = Rgba::hex(0xff2bd6), edge = Rgba::hex(0x0b1a2a, 0.85f);
  const Marker a = makeMarker(MarkerShape::Cross, Vec2(1.2, 0.4), 18.0f, fill, Space::Pixel, edge, 1.5f);
  CHECK(a.shape == MarkerShape::Cross);
  CHECK(a.p == Vec2(1.2, 0.4));
  CHECK(a.size == 18.0f);
  CHECK(a.fill.r == fill.r);
  CHECK(a.fill.a == fill.a);
  CHECK(a.outline.b == edge.b);
  CHECK(a.outline.a == edge.a);
  CHECK(a.outlineWidth == 1.5f);
  CHECK(a.space == Space::Pixel);
  CHECK(a.z == 0.0);
  // no outline unless asked, on the table plane
  const Marker b = makeMarker(MarkerShape::Ring, Vec2(0.5, 0.5), 8.0f, fill);
  const Marker d;
  CHECK(b.outline.a == d.outline.a);
  CHECK(b.outlineWidth == d.outlineWidth);
  CHECK(b.space == Space::Table);
}
