// Nice axis ranges and ticks, the one rule every figure uses.
//
// Linear: the step is 1, 2 or 5 times a power of ten, the smallest giving at most `target`
// intervals over the data; a range from the data is widened to whole steps. Log: ticks at the
// decades (every 2nd, 3rd ... decade when there are many), minor ticks at 2..9 times each;
// a range from the data is widened to whole decades; a range inside less than two decades gets
// 1-2-5 major ticks so it is never unlabelled. A fixed end (Axis::min / max) is kept exactly.
#pragma once
#include <string>
#include <vector>

#include "carom/plot/figure.h"

namespace carom::plot {

struct AxisTicks {
  double lo = 0.0, hi = 1.0;        // range shown, axis units (lo < hi; both > 0 on a log axis)
  std::vector<double> major;        // axis units, inside [lo, hi], increasing
  std::vector<std::string> labels;  // one per major tick
  std::vector<double> minor;        // axis units, inside [lo, hi], not at a major tick
};

// Ticks of a linear axis over the data range [lo, hi] (lo == hi: a single value; non-finite:
// no data, 0..1). fixedLo / fixedHi (NaN: none) replace the widened ends.
AxisTicks linearTicks(double lo, double hi, double fixedLo = std::nan(""), double fixedHi = std::nan(""),
                      int target = 6);

// Ticks of a log axis over the positive data range [lo, hi] (non-finite or <= 0: no data,
// 1..10). Fixed ends <= 0 are ignored.
AxisTicks logTicks(double lo, double hi, double fixedLo = std::nan(""), double fixedHi = std::nan(""));

// The ticks of `axis` for the data values `values` (non-finite values are skipped; on a log
// axis values <= 0 are skipped and counted in *dropped). Custom Axis::ticks are used as they
// are; the range then covers them with half a tick spacing to spare.
AxisTicks axisTicks(const Axis& axis, const std::vector<double>& values, int* dropped = nullptr);

// A tick value as text with no more decimals than `step` needs ("0.05", "120", "-0.5", "0").
std::string tickLabel(double value, double step);

}  // namespace carom::plot
