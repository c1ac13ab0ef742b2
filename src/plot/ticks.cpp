// Nice ticks: 1-2-5 steps on a linear axis, decades with minor ticks on a log axis.
#include "carom/plot/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace carom::plot {
namespace {
// the smallest of 1, 2, 5 x 10^k not below `raw` (> 0)
double niceStep(double raw) {
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0})
    if (f * mag >= raw * (1.0 - 1e-9)) return f * mag;
  return 10.0 * mag;
}

// a log-axis tick value: plain for 1e-4 .. 1e5, else powers of ten as "1e-5"
std::string logLabel(double v) {
  char buf[32];
  const double e = std::log10(v);
  if (e >= -4.0 - 1e-9 && e <= 5.0 + 1e-9) {
    // as many decimals as the leading digit needs
    const int dec = std::max(0, int(-std::floor(e + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", dec, v);
  } else {
    std::snprintf(buf, sizeof buf, "%.0e", v);
  }
  return buf;
}
}  // namespace

std::string tickLabel(double value, double step) {
  char buf[48];
  const int dec = step > 0 ? std::max(0, int(std::ceil(-std::log10(step) - 1e-9))) : 0;
  // a value within rounding of zero prints as 0, never -0
  if (std::abs(value) < 1e-9 * std::max(step, 1e-300)) value = 0.0;
  std::snprintf(buf, sizeof buf, "%.*f", std::min(dec, 12), value);
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

AxisTicks linearTicks(double lo, double hi, double fixedLo, double fixedHi, int target) {
  // the range to cover: data, replaced by the fixed ends where given
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
  if (std::isfinite(fixedLo)) lo = fixedLo;
  if (std::isfinite(fixedHi)) hi = fixedHi;
  if (lo > hi) std::swap(lo, hi);
  if (!(hi > lo)) {
    // a single value: one step on each side of it, the step from its size
    const double pad = lo != 0.0 ? 0.1 * std::abs(lo) : 1.0;
    if (!std::isfinite(fixedLo) || std::isfinite(fixedHi)) lo -= pad;
    if (!std::isfinite(fixedHi) || std::isfinite(fixedLo)) hi += pad;
    if (!(hi > lo)) hi = lo + pad;
  }
  const double step = niceStep((hi - lo) / double(std::max(target, 1)));
  AxisTicks t;
  t.lo = std::isfinite(fixedLo) ? lo : std::floor(lo / step + 1e-9) * step;
  t.hi = std::isfinite(fixedHi) ? hi : std::ceil(hi / step - 1e-9) * step;
  const long k0 = long(std::ceil(t.lo / step - 1e-9)), k1 = long(std::floor(t.hi / step + 1e-9));
  for (long k = k0; k <= k1; ++k) {
    const double v = double(k) * step;
    t.major.push_back(v);
    t.labels.push_back(tickLabel(v, step));
  }
  return t;
}

AxisTicks logTicks(double lo, double hi, double fixedLo, double fixedHi) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0 && hi > 0)) lo = 1.0, hi = 10.0;
  const bool hasLo = std::isfinite(fixedLo) && fixedLo > 0, hasHi = std::isfinite(fixedHi) && fixedHi > 0;
  if (hasLo) lo = fixedLo;
  if (hasHi) hi = fixedHi;
  if (lo > hi) std::swap(lo, hi);
  AxisTicks t;
  // whole decades around the data; a single value sits mid-way in two decades
  double dlo = std::floor(std::log10(lo) + 1e-9), dhi = std::ceil(std::log10(hi) - 1e-9);
  if (dhi <= dlo) dlo -= 1.0, dhi += 1.0;
  t.lo = hasLo ? lo : std::pow(10.0, dlo);
  t.hi = hasHi ? hi : std::pow(10.0, dhi);
  if (!(t.hi > t.lo)) t.hi = t.lo * 10.0;
  const double e0 = std::log10(t.lo), e1 = std::log10(t.hi);
  const int d0 = int(std::ceil(e0 - 1e-9)), d1 = int(std::floor(e1 + 1e-9));
  auto inside = [&](double v) { return v >= t.lo * (1 - 1e-9) && v <= t.hi * (1 + 1e-9); };
  if (d1 - d0 + 1 >= 2) {
    // decades, thinned to at most 8 labels; minor ticks at 2..9 when every decade is labelled
    const int every = std::max(1, (d1 - d0 + 8) / 8);
    for (int d = d0; d <= d1; ++d) {
      const double v = std::pow(10.0, d);
      if ((d - d0) % every == 0) {
        t.major.push_back(v);
        t.labels.push_back(logLabel(v));
      } else {
        t.minor.push_back(v);
      }
    }
    if (every == 1)
      for (int d = d0 - 1; d <= d1; ++d)
        for (int m = 2; m <= 9; ++m)
          if (inside(m * std::pow(10.0, d))) t.minor.push_back(m * std::pow(10.0, d));
  } else {
    // less than two decades shown: 1, 2, 5 x 10^k labelled, the rest of 2..9 minor
    for (int d = int(std::floor(e0)) - 1; d <= int(std::ceil(e1)); ++d)
      for (int m = 1; m <= 9; ++m) {
        const double v = m * std::pow(10.0, d);
        if (!inside(v)) continue;
        if (m == 1 || m == 2 || m == 5) {
          t.major.push_back(v);
          t.labels.push_back(logLabel(v));
        } else {
          t.minor.push_back(v);
        }
      }
  }
  std::sort(t.minor.begin(), t.minor.end());
  return t;
}

AxisTicks axisTicks(const Axis& axis, const std::vector<double>& values, int* dropped) {
  const bool log = axis.scale == AxisScale::Log;
  double lo = INFINITY, hi = -INFINITY;
  int nDropped = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (log && v <= 0) {
      ++nDropped;
      continue;
    }
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (dropped) *dropped = nDropped;
  if (axis.ticks.empty()) return log ? logTicks(lo, hi, axis.min, axis.max) : linearTicks(lo, hi, axis.min, axis.max);

  // hand-placed ticks: the range covers them and the data, half a spacing to spare
  AxisTicks t;
  std::vector<double> v;
  for (const Tick& k : axis.ticks)
    if (std::isfinite(k.value) && (!log || k.value > 0)) v.push_back(k.value);
  std::sort(v.begin(), v.end());
  for (double x : v) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!std::isfinite(lo)) lo = log ? 1.0 : 0.0, hi = log ? 10.0 : 1.0;
  auto fwd = [log](double x) { return log ? std::log10(x) : x; };
  auto back = [log](double x) { return log ? std::pow(10.0, x) : x; };
  double gap = INFINITY;
  for (size_t i = 1; i < v.size(); ++i) gap = std::min(gap, fwd(v[i]) - fwd(v[i - 1]));
  if (!std::isfinite(gap) || gap <= 0) gap = 1.0;
  t.lo = std::isfinite(axis.min) && (!log || axis.min > 0) ? axis.min : back(fwd(lo) - 0.5 * gap);
  t.hi = std::isfinite(axis.max) && (!log || axis.max > 0) ? axis.max : back(fwd(hi) + 0.5 * gap);
  if (!(t.hi > t.lo)) t.hi = back(fwd(t.lo) + gap);
  for (const Tick& k : axis.ticks)
    if (std::isfinite(k.value) && (!log || k.value > 0) && k.value >= t.lo && k.value <= t.hi) {
      t.major.push_back(k.value);
      t.labels.push_back(k.label);
    }
  return t;
}

}  // namespace carom::plot
