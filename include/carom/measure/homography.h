// Pixel coordinates to the table frame through the homography of the four cushion-nose corners.
//
// A camera sees the flat bed through a projective map. Four point pairs fix it: the nose corners
// in pixels and (0,0), (L,0), (L,W), (0,W) on the table. H is found by the direct linear
// transform (8x8 solve with h33 = 1, pixels conditioned). Degenerate corners (two coincide, three collinear, the
// quadrilateral crosses itself or is not convex) make the map meaningless and are an InputError.
// The solve itself is core/homography.h, shared with the renderer's video-matched cameras.
#pragma once
#include <array>
#include <string>

#include <Eigen/Core>

#include "carom/core/vec.h"

namespace carom {

struct Homography {
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();  // table = H * pixel (homogeneous)

  Vec2 apply(const Vec2& uv) const;    // pixel -> table, m
  Vec2 inverse(const Vec2& xy) const;  // table -> pixel
};

// Corners in pixels, in the order lower-left (table origin), lower-right (x = L), upper-right
// (x = L, y = W), upper-left (y = W). `where` names the source for messages.
Homography homographyFromCorners(const std::array<Vec2, 4>& cornersPx, double L, double W,
                                 const std::string& where = "corners");

}  // namespace carom
