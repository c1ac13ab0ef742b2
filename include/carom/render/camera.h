// Cameras: how table-frame points (m) become pixels. Top-down orthographic, a perspective
// preset, and cameras matched to a video frame from the four cushion-nose corners.
//
// Pixel convention (the one of OpenCV and most trackers): u to the right, v down, the centre of
// the top-left pixel at (0, 0); pixel (i, j) covers [i - 0.5, i + 0.5) x [j - 0.5, j + 0.5).
#pragma once
#include <array>
#include <iosfwd>
#include <string>

#include <Eigen/Core>

#include "carom/core/vec.h"
#include "carom/table/table.h"

namespace carom::render {

using Mat3 = Eigen::Matrix3d;
using Mat34 = Eigen::Matrix<double, 3, 4>;

struct Camera {
  int width = 1280;  // image size, px
  int height = 640;
  Mat34 P = Mat34::Zero();   // (x, y, z, 1) in the table frame, m -> (u w, v w, w), px
  bool perspective = false;  // false: affine (orthographic), the last row of P is (0, 0, 0, 1)
  std::string kind = "top";  // "top", "persp", "corners" or "matrix" (how it was made)
  std::string background;    // image to draw onto, named by a camera file (empty: none)

  // pixel of a table-frame point
  Vec2 project(const Vec3& X) const;
  // the homography of the horizontal plane at height z (m): (x, y, 1) -> (u, v, 1), scaled so
  // that its (2, 2) entry is 1
  Mat3 planeToPixel(double z) const;
  // centre of projection as (x, y, z, 1); for an orthographic camera the viewing direction
  // towards the camera as (dx, dy, dz, 0)
  Eigen::Vector4d eye() const;
};

// Top-down orthographic camera showing the playing surface plus `border` metres all around,
// centred in the pixel rectangle (x0, y0, w, h) of a width x height image (w = 0: the whole
// image). x runs to the right, y up, as on the usual diagram.
Camera topDownCamera(const Table& table, double border, int width, int height, int x0 = 0, int y0 = 0, int w = 0,
                     int h = 0);

// A perspective view from behind the bottom rail, raised, as a broadcast camera sees the table.
Camera perspectiveCamera(const Table& table, int width, int height);

// The camera that puts the four cushion-nose corners, taken at height z0 (m), on the given
// pixels: corners in the order (0, 0), (L, 0), (L, W), (0, W). With `pinhole` a pinhole camera
// (square pixels, principal point at the image centre, focal length from the homography) is
// recovered so balls are drawn in perspective; the plane at z0 maps exactly onto the corners.
// When the view is too close to fronto-parallel to fix a focal length, the camera is affine.
// Throws InputError when the corners do not form a convex quadrilateral.
Camera cameraFromCorners(const Table& table, double z0, int width, int height, const std::array<Vec2, 4>& cornersPx,
                         bool pinhole = true);

// Reads a camera file (docs/rendering.md): either "corners_px" (four [u, v], order as above, or
// an object with bottom_left, bottom_right, top_right, top_left) with "image_size", or a full
// "projection" (3 rows of 4). `z0` is the height the corners are taken at unless the file sets
// "corner_height". Throws InputError naming the file and the key.
Camera loadCamera(const std::string& path, const Table& table, double z0);
Camera parseCamera(const std::string& text, const std::string& source, const Table& table, double z0);

// camera.json: image_size, table_to_pixel (the homography at height zBall, 3 rows of 3),
// projection (3 rows of 4), kind, ball_centre_height.
void writeCameraJson(std::ostream& out, const Camera& cam, double zBall);

}  // namespace carom::render
