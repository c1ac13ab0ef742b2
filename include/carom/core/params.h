// Named parameters: every physical constant a scene may set or a fit may free.
#pragma once
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace carom {

// One parameter: name (docs/conventions.md snake_case id), default, unit, and the bounds a scene value
// must lie in (the fitter searches inside them).
struct ParamSpec {
  const char* name;
  double defaultValue;
  const char* unit;
  double lo;
  double hi;
  const char* summary = "";
  // the value at which the parameter's effect vanishes (DESIGN §7: mu_ball 0, a slope 0, drag
  // 0), where that is not the default; NaN: the default is the null value, or there is none
  double nullValue = NAN;
};

// Closest name in `known` to `name` by edit distance (for "did you mean" messages).
std::string closestName(std::string_view name, const std::vector<std::string>& known);

// Edit distance (Levenshtein) between two strings.
int editDistance(std::string_view a, std::string_view b);

}  // namespace carom
