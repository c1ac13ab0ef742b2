#include "carom/core/bounds.h"

#include <cmath>

#include "carom/core/error.h"

namespace carom {

void checkBounds(double x, double lo, double hi, const std::string& unit, const std::string& where) {
  if (std::isfinite(x) && x >= lo && x <= hi) return;
  const std::string u = unit.empty() || unit == "-" ? "" : " " + unit;
  throw InputError(where,
                   std::to_string(x) + u + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace carom
