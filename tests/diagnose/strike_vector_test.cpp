// StrikeVector: the strike fits' vector by name, and the strike it stands for.
#include <catch2/catch.hpp>

#include "diagnose/fit_problem.h"
#include "diagnose/strike_vector.h"

using namespace carom;

TEST_CASE("StrikeVector names the numbers in the optimisers' order", "[fit][strike]") {
  StrikeVector x(StrikeVector::kDimsWithElevation);
  x << 2.5, 30.0, 0.2, -0.1, 0.7, 12.0;
  CHECK(x.speed() == 2.5);
  CHECK(x.aimDeg() == 30.0);
  CHECK(x.side() == 0.2);
  CHECK(x.height() == -0.1);
  CHECK(x.clock() == 0.7);
  CHECK(x.elevationDeg() == 12.0);
  // writing by name writes the position an optimiser reads
  x.clock() = 0.75;
  x.side() = -0.3;
  CHECK(x[StrikeVector::kClock] == 0.75);
  CHECK(x[2] == -0.3);
}

TEST_CASE("StrikeVector takes an Eigen expression and is a vector to the optimisers", "[fit][strike]") {
  StrikeVector x(StrikeVector::kDims);
  x << 2.0, -45.0, 0.0, 0.3, 1.2;
  const Box box{VecX::Constant(5, -1.0), VecX::Constant(5, 1.0)};
  // a clamped copy (an Eigen expression) assigned back keeps its order and values
  x = box.clamp(x);
  CHECK(x.speed() == 1.0);
  CHECK(x.aimDeg() == -1.0);
  CHECK(x.height() == 0.3);
  CHECK(x.clock() == 1.0);
  const VecX& plain = x;  // what Objective and Residuals receive
  CHECK(plain.size() == StrikeVector::kDims);
  CHECK(plain[StrikeVector::kHeight] == 0.3);
}

TEST_CASE("a physics fit's strike vector round-trips the initial fit's strike", "[fit][strike]") {
  InitialFit f;
  f.ok = true;
  f.ball = 1;
  f.strike.ball = 1;
  f.strike.speed = 3.2;
  f.strike.aimDeg = 123.0;
  f.strike.side = -0.25;
  f.strike.height = 0.4;
  f.strike.elevationDeg = 7.0;
  f.timeOffset = 0.31;
  const StrikeVector x = fitting::strikeVector(f);
  REQUIRE(x.size() == StrikeVector::kDims);
  CHECK(x.speed() == 3.2);
  CHECK(x.aimDeg() == 123.0);
  CHECK(x.side() == -0.25);
  CHECK(x.height() == 0.4);
  CHECK(x.clock() == 0.31);
  const fitting::StrikeBox sb = fitting::strikeBoxAround(f, InitialFitOptions{});
  // the box holds the strike, speed edges on the speed, clock edges on the clock
  for (int k = 0; k < StrikeVector::kDims; ++k) {
    CHECK(sb.box.lo[k] <= x[k]);
    CHECK(sb.box.hi[k] >= x[k]);
  }
  CHECK(sb.box.lo[StrikeVector::kClock] < 0.31);
  CHECK(sb.box.hi[StrikeVector::kClock] < 1.0);
  CHECK(sb.box.hi[StrikeVector::kSpeed] > 3.2);
  const Strike s = fitting::strikeOf(sb, x);
  CHECK(s.ball == 1);
  CHECK(*s.speed == Approx(3.2));
  CHECK(s.aimDeg == Approx(123.0));
  CHECK(s.side == Approx(-0.25));
  CHECK(s.height == Approx(0.4));
  CHECK(s.elevationDeg == Approx(7.0));  // kept from the initial fit, not fitted here
}
