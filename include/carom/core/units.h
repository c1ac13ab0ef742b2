// Angle units: the program works in radians (docs/conventions.md §1); degrees appear only where a
// key or a column says so (`aim_deg`, `angle_in_deg`). Each constant is named after the
// direction it converts: multiply radians by kDegPerRad to get degrees, degrees by kRadPerDeg to
// get radians.
#pragma once
#include <numbers>

namespace carom {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;  // rad per degree
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;  // degrees per rad

}  // namespace carom
