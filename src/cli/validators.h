// Flag checks whose messages read well (CLI11's own range checks print DBL_MAX in full).
#pragma once
#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace carom::cli {

// a finite number > 0 (strict) or >= 0
inline CLI::Validator numberCheck(bool strict) {
  return CLI::Validator(
      [strict](std::string& s) -> std::string {
        double x = 0.0;
        size_t used = 0;
        try {
          x = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != s.size() || s.empty() || !std::isfinite(x)) return "expected a number, got \"" + s + "\"";
        if (strict ? !(x > 0.0) : !(x >= 0.0))
          return std::string("must be ") + (strict ? "> 0" : ">= 0") + ", got " + s;
        return {};
      },
      strict ? "POSITIVE" : "NON-NEGATIVE");
}
inline const CLI::Validator kPositive = numberCheck(true);
inline const CLI::Validator kNonNegative = numberCheck(false);

}  // namespace carom::cli
