// Small fixed-size vector types used throughout carom (Eigen, table frame, SI).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace carom {
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

// horizontal part of a 3-vector
inline Vec2 xy(const Vec3& v) { return {v.x(), v.y()}; }
// lift a horizontal vector into 3-D at z = 0
inline Vec3 lift(const Vec2& v, double z = 0.0) { return {v.x(), v.y(), z}; }
}  // namespace carom
