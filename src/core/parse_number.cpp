#include "carom/core/parse_number.h"

#include <cmath>
#include <cstdlib>

#include "carom/core/error.h"

namespace carom {

double parseFiniteNumber(const std::string& text, const std::string& where, const std::string& what) {
  const char* b = text.c_str();
  char* e = nullptr;
  const double x = std::strtod(b, &e);
  if (text.empty() || e == b || *e != '\0') throw InputError(where, what + ": not a number: \"" + text + "\"");
  if (!std::isfinite(x)) throw InputError(where, what + ": not a finite number: \"" + text + "\"");
  return x;
}

}  // namespace carom
