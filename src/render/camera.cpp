// Cameras. A camera is a 3 x 4 projection P from the table frame to pixels, so top-down,
// perspective and video-matched cameras all feed the same renderer.
//
// Matching a video frame: the four cushion-nose corners give the homography H of the plane at
// their height z0 (DLT on four points). H alone places everything lying in that plane; to draw
// balls as spheres the z column of P is needed, which takes a pinhole model. With square pixels
// and the principal point at the image centre, K^-1 H = s [r1 r2 t] gives two equations for the
// focal length (r1 . r2 = 0, |r1| = |r2|), solved in least squares; r3 = r1 x r2 then gives the
// z column. P keeps H's first, second and fourth columns exactly, so the corners land on their
// pixels whatever the error of the pinhole fit. A view too close to straight down (no
// perspective in H) fixes no focal length; such cameras are taken as affine (z column zero).
#include "carom/render/camera.h"

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "carom/core/error.h"
#include "carom/core/format.h"
#include "carom/core/homography.h"

namespace carom::render {

Vec2 Camera::project(const Vec3& X) const {
  Eigen::Vector3d h = P * Eigen::Vector4d(X.x(), X.y(), X.z(), 1.0);
  return {h.x() / h.z(), h.y() / h.z()};
}

Mat3 Camera::planeToPixel(double z) const {
  Mat3 H;
  H.col(0) = P.col(0);
  H.col(1) = P.col(1);
  H.col(2) = z * P.col(2) + P.col(3);
  return H / H(2, 2);
}

Eigen::Vector4d Camera::eye() const {
  const Mat3 M = P.leftCols<3>();
  if (perspective) {
    Vec3 C = -M.fullPivLu().solve(Vec3(P.col(3)));
    return {C.x(), C.y(), C.z(), 1.0};
  }
  // affine: the direction M maps to zero, pointing up
  Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullV);
  Vec3 d = svd.matrixV().col(2);
  if (d.z() < 0) d = -d;
  return {d.x(), d.y(), d.z(), 0.0};
}

Camera topDownCamera(const Table& table, double border, int width, int height, int x0, int y0, int w, int h) {
  if (w <= 0) w = width, h = height, x0 = 0, y0 = 0;
  Camera c;
  c.width = width;
  c.height = height;
  c.kind = "top";
  const double s = std::min(w / (table.length + 2 * border), h / (table.width + 2 * border));
  // centre of the region in the pixel-centre convention (top-left pixel centre at 0, 0)
  const double uc = x0 - 0.5 + 0.5 * w, vc = y0 - 0.5 + 0.5 * h;
  c.P << s, 0, 0, uc - s * 0.5 * table.length,  //
      0, -s, 0, vc + s * 0.5 * table.width,     //
      0, 0, 0, 1;
  return c;
}

namespace {
// P = K [R | -R C] for a camera at `eye` looking at `target`, x right, y down in the image
Mat34 lookAt(const Vec3& eye, const Vec3& target, double f, double cx, double cy) {
  Vec3 fwd = (target - eye).normalized();
  Vec3 right = fwd.cross(Vec3::UnitZ()).normalized();
  Vec3 down = fwd.cross(right);
  Mat3 R;
  R.row(0) = right;
  R.row(1) = down;
  R.row(2) = fwd;
  Mat3 K;
  K << f, 0, cx, 0, f, cy, 0, 0, 1;
  Mat34 Rt;
  Rt.leftCols<3>() = R;
  Rt.col(3) = -R * eye;
  return K * Rt;
}
}  // namespace

Camera perspectiveCamera(const Table& table, int width, int height) {
  const double L = table.length, W = table.width, b = 0.17;
  const Vec3 eye(0.5 * L, -0.80 * W, 1.45 * W);
  const Vec3 target(0.5 * L, 0.42 * W, 0.0);
  // focal length and vertical principal point that fit the table and rails with a margin
  Vec3 pts[8];
  int k = 0;
  for (double x : {-b, L + b})
    for (double y : {-b, W + b})
      for (double z : {-0.08, 0.05}) pts[k++] = Vec3(x, y, z);
  Mat34 P1 = lookAt(eye, target, 1.0, 0.0, 0.0);
  double xmax = 0, ymin = 1e9, ymax = -1e9;
  for (const Vec3& X : pts) {
    Eigen::Vector3d hh = P1 * X.homogeneous();
    xmax = std::max(xmax, std::abs(hh.x() / hh.z()));
    ymin = std::min(ymin, hh.y() / hh.z());
    ymax = std::max(ymax, hh.y() / hh.z());
  }
  const double f = 0.95 * std::min(0.5 * width / xmax, height / (ymax - ymin));
  const double cy = 0.5 * (height - 1) - f * 0.5 * (ymin + ymax);
  Camera c;
  c.width = width;
  c.height = height;
  c.kind = "persp";
  c.perspective = true;
  c.P = lookAt(eye, target, f, 0.5 * (width - 1), cy);
  c.P /= c.P.row(2).head<3>().norm();
  return c;
}

Camera cameraFromCorners(const Table& table, double z0, int width, int height, const std::array<Vec2, 4>& px,
                         bool pinhole) {
  if (width <= 0 || height <= 0) throw InputError("camera", "image size must be positive");
  // the corners must form a convex quadrilateral, in either orientation
  double sign = 0;
  for (int i = 0; i < 4; ++i) {
    Vec2 a = px[size_t((i + 1) % 4)] - px[size_t(i)], b = px[size_t((i + 2) % 4)] - px[size_t((i + 1) % 4)];
    double cr = a.x() * b.y() - a.y() * b.x();
    if (cr == 0 || (sign != 0 && (cr > 0) != (sign > 0)))
      throw InputError("camera",
                       "the four corner pixels do not form a convex quadrilateral "
                       "(order: (0,0), (L,0), (L,W), (0,W))");
    sign = cr;
  }
  const std::array<Vec2, 4> tablePts = {Vec2(0, 0), Vec2(table.length, 0), Vec2(table.length, table.width),
                                        Vec2(0, table.width)};
  Mat3 H = homography4(tablePts, px);
  // w must be positive over the table (points in front of the camera)
  if ((H * Vec3(0.5 * table.length, 0.5 * table.width, 1.0)).z() < 0) H = -H;

  Camera c;
  c.width = width;
  c.height = height;
  c.kind = "corners";
  Vec3 zcol = Vec3::Zero();
  // perspective strength: relative change of w across the table
  const double persp = (std::abs(H(2, 0)) * table.length + std::abs(H(2, 1)) * table.width) /
      std::abs((H * Vec3(0.5 * table.length, 0.5 * table.width, 1)).z());
  if (pinhole && persp > 1e-3) {
    const double cx = 0.5 * (width - 1), cy = 0.5 * (height - 1);
    Mat3 T;
    T << 1, 0, -cx, 0, 1, -cy, 0, 0, 1;
    const Mat3 Hc = T * H;
    const Vec3 a = Hc.col(0), b = Hc.col(1);
    // (r1 . r2 = 0, |r1|^2 - |r2|^2 = 0) as c g + d = 0 with g = 1 / f^2
    const double c1 = a.x() * b.x() + a.y() * b.y(), d1 = a.z() * b.z();
    const double c2 = a.x() * a.x() + a.y() * a.y() - b.x() * b.x() - b.y() * b.y();
    const double d2 = a.z() * a.z() - b.z() * b.z();
    const double g = -(c1 * d1 + c2 * d2) / (c1 * c1 + c2 * c2);
    if (g > 0 && std::isfinite(g)) {
      const double f = 1.0 / std::sqrt(g);
      Mat3 K;
      K << f, 0, cx, 0, f, cy, 0, 0, 1;
      const Mat3 M = K.inverse() * H;
      double lambda = 2.0 / (M.col(0).norm() + M.col(1).norm());
      if (M(2, 2) * lambda < 0) lambda = -lambda;  // table in front of the camera
      Vec3 r3 = (lambda * M.col(0)).cross(lambda * M.col(1)).normalized();
      if (r3.z() > 0) r3 = -r3;  // world up points towards the camera (mirrored video)
      zcol = K * r3 / lambda;
      c.perspective = true;
    }
  }
  c.P.col(0) = H.col(0);
  c.P.col(1) = H.col(1);
  c.P.col(2) = zcol;
  c.P.col(3) = H.col(2) - z0 * zcol;
  if (c.perspective) c.P /= c.P.row(2).head<3>().norm();
  else c.P /= c.P(2, 3);
  return c;
}

namespace {
using nlohmann::json;

Vec2 readPoint(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    throw InputError(where, "expected [u, v] in pixels");
  return {j[0].get<double>(), j[1].get<double>()};
}
}  // namespace

Camera parseCamera(const std::string& text, const std::string& source, const Table& table, double z0) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(source, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(source, "a camera file is a JSON object");
  auto where = [&](const std::string& key) { return source + ": " + key; };
  int w = 0, h = 0;
  if (!j.contains("image_size")) throw InputError(source, "missing key image_size ([width, height] in pixels)");
  {
    const json& s = j["image_size"];
    if (!s.is_array() || s.size() != 2 || !s[0].is_number_integer() || !s[1].is_number_integer() ||
        s[0].get<int>() <= 0 || s[1].get<int>() <= 0)
      throw InputError(where("image_size"), "expected [width, height], positive integers");
    w = s[0].get<int>();
    h = s[1].get<int>();
  }
  Camera cam;
  if (j.contains("projection")) {
    const json& p = j["projection"];
    if (!p.is_array() || p.size() != 3) throw InputError(where("projection"), "expected 3 rows of 4 numbers");
    for (int r = 0; r < 3; ++r) {
      if (!p[size_t(r)].is_array() || p[size_t(r)].size() != 4)
        throw InputError(where("projection"), "expected 3 rows of 4 numbers");
      for (int k = 0; k < 4; ++k) {
        if (!p[size_t(r)][size_t(k)].is_number()) throw InputError(where("projection"), "expected numbers");
        cam.P(r, k) = p[size_t(r)][size_t(k)].get<double>();
      }
    }
    cam.width = w;
    cam.height = h;
    cam.kind = "matrix";
    cam.perspective = cam.P.row(2).head<3>().norm() > 1e-12 * cam.P.row(2).norm();
    if ((cam.P * Eigen::Vector4d(0.5 * table.length, 0.5 * table.width, 0, 1)).z() < 0) cam.P = -cam.P;
  } else if (j.contains("corners_px")) {
    const json& c = j["corners_px"];
    std::array<Vec2, 4> px;
    if (c.is_array()) {
      if (c.size() != 4) throw InputError(where("corners_px"), "expected four [u, v]: (0,0), (L,0), (L,W), (0,W)");
      for (size_t k = 0; k < 4; ++k) px[k] = readPoint(c[k], where("corners_px[" + std::to_string(k) + "]"));
    } else if (c.is_object()) {
      const char* names[4] = {"bottom_left", "bottom_right", "top_right", "top_left"};
      for (size_t k = 0; k < 4; ++k) {
        if (!c.contains(names[k])) throw InputError(where("corners_px"), std::string("missing key ") + names[k]);
        px[k] = readPoint(c[names[k]], where(std::string("corners_px.") + names[k]));
      }
    } else {
      throw InputError(where("corners_px"), "expected four [u, v] or an object of named corners");
    }
    if (j.contains("corner_height")) {
      if (!j["corner_height"].is_number()) throw InputError(where("corner_height"), "expected metres");
      z0 = j["corner_height"].get<double>();
    }
    bool pinhole = true;
    if (j.contains("model")) {
      std::string m = j["model"].is_string() ? j["model"].get<std::string>() : "";
      if (m != "pinhole" && m != "plane") throw InputError(where("model"), "expected \"pinhole\" or \"plane\"");
      pinhole = m == "pinhole";
    }
    try {
      cam = cameraFromCorners(table, z0, w, h, px, pinhole);
    } catch (const InputError& e) {
      std::string m = e.what();
      if (m.rfind("camera: ", 0) == 0) m = m.substr(8);
      throw InputError(where("corners_px"), m);
    }
  } else {
    throw InputError(source, "needs corners_px (four cushion-nose corners in pixels) or projection");
  }
  if (j.contains("background")) {
    if (!j["background"].is_string()) throw InputError(where("background"), "expected a file name");
    std::string bg = j["background"].get<std::string>();
    // relative to the camera file
    auto slash = source.find_last_of('/');
    if (!bg.empty() && bg[0] != '/' && slash != std::string::npos) bg = source.substr(0, slash + 1) + bg;
    cam.background = bg;
  }
  return cam;
}

Camera loadCamera(const std::string& path, const Table& table, double z0) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open camera file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseCamera(ss.str(), path, table, z0);
}

void writeCameraJson(std::ostream& out, const Camera& cam, double zBall) {
  auto num = [](double v) { return fmtSig(v, 10); };
  const Mat3 H = cam.planeToPixel(zBall);
  out << "{\n  \"image_size\": [" << cam.width << ", " << cam.height << "],\n";
  out << "  \"pixel_convention\": \"u right, v down, centre of the top-left pixel at (0, 0)\",\n";
  out << "  \"ball_centre_height\": " << num(zBall) << ",\n";
  out << "  \"table_to_pixel\": [";
  for (int r = 0; r < 3; ++r)
    out << (r ? ",\n                     [" : "[") << num(H(r, 0)) << ", " << num(H(r, 1)) << ", " << num(H(r, 2))
        << "]";
  out << "],\n  \"projection\": [";
  for (int r = 0; r < 3; ++r)
    out << (r ? ",\n                 [" : "[") << num(cam.P(r, 0)) << ", " << num(cam.P(r, 1)) << ", "
        << num(cam.P(r, 2)) << ", " << num(cam.P(r, 3)) << "]";
  out << "],\n  \"kind\": \"" << cam.kind << "\",\n  \"perspective\": " << (cam.perspective ? "true" : "false")
      << "\n}\n";
}

}  // namespace carom::render
