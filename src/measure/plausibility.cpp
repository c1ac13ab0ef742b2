#include "carom/measure/plausibility.h"

#include <algorithm>
#include <cstdio>

namespace carom {

std::vector<std::string> plausibilityWarnings(const Measurement& m, const State& before,
                                              const PlausibilityLimits& limits) {
  std::vector<std::string> out;
  char buf[512];
  // the clock
  const double duration = m.sampleCount() > 0 ? m.t1() - m.t0() : 0.0;
  if (duration > limits.maxDuration) {
    std::snprintf(buf, sizeof buf,
                  "%s: the measurement lasts %.0f s, longer than any shot (%.0f s); are the times in ms? "
                  "(the t column must be in seconds)",
                  m.source.c_str(), duration, limits.maxDuration);
    out.push_back(buf);
  }
  // where each ball is first seen against where the scene puts it
  std::string far;
  double worst = 0.0;
  for (const Track& tr : m.tracks) {
    const int i = before.indexOf(tr.ball);
    if (i < 0 || tr.empty()) continue;
    const double d = (tr.samples.front().p - before.balls[size_t(i)].p).norm();
    if (d <= limits.startDistance) continue;
    std::snprintf(buf, sizeof buf, "%s%s %.2f m", far.empty() ? "" : ", ", tr.ball.c_str(), d);
    far += buf;
    worst = std::max(worst, d);
  }
  if (!far.empty()) {
    std::snprintf(buf, sizeof buf,
                  "%s: balls first seen far from their scene positions (%s; more than %.0f mm): is this "
                  "the scene of this measurement?",
                  m.source.c_str(), far.c_str(), limits.startDistance * 1e3);
    out.push_back(buf);
  }
  return out;
}

}  // namespace carom
