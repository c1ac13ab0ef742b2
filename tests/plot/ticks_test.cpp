// The tick rule: 1-2-5 steps covering the data on a linear axis, decades and their minor ticks
// on a log axis, sane output for degenerate ranges, values <= 0 on a log axis dropped and counted.
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/plot/ticks.h"

using namespace carom::plot;

namespace {
// the step between consecutive major ticks, checked to be constant
double stepOf(const AxisTicks& t) {
  REQUIRE(t.major.size() >= 2);
  const double s = t.major[1] - t.major[0];
  for (size_t i = 1; i < t.major.size(); ++i) CHECK(t.major[i] - t.major[i - 1] == Approx(s));
  return s;
}
// s = m x 10^k with m in {1, 2, 5}
bool oneTwoFive(double s) {
  const double m = s / std::pow(10.0, std::floor(std::log10(s) + 1e-9));
  return std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9;
}
}  // namespace

TEST_CASE("linear ticks are 1-2-5 steps that cover the data", "[plot]") {
  for (auto [lo, hi] :
       {std::pair{0.0, 1.0}, {0.013, 0.087}, {-3.2, 7.9}, {120.0, 4567.0}, {-0.5, -0.1}, {0.0, 300.0}, {1e-6, 3e-6}}) {
    const AxisTicks t = linearTicks(lo, hi);
    const double s = stepOf(t);
    INFO(lo << " .. " << hi << " step " << s);
    CHECK(oneTwoFive(s));
    CHECK(t.lo <= lo);
    CHECK(t.hi >= hi);
    // widened to whole steps, by less than one step at each end
    CHECK(t.lo > lo - s);
    CHECK(t.hi < hi + s);
    CHECK(t.major.front() == Approx(t.lo));
    CHECK(t.major.back() == Approx(t.hi));
    CHECK(t.major.size() >= 3);
    CHECK(t.major.size() <= 7);
    CHECK(t.labels.size() == t.major.size());
  }
  // labels carry the decimals the step needs, the same on every tick; zero is never "-0"
  const AxisTicks t = linearTicks(-1.0, 1.0);
  CHECK(t.labels == std::vector<std::string>{"-1.0", "-0.5", "0.0", "0.5", "1.0"});
  CHECK(linearTicks(-0.1, 0.1).labels.front() == "-0.10");
  CHECK(tickLabel(0.05, 0.05) == "0.05");
  CHECK(tickLabel(1200, 200) == "1200");
  CHECK(tickLabel(-1e-17, 0.1) == "0.0");
  CHECK(tickLabel(-1e-17, 10) == "0");
}

TEST_CASE("linear ticks of degenerate ranges and fixed ends", "[plot]") {
  // one value: a range around it that contains it
  for (double v : {0.0, 5.0, -2.5, 1e-3}) {
    const AxisTicks t = linearTicks(v, v);
    INFO(v);
    CHECK(t.lo < v);
    CHECK(t.hi > v);
    CHECK(t.major.size() >= 2);
  }
  // no data at all
  const AxisTicks none = linearTicks(INFINITY, -INFINITY);
  CHECK(none.lo == 0.0);
  CHECK(none.hi == 1.0);
  // fixed ends are kept exactly; ticks stay inside them
  const AxisTicks f = linearTicks(0.3, 0.7, 0.0, 0.95);
  CHECK(f.lo == 0.0);
  CHECK(f.hi == 0.95);
  CHECK(f.major.back() <= 0.95);
  CHECK(oneTwoFive(stepOf(f)));
}

TEST_CASE("log ticks are decades with minor ticks at 2..9", "[plot]") {
  const AxisTicks t = logTicks(0.3, 240.0);
  CHECK(t.lo == Approx(0.1));
  CHECK(t.hi == Approx(1000.0));
  REQUIRE(t.major.size() == 5);
  for (size_t i = 0; i < t.major.size(); ++i) CHECK(t.major[i] == Approx(std::pow(10.0, double(i) - 1)));
  CHECK(t.labels.front() == "0.1");
  CHECK(t.labels.back() == "1000");
  CHECK(t.minor.size() == 4 * 8);
  CHECK(t.minor.front() == Approx(0.2));
  CHECK(t.minor.back() == Approx(900.0));
  // many decades: labels thinned to at most 8
  const AxisTicks wide = logTicks(1e-9, 1e6);
  CHECK(wide.major.size() <= 8);
  CHECK(wide.major.size() >= 4);
  // inside a decade with fixed ends: 1-2-5 labels, never bare
  const AxisTicks narrow = logTicks(0.3, 0.8, 0.25, 0.9);
  CHECK(narrow.lo == 0.25);
  CHECK(narrow.hi == 0.9);
  REQUIRE(narrow.major.size() == 1);
  CHECK(narrow.major[0] == Approx(0.5));
  // one value: two decades around it
  const AxisTicks one = logTicks(10.0, 10.0);
  CHECK(one.lo < 10.0);
  CHECK(one.hi > 10.0);
}

TEST_CASE("a log axis drops values <= 0 and counts them", "[plot]") {
  Axis a;
  a.scale = AxisScale::Log;
  int dropped = -1;
  const AxisTicks t = axisTicks(a, {-1.0, 0.0, 2.0, 50.0, NAN}, &dropped);
  CHECK(dropped == 2);
  CHECK(t.lo == Approx(1.0));
  CHECK(t.hi == Approx(100.0));
  // nothing positive: the default decade
  const AxisTicks e = axisTicks(a, {-5.0}, &dropped);
  CHECK(dropped == 1);
  CHECK(e.lo == Approx(1.0));
  CHECK(e.hi == Approx(10.0));
  // a linear axis keeps them
  a.scale = AxisScale::Linear;
  axisTicks(a, {-1.0, 0.0, 2.0}, &dropped);
  CHECK(dropped == 0);
}

TEST_CASE("hand-placed ticks are used as given with half a spacing around", "[plot]") {
  Axis a;
  a.ticks = {{0, "baseline"}, {1, "+ table_slope"}, {2, "+ cloth_drag"}};
  const AxisTicks t = axisTicks(a, {0.0, 1.0, 2.0});
  CHECK(t.lo == Approx(-0.5));
  CHECK(t.hi == Approx(2.5));
  REQUIRE(t.labels.size() == 3);
  CHECK(t.labels[1] == "+ table_slope");
}
