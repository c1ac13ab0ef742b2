// Number lists of command-line options: "a,b,c" or "start:stop:step" (`carom law --speed`).
#pragma once
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "carom/core/error.h"
#include "carom/core/parse_number.h"

namespace carom::cli {
namespace number_list_detail {
inline std::string trimNumber(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

inline std::vector<std::string> splitNumbers(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) cells.push_back(trimNumber(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

}  // namespace number_list_detail

// Parses "a,b,c" or "start:stop:step" (inclusive) into numbers. Throws InputError naming `what`.
inline std::vector<double> parseNumberList(const std::string& text, const std::string& what) {
  using namespace number_list_detail;
  std::vector<double> out;
  const std::string t = trimNumber(text);
  if (t.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream s(t);
    while (std::getline(s, part, ':')) parts.push_back(trimNumber(part));
    if (parts.size() != 3) throw InputError(what, "expected start:stop:step, got \"" + text + "\"");
    const double a = parseFiniteNumber(parts[0], what, "start"), b = parseFiniteNumber(parts[1], what, "stop"),
                 st = parseFiniteNumber(parts[2], what, "step");
    if (!(st > 0.0) || b < a) throw InputError(what, "need stop >= start and step > 0 in \"" + text + "\"");
    const long n = std::lround(std::floor((b - a) / st + 1e-9));
    if (n > 100000) throw InputError(what, "too many values in \"" + text + "\"");
    for (long i = 0; i <= n; ++i) out.push_back(a + double(i) * st);
    return out;
  }
  for (const std::string& c : splitNumbers(t)) out.push_back(parseFiniteNumber(c, what, "value"));
  if (out.empty()) throw InputError(what, "empty list");
  return out;
}

}  // namespace carom::cli
