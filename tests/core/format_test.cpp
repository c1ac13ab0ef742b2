// The shared number formats: each against the printf or to_chars text it stands for.
#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <string>

#include "carom/core/format.h"

using namespace carom;

TEST_CASE("fmt is printf with one double, with or without a gap text", "[core]") {
  CHECK(fmt("%.2f", 1.005) == "1.00");  // 1.005 is 1.00499... in binary
  CHECK(fmt("%+.1f mm", 2.25) == "+2.2 mm");
  CHECK(fmt("%.6g", 0.000123456789) == "0.000123457");
  CHECK(fmt("%.3e", 12345.0) == "1.234e+04");
  CHECK(fmt("%.2f", NAN) == "nan");
  CHECK(fmt("%.2f", NAN, "-") == "-");
  CHECK(fmt("%.2f", INFINITY, "") == "");
  CHECK(fmt("%.2f", 3.0, "-") == "3.00");
}

TEST_CASE("fixed decimals, significant digits and millimetres", "[core]") {
  CHECK(fmtFixed(1.5, 2) == "1.50");
  CHECK(fmtFixed(-0.0, 1) == "-0.0");
  CHECK(fmtFixed(2.5, 0) == "2");  // round half to even, as printf
  CHECK(fmtSig(0.01234, 3) == "0.0123");
  CHECK(fmtSig(2.0, 10) == "2");
  CHECK(fmtSig(1.0 / 3.0, 10) == "0.3333333333");
  CHECK(fmtMm(0.00125, 2) == fmtFixed(0.00125 * 1e3, 2));
  CHECK(fmtMm(0.68e-3, 2) == "0.68");
}

TEST_CASE("shortest text reads back as the same double", "[core]") {
  CHECK(fmtShortest(0.1) == "0.1");
  CHECK(fmtShortest(2.0) == "2");
  CHECK(fmtShortest(-1e-300) == "-1e-300");
  for (double x : {1.0 / 3.0, 0.069, 3.82e-4, 2.54, -123456.789e10, 5e-324}) {
    const std::string s = fmtShortest(x);
    double y = 0.0;
    std::from_chars(s.data(), s.data() + s.size(), y);
    CHECK(y == x);
    CHECK(s.size() <= fmt("%.17g", x).size());
  }
}

TEST_CASE("trimmed decimals drop trailing zeros and the sign of zero", "[core]") {
  CHECK(fmtTrimmed(12.5, 2) == "12.5");
  CHECK(fmtTrimmed(3.0, 2) == "3");
  CHECK(fmtTrimmed(0.125, 2) == "0.12");
  CHECK(fmtTrimmed(-0.001, 2) == "0");
  CHECK(fmtTrimmed(100.0, 0) == "100");  // no point: zeros of the integer part stay
  CHECK(fmtTrimmed(-4.20, 2) == "-4.2");
}
