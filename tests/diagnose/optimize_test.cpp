// Nelder-Mead and Levenberg-Marquardt on problems with known minima: Rosenbrock's valley in a
// box, an optimum on the box's boundary, and least squares that the model fits exactly.
#include <catch2/catch.hpp>

#include <cmath>
#include <initializer_list>
#include <utility>
#include <vector>

#include "carom/diagnose/optimize.h"

using namespace carom;

namespace {
Box box(VecX lo, VecX hi) { return Box{std::move(lo), std::move(hi)}; }

VecX vec(std::initializer_list<double> v) {
  VecX x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double a : v) x[i++] = a;
  return x;
}

// Rosenbrock: minimum 0 at (1, 1), at the end of a curved narrow valley
double rosenbrock(const VecX& x) { return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2); }
}  // namespace

TEST_CASE("optimize: Nelder-Mead follows Rosenbrock's valley to (1, 1)", "[diagnose][optimize]") {
  NelderMeadOptions opt;
  opt.maxEvals = 5000;
  opt.xTol = 1e-9;
  opt.fTol = 1e-14;
  OptimizeResult r = nelderMead(rosenbrock, vec({-1.2, 1.0}), box(vec({-2, -2}), vec({2, 2})), opt);
  CHECK(r.x[0] == Approx(1.0).margin(1e-4));
  CHECK(r.x[1] == Approx(1.0).margin(1e-4));
  CHECK(r.f < 1e-8);
  CHECK(r.evals <= opt.maxEvals);
  // every point it returns lies in the box, also from a start outside it
  r = nelderMead(rosenbrock, vec({5.0, -7.0}), box(vec({-2, -2}), vec({2, 2})), opt);
  CHECK((r.x.array() >= -2.0).all());
  CHECK((r.x.array() <= 2.0).all());
  CHECK(r.x[0] == Approx(1.0).margin(1e-3));
}

TEST_CASE("optimize: Nelder-Mead multi-start keeps the best start", "[diagnose][optimize]") {
  // two wells, (x - 1)^2 (x + 1)^2 + 0.1 (x - 1)^2: the deeper at x = 1 (f = 0)
  auto f = [](const VecX& x) {
    const double a = x[0];
    return (a - 1) * (a - 1) * (a + 1) * (a + 1) + 0.1 * (a - 1) * (a - 1);
  };
  OptimizeResult r = nelderMeadMultiStart(f, {vec({-1.0}), vec({1.5})}, box(vec({-3}), vec({3})));
  CHECK(r.x[0] == Approx(1.0).margin(1e-4));
  CHECK(r.f < 1e-8);
}

TEST_CASE("optimize: an optimum on the boundary is found at the active bound", "[diagnose][optimize]") {
  // (x - 3)^2 + (y + 1)^2 in [0, 2] x [0, 2]: the unconstrained minimum (3, -1) lies outside,
  // the constrained one at the corner (2, 0) with f = 2
  const Box b = box(vec({0, 0}), vec({2, 2}));
  auto f = [](const VecX& x) { return std::pow(x[0] - 3.0, 2) + std::pow(x[1] + 1.0, 2); };
  OptimizeResult nm = nelderMead(f, vec({1.0, 1.0}), b);
  CHECK(nm.x[0] == Approx(2.0).margin(1e-5));
  CHECK(nm.x[1] == Approx(0.0).margin(1e-5));
  CHECK(nm.f == Approx(2.0).margin(1e-8));

  auto r = [](const VecX& x, VecX& out) {
    out.resize(2);
    out << x[0] - 3.0, x[1] + 1.0;
  };
  OptimizeResult lm = levenbergMarquardt(r, vec({1.0, 1.0}), b);
  CHECK(lm.x[0] == Approx(2.0).margin(1e-9));
  CHECK(lm.x[1] == Approx(0.0).margin(1e-9));
  CHECK(lm.f == Approx(2.0).margin(1e-9));
  // only one bound active: (x - 1)^2 + (y + 1)^2 gives (1, 0)
  auto r1 = [](const VecX& x, VecX& out) {
    out.resize(2);
    out << x[0] - 1.0, x[1] + 1.0;
  };
  lm = levenbergMarquardt(r1, vec({0.2, 1.5}), b);
  CHECK(lm.x[0] == Approx(1.0).margin(1e-7));
  CHECK(lm.x[1] == Approx(0.0).margin(1e-9));
}

TEST_CASE("optimize: Levenberg-Marquardt solves exactly-solvable least squares", "[diagnose][optimize]") {
  // a straight line through exact data: y = 0.5 - 2 t recovered exactly, residual 0
  const std::vector<double> ts{0.0, 0.25, 0.5, 0.75, 1.0, 1.5};
  auto line = [&](const VecX& x, VecX& out) {
    out.resize(Eigen::Index(ts.size()));
    for (size_t i = 0; i < ts.size(); ++i) out[Eigen::Index(i)] = x[0] + x[1] * ts[i] - (0.5 - 2.0 * ts[i]);
  };
  OptimizeResult r = levenbergMarquardt(line, vec({0.0, 0.0}), box(vec({-5, -5}), vec({5, 5})));
  CHECK(r.x[0] == Approx(0.5).margin(1e-7));
  CHECK(r.x[1] == Approx(-2.0).margin(1e-7));
  CHECK(r.f < 1e-14);

  // a decaying speed v(t) = A exp(-k t) (a ball under viscous drag), A = 2 m/s, k = 0.7 1/s
  auto decay = [&](const VecX& x, VecX& out) {
    out.resize(Eigen::Index(ts.size()));
    for (size_t i = 0; i < ts.size(); ++i)
      out[Eigen::Index(i)] = x[0] * std::exp(-x[1] * ts[i]) - 2.0 * std::exp(-0.7 * ts[i]);
  };
  r = levenbergMarquardt(decay, vec({1.0, 0.2}), box(vec({0, 0}), vec({10, 5})));
  CHECK(r.x[0] == Approx(2.0).margin(1e-6));
  CHECK(r.x[1] == Approx(0.7).margin(1e-6));
  CHECK(r.f < 1e-12);
}
