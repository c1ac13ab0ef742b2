// A cue strike as a point of a search: the numbers the strike fits move, by name.
//
// Layout (StrikeVector::Index): speed (m/s), aim (deg), side and height tip offsets (ball radii,
// DESIGN §6), the clock offset (measurement time of the strike, s) and, only where the cue
// elevation is fitted, the elevation (deg). The type is the Eigen vector the optimisers take
// (optimize.h) with named accessors on top: it converts to and from any Eigen expression, so a
// Nelder-Mead or Levenberg-Marquardt result is a StrikeVector again by assignment. A box over
// strikes stays a plain Box; its edges are read with the same indices (box.lo[kSpeed]).
#pragma once
#include "carom/diagnose/optimize.h"

namespace carom {

class StrikeVector : public VecX {
 public:
  // position of each number in the vector
  enum Index : Eigen::Index { kSpeed = 0, kAim = 1, kSide = 2, kHeight = 3, kClock = 4, kElevation = 5 };
  // numbers of a strike without the elevation (the physics fits hold the elevation fixed)
  static constexpr int kDims = 5;
  // ... and with it
  static constexpr int kDimsWithElevation = 6;

  StrikeVector() = default;
  // `n` numbers (kDims or kDimsWithElevation), uninitialised as Eigen leaves them
  explicit StrikeVector(Eigen::Index n) : VecX(n) {}
  template <typename Derived>
  StrikeVector(const Eigen::MatrixBase<Derived>& x) : VecX(x) {}  // NOLINT: implicit, as VecX
  template <typename Derived>
  StrikeVector& operator=(const Eigen::MatrixBase<Derived>& x) {
    VecX::operator=(x);
    return *this;
  }

  double& speed() { return (*this)[kSpeed]; }  // m/s
  double speed() const { return (*this)[kSpeed]; }
  double& aimDeg() { return (*this)[kAim]; }  // deg, counter-clockwise from +x
  double aimDeg() const { return (*this)[kAim]; }
  double& side() { return (*this)[kSide]; }  // tip offset right of the aim line, R
  double side() const { return (*this)[kSide]; }
  double& height() { return (*this)[kHeight]; }  // tip offset above the centre, R
  double height() const { return (*this)[kHeight]; }
  double& clock() { return (*this)[kClock]; }  // measurement time of the strike, s
  double clock() const { return (*this)[kClock]; }
  double& elevationDeg() { return (*this)[kElevation]; }  // cue elevation, deg (size kDimsWithElevation only)
  double elevationDeg() const { return (*this)[kElevation]; }
};

}  // namespace carom
