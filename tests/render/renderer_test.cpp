// The renderer's pixels against geometry: ball centroids where the camera projects the
// centres, diamonds where docs/conventions.md §1 puts them, the cloth colour on the bed, markings that turn
// with the ball, and identical output run to run. Small images keep the whole set fast.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "carom/physics/sample.h"
#include "carom/render/camera.h"
#include "carom/render/png.h"
#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"
#include "fixtures.h"
#include "render/table_mesh.h"

using namespace carom;
using namespace carom::render;

namespace {
Renderer& renderer() {
  static Renderer r;
  return r;
}

Scene matchScene() { return test::scene(R"({"table":{"preset":"match"},"balls":[{"id":"white","pos":[1,0.6]}]})"); }

struct Blob {
  double n = 0;
  Vec2 c = Vec2::Zero();
};

// centroid of the pixels for which `in` holds, inside the box [i0, i1) x [j0, j1)
template <class F>
Blob centroid(const Image& img, F in, int i0 = 0, int j0 = 0, int i1 = 1 << 30, int j1 = 1 << 30) {
  Blob b;
  for (int j = std::max(0, j0); j < std::min(img.height, j1); ++j)
    for (int i = std::max(0, i0); i < std::min(img.width, i1); ++i)
      if (in(img.at(i, j))) {
        b.n += 1;
        b.c += Vec2(i, j);
      }
  if (b.n > 0) b.c /= b.n;
  return b;
}

// a lone ball on a plain green ground, no shadow, no markings
DrawList loneBall(const Vec2& p, double R) {
  DrawList dl;
  dl.clear = Rgba{0, 1, 0, 1};
  BallDraw b;
  b.p = p;
  b.R = R;
  b.colour = Rgba::hex(0xf2c919);
  b.markColour = Rgba{0, 0, 0, 0};
  b.shadow = false;
  dl.add(b);
  return dl;
}

bool notGreen(const uint8_t* px) { return !(px[0] == 0 && px[1] == 255 && px[2] == 0); }

Vec2 applyH(const Mat3& H, const Vec2& p) {
  const Vec3 h = H * Vec3(p.x(), p.y(), 1.0);
  return {h.x() / h.z(), h.y() / h.z()};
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
}  // namespace

TEST_CASE("a ball's pixel centroid is the projection of its centre, top-down", "[render][gl]") {
  const Scene sc = matchScene();
  const double R = sc.model.ball.R;
  const Camera cam = topDownCamera(sc.model.table, 0.16, 480, 240);
  const double s = cam.P(0, 0);  // px per m
  for (const Vec2& p : {Vec2(1.234, 0.567), Vec2(0.05, 1.38), Vec2(2.7, 0.3333)}) {
    const Image img = renderer().render(loneBall(p, R), cam);
    const Blob b = centroid(img, notGreen);
    const Vec2 want = applyH(cam.planeToPixel(R), p);
    INFO("ball at " << p.transpose() << ": centroid " << b.c.transpose() << ", projected " << want.transpose());
    CHECK((b.c - want).norm() < 1.0);
    // and the disc has the ball's size (edge pixels count in full: allow a one-pixel ring)
    const double r = s * R;
    CHECK(b.n > M_PI * (r - 1) * (r - 1));
    CHECK(b.n < M_PI * (r + 1) * (r + 1));
  }
}

TEST_CASE("a ball's pixel centroid is the projection of its centre, corner-matched camera", "[render][gl]") {
  const Scene sc = matchScene();
  const double R = sc.model.ball.R, L = sc.model.table.length, W = sc.model.table.width;
  const int w = 480, h = 270;
  // a broadcast-like view; the corners it sees at ball-centre height define the camera
  const Mat34 P = pinhole(Vec3(0.3, -1.6, 1.9), Vec3(1.6, 0.8, 0), 360.0, w, h);
  auto proj = [&](const Vec3& X) {
    const Vec3 q = P * X.homogeneous();
    return Vec2(q.x() / q.z(), q.y() / q.z());
  };
  std::array<Vec2, 4> px = {proj(Vec3(0, 0, R)), proj(Vec3(L, 0, R)), proj(Vec3(L, W, R)), proj(Vec3(0, W, R))};
  const Camera cam = cameraFromCorners(sc.model.table, R, w, h, px);
  REQUIRE(cam.perspective);
  for (const Vec2& p : {Vec2(0.4, 0.3), Vec2(1.42, 0.71), Vec2(2.6, 1.25)}) {
    const Image img = renderer().render(loneBall(p, R), cam);
    const Blob b = centroid(img, notGreen);
    const Vec2 want = applyH(cam.planeToPixel(R), p);
    INFO("ball at " << p.transpose() << ": centroid " << b.c.transpose() << ", camera.json map " << want.transpose()
                    << ", true camera " << proj(lift(p, R)).transpose());
    REQUIRE(b.n > 20);
    CHECK((b.c - want).norm() < 1.0);
    CHECK((b.c - proj(lift(p, R))).norm() < 1.0);
  }
}

TEST_CASE("drawn onto a video frame: the frame shows through, the ball lands on its pixel", "[render][gl]") {
  const Scene sc = matchScene();
  const double R = sc.model.ball.R, L = sc.model.table.length, W = sc.model.table.width;
  const int w = 320, h = 180;
  const Mat34 P = pinhole(Vec3(1.0, -1.2, 2.4), Vec3(1.4, 0.7, 0), 200.0, w, h);
  auto proj = [&](const Vec3& X) {
    const Vec3 q = P * X.homogeneous();
    return Vec2(q.x() / q.z(), q.y() / q.z());
  };
  const Camera cam = cameraFromCorners(
      sc.model.table, R, w, h, {proj(Vec3(0, 0, R)), proj(Vec3(L, 0, R)), proj(Vec3(L, W, R)), proj(Vec3(0, W, R))});
  // a stand-in video frame: a flat grey with a darker left half
  auto frame = std::make_shared<Image>(w, h, uint8_t(90));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w / 2; ++i) frame->at(i, j)[0] = frame->at(i, j)[1] = frame->at(i, j)[2] = 40;
  DrawList dl = tableDrawList(sc.model);
  dl.table->visible = false;
  dl.table->noseOnly = true;
  dl.background = frame;
  BallDraw b;
  b.p = Vec2(1.9, 0.5);
  b.R = R;
  b.colour = Rgba::hex(0xf2c919);
  b.markColour = Rgba{0, 0, 0, 0};
  b.shadow = false;
  dl.add(b);
  const Image img = renderer().render(dl, cam);
  // the corners of the image are the frame's own pixels
  CHECK(img.at(0, 0)[0] == 40);
  CHECK(img.at(w - 1, h - 1)[0] == 90);
  // the ball is where camera.json's map puts it
  const Blob ball = centroid(img, [](const uint8_t* q) { return q[0] > q[2] + 60; });
  REQUIRE(ball.n > 10);
  CHECK((ball.c - applyH(cam.planeToPixel(R), b.p)).norm() < 1.0);
  // and the nose line is drawn through the corners
  const Vec2 corner = cam.project(Vec3(L, 0, sc.model.ball.R + sc.model.params.eps));
  const uint8_t* q = img.at(int(std::lround(corner.x())), int(std::lround(corner.y())));
  CHECK(q[2] > 150);
}

TEST_CASE("the diamonds are found where they belong", "[render][gl]") {
  for (const char* preset : {"match", "han2005"}) {
    const Scene sc =
        test::scene(std::string(R"({"table":{"preset":")") + preset + R"("},"balls":[{"id":"white","pos":[1,0.6]}]})");
    const DrawList dl = tableDrawList(sc.model);
    const Camera cam = topDownCamera(sc.model.table, dl.table->style.border(), 960, 480);
    const Image img = renderer().render(dl, cam);
    // bright, neutral pixels on the wooden rails (beyond the cushions) are diamond inlay
    const TableStyle& ts = dl.table->style;
    const double L = sc.model.table.length, W = sc.model.table.width;
    const Mat3 toTable = cam.planeToPixel(railHeight(*dl.table)).inverse();
    auto onRail = [&](int i, int j) {
      const Vec2 p = applyH(toTable, Vec2(i, j));
      const double out = std::max({-p.x(), p.x() - L, -p.y(), p.y() - W});
      return out > ts.cushionWidth + 0.004 && out < ts.border();
    };
    auto inlay = [](const uint8_t* q) {
      return q[0] > 170 && q[1] > 170 && q[2] > 150 && std::abs(int(q[0]) - int(q[2])) < 50;
    };
    const std::vector<Vec3> want = diamondCentres(*dl.table);
    const double s = cam.P(0, 0), halfBox = 0.5 * s * (L / 8);
    auto blob = [&](const Vec2& c, double half) {
      Blob b;
      for (int j = int(c.y() - half); j <= int(c.y() + half); ++j)
        for (int i = int(c.x() - half); i <= int(c.x() + half); ++i)
          if (i >= 0 && j >= 0 && i < img.width && j < img.height && onRail(i, j) && inlay(img.at(i, j))) {
            b.n += 1;
            b.c += Vec2(i, j);
          }
      if (b.n > 0) b.c /= b.n;
      return b;
    };
    int found = 0;
    double inlayNear = 0;
    for (const Vec3& d : want) {
      const Vec2 c = cam.project(d);
      // search the whole stretch of rail between the neighbouring diamonds
      const Blob b = blob(c, halfBox);
      INFO(preset << " diamond at " << d.transpose() << ": found " << b.n << " px at " << b.c.transpose()
                  << ", expected " << c.transpose());
      CHECK(b.n >= 4);
      CHECK((b.c - c).norm() < 0.5);
      found += b.n >= 4;
      inlayNear += blob(c, 0.6 * s * ts.diamondSize).n;
    }
    CHECK(found == 20);
    // and nowhere else: every inlay pixel of the rails belongs to one of them
    double inlayAll = 0;
    for (int j = 0; j < img.height; ++j)
      for (int i = 0; i < img.width; ++i) inlayAll += onRail(i, j) && inlay(img.at(i, j));
    CHECK(inlayNear == inlayAll);
  }
}

TEST_CASE("the cloth colour fills the bed", "[render][gl]") {
  const Scene sc = matchScene();
  const DrawList dl = tableDrawList(sc.model);
  const Camera cam = topDownCamera(sc.model.table, dl.table->style.border(), 640, 320);
  const Image img = renderer().render(dl, cam);
  const Rgba cloth = dl.table->style.cloth;
  const int want[3] = {int(std::lround(cloth.r * 255)), int(std::lround(cloth.g * 255)),
                       int(std::lround(cloth.b * 255))};
  const double L = sc.model.table.length, W = sc.model.table.width;
  // every pixel whose centre lies on the bed more than 4 cm from the noses (the nose shading
  // and the nose line are nearer) has the cloth colour
  const Mat3 H = cam.planeToPixel(0).inverse();
  long bed = 0, exact = 0, bluish = 0, inside = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const Vec2 p = applyH(H, Vec2(i, j));
      const uint8_t* q = img.at(i, j);
      if (p.x() > 0.002 && p.x() < L - 0.002 && p.y() > 0.002 && p.y() < W - 0.002) {
        ++inside;
        bluish += q[2] > q[0] + 40;
      }
      if (p.x() < 0.04 || p.x() > L - 0.04 || p.y() < 0.04 || p.y() > W - 0.04) continue;
      ++bed;
      exact += std::abs(q[0] - want[0]) <= 1 && std::abs(q[1] - want[1]) <= 1 && std::abs(q[2] - want[2]) <= 1;
    }
  CHECK(bed > 100000);
  CHECK(exact == bed);
  CHECK(bluish == inside);  // the strip near the noses is shaded cloth, not a gap
  // the cushions and rails are not cloth-coloured beds: just outside the nose the colour changes
  const Vec2 rail = cam.project(Vec3(1.0, -dl.table->style.diamondOffset() - 0.02, 0.05));
  const uint8_t* q = img.at(int(std::lround(rail.x())), int(std::lround(rail.y())));
  CHECK(q[0] > q[2]);  // wood
}

TEST_CASE("ball markings turn with the ball", "[render][gl]") {
  const Scene sc = matchScene();
  const double R = sc.model.ball.R;
  // a close top-down view: 2000 px per m, the ball in the middle of a 200 x 200 image
  const Vec2 p(1.42, 0.71);
  const double s = 2000.0;
  Camera cam;
  cam.width = cam.height = 200;
  cam.P << s, 0, 0, 99.5 - s * p.x(), 0, -s, 0, 99.5 + s * p.y(), 0, 0, 0, 1;
  const Vec2 c(99.5, 99.5);
  auto render = [&](const Quat& q, const char* id) {
    DrawList dl;
    dl.clear = Rgba{0, 0, 0, 1};
    BallDraw b;
    b.p = p;
    b.R = R;
    b.q = q;
    const bool none = std::string(id) == "none";
    b.colour = ballColour(none ? "white" : id);
    b.markColour = none ? Rgba{0, 0, 0, 0} : ballMarkColour(id);
    b.shadow = false;
    dl.add(b);
    return renderer().render(dl, cam);
  };
  // centroid of the marking pixels (where the ball differs from an unmarked one, so shading
  // and highlight do not matter) within 0.66 R of the centre: the markings near the outline
  // are left out
  const Image plain = render(Quat::Identity(), "none");
  auto marks = [&](const Quat& q) {
    const Image img = render(q, "white");
    const double rr = 0.66 * s * R;
    Blob out;
    for (int j = int(c.y() - rr); j <= int(c.y() + rr) + 1; ++j)
      for (int i = int(c.x() - rr); i <= int(c.x() + rr) + 1; ++i) {
        const uint8_t *px = img.at(i, j), *p0 = plain.at(i, j);
        const int diff = std::abs(px[0] - p0[0]) + std::abs(px[1] - p0[1]) + std::abs(px[2] - p0[2]);
        if ((Vec2(i, j) - c).norm() > rr || diff < 40) continue;
        out.n += 1;
        out.c += Vec2(i, j);
      }
    if (out.n > 0) out.c /= out.n;
    return out;
  };
  // at rest the body z axis points up: its dot is at the centre of the disc
  const Blob m0 = marks(Quat::Identity());
  REQUIRE(m0.n > 50);
  CHECK((m0.c - c).norm() < 0.5);
  // rolling towards +x turns the ball about +y: the top dot moves towards +x (right in the image)
  for (double th : {0.2, 0.4}) {
    const Blob m = marks(Quat(Eigen::AngleAxisd(th, Vec3::UnitY())));
    REQUIRE(m.n > 50);
    INFO("turned " << th << " rad: dot at " << m.c.transpose());
    CHECK(m.c.x() - c.x() == Approx(s * R * std::sin(th)).margin(1.0));
    CHECK(std::abs(m.c.y() - c.y()) < 0.5);
  }
  // rolling towards +y turns it about -x: the dot moves up the image
  const Blob my = marks(Quat(Eigen::AngleAxisd(-0.4, Vec3::UnitX())));
  REQUIRE(my.n > 50);
  CHECK(c.y() - my.c.y() == Approx(s * R * std::sin(0.4)).margin(1.0));
  // the markings have no symmetry: a quarter turn about any body axis changes the picture
  // (six equal dots would look the same), so spin shows whatever its axis
  const Quat tilt(Eigen::AngleAxisd(0.5, Vec3(1, 2, 0).normalized()));
  const Image base = render(tilt, "yellow");
  for (const Vec3& axis : {Vec3(Vec3::UnitX()), Vec3(Vec3::UnitY()), Vec3(Vec3::UnitZ())})
    for (double turn : {0.5 * M_PI, M_PI}) {
      INFO("body axis " << axis.transpose() << ", turn " << turn);
      CHECK(render(tilt * Quat(Eigen::AngleAxisd(turn, axis)), "yellow").rgb != base.rgb);
    }
}

TEST_CASE("output is identical run to run", "[render][gl]") {
  const Scene sc = test::scene(R"({
    "table": {"preset": "han2005"},
    "balls": [ {"id": "white", "pos": [0.60, 0.40]}, {"id": "yellow", "pos": [1.90, 0.95]},
               {"id": "red", "pos": [0.95, 0.32]} ],
    "shot": {"ball": "white", "stroke_force": 600, "aim_deg": 327, "cue_point": "LF"}})");
  const Simulation shot = test::run(sc);
  const std::vector<Frame> frames = sampleFrames(sc.model, shot, 10.0);
  const Frame& f = frames[frames.size() / 3];
  const DrawList dl = frameDrawList(sc.model, shot, f, sc.cueBall);
  const Camera top = topDownCamera(sc.model.table, dl.table->style.border(), 400, 200);
  const Camera persp = perspectiveCamera(sc.model.table, 400, 240);
  const Image a = renderer().render(dl, top), p1 = renderer().render(dl, persp);
  const Image b = renderer().render(dl, top);
  CHECK(a.rgb == b.rgb);
  {
    Renderer fresh;
    CHECK(fresh.render(dl, top).rgb == a.rgb);
    CHECK(fresh.render(dl, persp).rgb == p1.rgb);
  }
  CHECK(encodePng(a) == encodePng(b));
  // the picture is not empty: balls, paths and table all leave pixels
  CHECK(a.rgb != renderer().render(tableDrawList(sc.model), top).rgb);
}

TEST_CASE("the renderer draws into a GL context the caller made current", "[render][gl]") {
  const Scene sc = test::scene(R"({
    "table": {"preset": "han2005"},
    "balls": [ {"id": "white", "pos": [0.60, 0.40]}, {"id": "yellow", "pos": [1.90, 0.95]} ]})");
  const DrawList dl = tableDrawList(sc.model);
  const Camera top = topDownCamera(sc.model.table, dl.table->style.border(), 320, 160);
  const Image own = renderer().render(dl, top);
  // the caller's context (OSMesa here; a window toolkit's or EGL's in an application)
  GlContext mine;
  RendererOptions opt;
  opt.useCurrentContext = true;
  Image adopted;
  {
    Renderer r(opt);
    CHECK_FALSE(r.context().owned());
    CHECK(r.context().version() == mine.version());
    adopted = r.render(dl, top);
    mine.makeCurrent();  // still current: the renderer never switched away from it
    CHECK(r.render(dl, top).rgb == adopted.rgb);
  }
  CHECK(adopted.width == own.width);
  CHECK(adopted.rgb == own.rgb);
  CHECK(renderer().context().owned());
}

TEST_CASE("carom render writes numbered frames and camera.json", "[render][gl][cli]") {
  const auto dir = test::tempDir("render_cli");
  const std::string scene = std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json";
  REQUIRE(test::runCli("render " + scene + " --out " + (dir / "a").string() + " --fps 2 --size 320x160") == 0);
  REQUIRE(test::runCli("render " + scene + " --out " + (dir / "b").string() + " --fps 2 --size 320x160") == 0);
  const Scene sc = loadScene(scene);
  const Simulation shot = test::run(sc);
  const size_t n = sampleFrames(sc.model, shot, 2.0).size();
  size_t pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "a")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".png") {
      ++pngs;
      CHECK(test::slurp(e.path().string()) == test::slurp((dir / "b" / name).string()));
    } else {
      CHECK(name == "camera.json");
    }
  }
  CHECK(pngs == n);
  char last[32];
  std::snprintf(last, sizeof last, "frame_%06zu.png", n);
  CHECK(std::filesystem::exists(dir / "a" / "frame_000001.png"));
  CHECK(std::filesystem::exists(dir / "a" / last));
  const Image img = readImage((dir / "a" / "frame_000001.png").string());
  CHECK(img.width == 320);
  CHECK(img.height == 160);
  // camera.json: the table_to_pixel map puts the white ball's start on its pixels
  const nlohmann::json j = nlohmann::json::parse(test::slurp((dir / "a" / "camera.json").string()));
  CHECK(j["image_size"] == nlohmann::json::array({320, 160}));
  Mat3 H;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) H(r, k) = j["table_to_pixel"][size_t(r)][size_t(k)].get<double>();
  // (half a radius to the side of the centre, off the marking on top)
  const double r = H(0, 0) * sc.model.ball.R;
  const Vec2 c = applyH(H, sc.initial.balls[0].p) + Vec2(0, 0.5 * r);
  const uint8_t* q = img.at(int(std::lround(c.x())), int(std::lround(c.y())));
  CHECK(q[0] > 150);  // the white ball (not the blue cloth)
  CHECK(q[1] > 150);
}
