#include "carom/core/format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace carom {

std::string fmt(const char* spec, double x) {
  char buf[128];
  std::snprintf(buf, sizeof buf, spec, x);
  return buf;
}

std::string fmt(const char* spec, double x, const char* nonFinite) {
  return std::isfinite(x) ? fmt(spec, x) : std::string(nonFinite);
}

std::string fmtFixed(double x, int decimals) {
  char buf[352];  // %.*f of 1e308 with up to 20 decimals
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

std::string fmtSig(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

std::string fmtShortest(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string fmtMm(double metres, int decimals) { return fmtFixed(metres * 1e3, decimals); }

std::string fmtTrimmed(double x, int decimals) {
  std::string s = fmtFixed(x, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

}  // namespace carom
