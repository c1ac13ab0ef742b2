// Bounded derivative-free minimisation: Nelder-Mead with restarts, multi-start, and a
// Levenberg-Marquardt refinement for least-squares problems. Reusable by every fit in carom
// (initial state of a shot, physics parameters over many shots).
//
// Nelder-Mead (adaptive coefficients of Gao & Han 2012 for n > 2) keeps every vertex inside the
// box by projection; a run ends when the simplex has shrunk below xTol of the box in every
// coordinate and the values at its vertices agree to fTol, or after maxEvals evaluations. A
// collapsed simplex is a known failure mode (it can stop off a minimum), so each run restarts
// from its best point with a fresh simplex until a restart no longer improves f. Simulations
// make objectives piecewise smooth with jumps where an event appears or vanishes: Nelder-Mead
// copes, Levenberg-Marquardt only refines a point that is already in the right basin.
//
// Levenberg-Marquardt minimises |r(x)|^2 with a forward-difference Jacobian (step relStep of
// the box range per coordinate, taken inwards at a bound) and projected steps; the damping
// falls after a successful step and rises after a failed one.
#pragma once
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace carom {

using VecX = Eigen::VectorXd;

// Box constraints lo <= x <= hi (same size, lo < hi in every coordinate).
struct Box {
  VecX lo, hi;
  int size() const { return int(lo.size()); }
  VecX clamp(const VecX& x) const { return x.cwiseMax(lo).cwiseMin(hi); }
  VecX range() const { return hi - lo; }
};

// f(x) to minimise; may return +inf (or NaN, read as +inf) for an infeasible x.
using Objective = std::function<double(const VecX& x)>;
// residual vector r(x) (the callee sizes r; the size must not change between calls).
using Residuals = std::function<void(const VecX& x, VecX& r)>;

struct OptimizeResult {
  VecX x;                  // best point found (inside the box)
  double f = 0.0;          // objective there (|r|^2 for least squares)
  int evals = 0;           // objective (or residual) evaluations
  int restarts = 0;        // Nelder-Mead restarts used
  bool converged = false;  // stopped on the tolerances rather than the evaluation cap
};

struct NelderMeadOptions {
  int maxEvals = 2000;       // evaluation cap over all restarts
  double initialStep = 0.1;  // initial simplex edge, fraction of each box range
  double xTol = 1e-6;        // simplex size tolerance, fraction of each box range
  double fTol = 1e-10;       // value spread tolerance, relative to |f| + 1e-300
  int maxRestarts = 3;       // restarts after the first run
};

// Minimises f from x0 (clamped into the box).
OptimizeResult nelderMead(const Objective& f, const VecX& x0, const Box& box, const NelderMeadOptions& opt = {});

// Runs nelderMead from every start (each with opt.maxEvals) and returns the best result; evals
// is the total.
OptimizeResult nelderMeadMultiStart(const Objective& f, const std::vector<VecX>& starts, const Box& box,
                                    const NelderMeadOptions& opt = {});

struct LevenbergMarquardtOptions {
  int maxIterations = 30;
  int maxEvals = 1000;    // residual evaluations, Jacobian columns included
  double relStep = 1e-5;  // finite-difference step, fraction of each box range
  double lambda0 = 1e-3;  // initial damping (relative to the diagonal of J^T J)
  double fTol = 1e-10;    // stop when a step lowers |r|^2 by less than this fraction
  double xTol = 1e-9;     // stop when the step is below this fraction of each range
};

// Minimises |r(x)|^2 from x0 (clamped into the box).
OptimizeResult levenbergMarquardt(const Residuals& r, const VecX& x0, const Box& box,
                                  const LevenbergMarquardtOptions& opt = {});

}  // namespace carom
