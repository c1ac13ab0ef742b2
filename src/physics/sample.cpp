#include "carom/physics/sample.h"

#include <algorithm>
#include <cmath>

namespace carom {
namespace {
// rotate q by angular velocity w (table frame) over dt: q <- exp(w dt / 2) q
Quat rotate(const Quat& q, const Vec3& w, double dt) {
  double angle = w.norm() * dt;
  if (angle == 0.0) return q;
  return (Quat(Eigen::AngleAxisd(angle, w.normalized())) * q).normalized();
}
}  // namespace

std::vector<Frame> sampleFrames(const Model& model, const Simulation& shot, double fps, double until) {
  std::vector<Frame> frames;
  if (!(fps > 0.0) || shot.paths.empty()) return frames;
  const double t0 = shot.startTime();
  const double tEnd = until >= 0.0 ? t0 + until : shot.restTime;
  const long count = long(std::ceil((tEnd - t0) * fps - 1e-9)) + 1;
  frames.reserve(size_t(std::max(count, 1L)));
  const size_t n = shot.paths.size();
  std::vector<Quat> q(n);
  for (size_t i = 0; i < n; ++i) q[i] = shot.paths[i].front().s.q;

  double prev = t0;
  for (long k = 0; k < count; ++k) {
    const double t = t0 + double(k) / fps;
    Frame f;
    f.t = t;
    f.balls.resize(n);
    for (size_t i = 0; i < n; ++i) {
      // orientation: midpoint steps of at most 1 ms from the previous frame
      const int steps = std::max(1, int(std::ceil((t - prev) / 1e-3)));
      const double h = (t - prev) / steps;
      for (int s = 0; s < steps && h > 0.0; ++s)
        q[i] = rotate(q[i], shot.stateAt(model, int(i), prev + (s + 0.5) * h).w, h);
      f.balls[i] = shot.stateAt(model, int(i), t);
      f.balls[i].q = q[i];
    }
    frames.push_back(std::move(f));
    prev = t;
  }
  return frames;
}

}  // namespace carom
