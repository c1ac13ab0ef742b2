// Polynomial roots on an interval: polynomials built from known roots, so every expected value
// is exact; double roots, tangency, vanishing leading coefficients, roots near zero, scale.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "carom/physics/roots.h"

using namespace carom;

namespace {
// coefficients (lowest first) of scale * prod (t - r_k)
std::vector<double> fromRoots(const std::vector<double>& roots, double scale = 1.0) {
  std::vector<double> c{scale};
  for (double r : roots) {
    std::vector<double> n(c.size() + 1, 0.0);
    for (size_t k = 0; k < c.size(); ++k) {
      n[k + 1] += c[k];
      n[k] -= r * c[k];
    }
    c = n;
  }
  return c;
}

std::vector<double> rootsIn(const std::vector<double>& c, double a, double b) {
  double r[4];
  const int n = polyRootsIn(c.data(), int(c.size()) - 1, a, b, r);
  return std::vector<double>(r, r + n);
}
}  // namespace

TEST_CASE("roots: polyEval is Horner's rule", "[physics][roots]") {
  const double c[] = {1.0, -2.0, 0.5, 3.0, -1.0};  // 1 - 2t + t^2/2 + 3t^3 - t^4
  for (double t : {-1.5, 0.0, 0.25, 2.0})
    CHECK(polyEval(c, 4, t) == Approx(1 - 2 * t + 0.5 * t * t + 3 * t * t * t - t * t * t * t));
}

TEST_CASE("roots: simple roots of a quadratic, cubic and quartic", "[physics][roots]") {
  const std::vector<std::vector<double>> cases = {
      {1.0, 3.0}, {-0.5, 1.0, 2.5}, {0.5, 1.0, 1.5, 2.0}, {-3.0, -1.0, 0.2, 4.0}};
  for (const auto& roots : cases) {
    auto got = rootsIn(fromRoots(roots), -5.0, 5.0);
    REQUIRE(got.size() == roots.size());
    for (size_t k = 0; k < roots.size(); ++k) CHECK(got[k] == Approx(roots[k]).margin(1e-12));
  }
  // only the roots inside [a, b], ascending
  auto got = rootsIn(fromRoots({0.5, 1.0, 1.5, 2.0}), 0.9, 1.6);
  REQUIRE(got.size() == 2);
  CHECK(got[0] == Approx(1.0).margin(1e-12));
  CHECK(got[1] == Approx(1.5).margin(1e-12));
  // no real root at all: t^2 + 1, t^4 + 1
  CHECK(rootsIn({1.0, 0.0, 1.0}, -10.0, 10.0).empty());
  CHECK(rootsIn({1.0, 0.0, 0.0, 0.0, 1.0}, -10.0, 10.0).empty());
}

TEST_CASE("roots: double roots are found once", "[physics][roots]") {
  // (t - 2)^2: touches zero at 2
  auto got = rootsIn(fromRoots({2.0, 2.0}), 0.0, 5.0);
  REQUIRE(got.size() == 1);
  CHECK(got[0] == Approx(2.0).margin(1e-7));
  // (t - 1)^2 (t - 3)^2: the quartic of two balls rolling side by side that touch twice
  got = rootsIn(fromRoots({1.0, 1.0, 3.0, 3.0}), 0.0, 5.0);
  REQUIRE(got.size() == 2);
  CHECK(got[0] == Approx(1.0).margin(1e-7));
  CHECK(got[1] == Approx(3.0).margin(1e-7));
  // a double root beside a simple one: (t - 0.5)^2 (t - 2)
  got = rootsIn(fromRoots({0.5, 0.5, 2.0}), 0.0, 5.0);
  REQUIRE(got.size() == 2);
  CHECK(got[0] == Approx(0.5).margin(1e-7));
  CHECK(got[1] == Approx(2.0).margin(1e-12));
}

TEST_CASE("roots: vanishing leading coefficients lower the degree", "[physics][roots]") {
  // a quartic slot holding a quadratic (equal accelerations), a linear and a constant
  auto got = rootsIn({3.0, -4.0, 1.0, 0.0, 0.0}, 0.0, 5.0);
  REQUIRE(got.size() == 2);
  CHECK(got[0] == Approx(1.0).margin(1e-12));
  CHECK(got[1] == Approx(3.0).margin(1e-12));
  got = rootsIn({-1.5, 1.0, 0.0, 0.0, 0.0}, 0.0, 5.0);
  REQUIRE(got.size() == 1);
  CHECK(got[0] == Approx(1.5).margin(1e-12));
  CHECK(rootsIn({2.0, 0.0, 0.0, 0.0, 0.0}, 0.0, 5.0).empty());
  // a tiny but non-zero leading term still counts: 1e-12 t^2 - 1 has its root at 1e6
  got = rootsIn({-1.0, 0.0, 1e-12}, 0.0, 2e6);
  REQUIRE(got.size() == 1);
  CHECK(got[0] == Approx(1e6).epsilon(1e-12));
}

TEST_CASE("roots: roots near zero and at every scale", "[physics][roots]") {
  // roots 1e-9 and 3e-9 s (two events a few ns apart): told apart, each to the solver's
  // absolute bracket of 4e-16 s below 1 s
  auto got = rootsIn(fromRoots({1e-9, 3e-9}), 0.0, 1.0);
  REQUIRE(got.size() == 2);
  CHECK(got[0] == Approx(1e-9).margin(1e-15));
  CHECK(got[1] == Approx(3e-9).margin(1e-15));
  // a root exactly at the interval's start
  got = rootsIn(fromRoots({0.0, 2.0}), 0.0, 5.0);
  REQUIRE(got.size() == 2);
  CHECK(got[0] == Approx(0.0).margin(1e-15));
  // scaling every coefficient changes no root: 1e-30 and 1e30 times a quartic
  for (double scale : {1e-30, 1e30}) {
    got = rootsIn(fromRoots({0.5, 1.0, 1.5, 2.0}, scale), 0.0, 5.0);
    REQUIRE(got.size() == 4);
    for (size_t k = 0; k < 4; ++k) CHECK(got[k] == Approx(0.5 * double(k + 1)).margin(1e-12));
  }
  // large times: roots at 1e3 and 2e3 s
  got = rootsIn(fromRoots({1e3, 2e3}), 0.0, 1e4);
  REQUIRE(got.size() == 2);
  CHECK(got[0] == Approx(1e3).epsilon(1e-13));
  CHECK(got[1] == Approx(2e3).epsilon(1e-13));
}

TEST_CASE("roots: firstDownCrossing finds the first contact", "[physics][roots]") {
  // p(a) > 0 and a crossing: (t - 1)(t - 3) falls through zero at 1
  auto c = fromRoots({1.0, 3.0});
  CHECK(firstDownCrossing(c.data(), 2, 0.0, 5.0) == Approx(1.0).margin(1e-12));
  // tangency: (t - 2)^2 touches zero at 2 (a grazing contact counts)
  c = fromRoots({2.0, 2.0});
  CHECK(firstDownCrossing(c.data(), 2, 0.0, 5.0) == Approx(2.0).margin(1e-7));
  // no contact: t^2 + 1, and a crossing past b
  const double never[] = {1.0, 0.0, 1.0};
  CHECK(firstDownCrossing(never, 2, 0.0, 5.0) > 5.0);
  c = fromRoots({6.0, 8.0});
  CHECK(firstDownCrossing(c.data(), 2, 0.0, 5.0) > 5.0);
  // in contact at a and falling: a itself
  const double falling[] = {0.0, -1.0};
  CHECK(firstDownCrossing(falling, 1, 0.0, 1.0) == 0.0);
  // in contact at a but separating: t (t - 1) (t - 3) is zero at 0 and rising, so the contact
  // opens; the first down-crossing after that is t = 1
  c = fromRoots({0.0, 1.0, 3.0});
  CHECK(firstDownCrossing(c.data(), 3, 0.0, 5.0) == Approx(1.0).margin(1e-12));
  // the ball-ball quartic: two balls 2R apart closing head-on at 1 m/s from 0.1 m apart,
  // |d + dv t|^2 - (2R)^2 with d = 0.1, dv = -1, R = 0.03: contact at t = 0.1 - 0.06 = 0.04 s
  const double R = 0.03, d = 0.1, dv = -1.0;
  const double q[] = {d * d - 4 * R * R, 2 * d * dv, dv * dv, 0.0, 0.0};
  CHECK(firstDownCrossing(q, 4, 0.0, 1.0) == Approx(0.04).margin(1e-14));
}
