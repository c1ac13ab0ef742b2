// The projective map between two planes fixed by four point pairs: the one homography of carom.
//
// measure/ maps tracked pixels to the table with it, render/ maps the table to the pixels of a
// video frame. Found by the direct linear transform with h33 = 1 (an 8 x 8 solve, two
// equations per pair). It fails when three of the points are collinear: the solve is then
// singular and the entries are not finite, or the map does not reproduce the points; callers
// check their points first and name the problem.
#pragma once
#include <array>

#include <Eigen/Core>

#include "carom/core/vec.h"

namespace carom {

// The homography H with H (src_k, 1) ~ (dst_k, 1), k = 0..3, scaled so that H(2, 2) = 1.
// With `conditionSource` the source points are first moved to their mean and scaled by their
// largest pairwise distance (Hartley's normalisation, for sources in pixels): the same map,
// better conditioned, returned as H_n N (N the normalisation), so H(2, 2) is then not 1.
Eigen::Matrix3d homography4(const std::array<Vec2, 4>& src, const std::array<Vec2, 4>& dst,
                            bool conditionSource = false);

// The image of the point p under H, dehomogenised: (H (p, 1)) divided by its third entry.
Vec2 applyHomography(const Eigen::Matrix3d& H, const Vec2& p);

}  // namespace carom
