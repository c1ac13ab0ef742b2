#include "carom/diagnose/optimize.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "carom/core/error.h"

namespace carom {
namespace {
double finiteOrInf(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::infinity(); }

// one Nelder-Mead run from x0 with a simplex of edge `step` (per coordinate), at most `budget`
// evaluations; returns the best vertex
OptimizeResult nelderMeadRun(const Objective& f, const VecX& x0, const Box& box, const VecX& step, int budget,
                             const NelderMeadOptions& opt) {
  const int n = box.size();
  // adaptive coefficients (Gao & Han 2012); the classic ones for n <= 2
  const double alpha = 1.0;
  const double beta = n > 2 ? 1.0 + 2.0 / n : 2.0;
  const double gamma = n > 2 ? 0.75 - 0.5 / n : 0.5;
  const double delta = n > 2 ? 1.0 - 1.0 / n : 0.5;
  const VecX range = box.range();
  int evals = 0;
  auto eval = [&](const VecX& x) {
    ++evals;
    return finiteOrInf(f(x));
  };

  // initial simplex: x0 and one step along each axis (inwards at an upper bound)
  std::vector<VecX> xs(size_t(n + 1), box.clamp(x0));
  std::vector<double> fs(size_t(n + 1));
  fs[0] = eval(xs[0]);
  for (int i = 0; i < n; ++i) {
    VecX x = xs[0];
    x[i] += (x[i] + step[i] > box.hi[i]) ? -step[i] : step[i];
    xs[size_t(i + 1)] = box.clamp(x);
    fs[size_t(i + 1)] = eval(xs[size_t(i + 1)]);
  }
  std::vector<int> order(size_t(n + 1));
  bool converged = false;
  while (evals < budget) {
    for (int i = 0; i <= n; ++i) order[size_t(i)] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return fs[size_t(a)] < fs[size_t(b)]; });
    const int best = order[0], worst = order[size_t(n)], second = order[size_t(n - 1)];
    // convergence: simplex small in every coordinate and values agree
    double size = 0.0;
    for (int i = 0; i <= n; ++i)
      size = std::max(size, ((xs[size_t(i)] - xs[size_t(best)]).cwiseAbs().cwiseQuotient(range)).maxCoeff());
    const double spread = fs[size_t(worst)] - fs[size_t(best)];
    if (size < opt.xTol && (spread <= opt.fTol * (std::abs(fs[size_t(best)]) + 1e-300) || !std::isfinite(spread))) {
      converged = true;
      break;
    }
    if (size < 1e-3 * opt.xTol) {
      converged = true;
      break;
    }  // collapsed on a flat or infinite region
    VecX centroid = VecX::Zero(n);
    for (int i = 0; i < n; ++i) centroid += xs[size_t(order[size_t(i)])] / double(n);
    const VecX xr = box.clamp(centroid + alpha * (centroid - xs[size_t(worst)]));
    const double fr = eval(xr);
    if (fr < fs[size_t(best)]) {
      const VecX xe = box.clamp(centroid + beta * (xr - centroid));
      const double fe = eval(xe);
      if (fe < fr) xs[size_t(worst)] = xe, fs[size_t(worst)] = fe;
      else xs[size_t(worst)] = xr, fs[size_t(worst)] = fr;
      continue;
    }
    if (fr < fs[size_t(second)]) {
      xs[size_t(worst)] = xr, fs[size_t(worst)] = fr;
      continue;
    }
    // contraction (outside when the reflection helped a little, inside otherwise)
    const bool outside = fr < fs[size_t(worst)];
    const VecX xc = outside ? VecX(box.clamp(centroid + gamma * (xr - centroid)))
                            : VecX(box.clamp(centroid - gamma * (centroid - xs[size_t(worst)])));
    const double fc = eval(xc);
    if (fc < (outside ? fr : fs[size_t(worst)])) {
      xs[size_t(worst)] = xc, fs[size_t(worst)] = fc;
      continue;
    }
    // shrink towards the best vertex
    for (int i = 0; i <= n; ++i) {
      if (i == best) continue;
      xs[size_t(i)] = box.clamp(xs[size_t(best)] + delta * (xs[size_t(i)] - xs[size_t(best)]));
      fs[size_t(i)] = eval(xs[size_t(i)]);
      if (evals >= budget) break;
    }
  }
  int best = 0;
  for (int i = 1; i <= n; ++i)
    if (fs[size_t(i)] < fs[size_t(best)]) best = i;
  OptimizeResult r;
  r.x = xs[size_t(best)];
  r.f = fs[size_t(best)];
  r.evals = evals;
  r.converged = converged;
  return r;
}
}  // namespace

OptimizeResult nelderMead(const Objective& f, const VecX& x0, const Box& box, const NelderMeadOptions& opt) {
  CAROM_DEMAND(box.lo.size() == box.hi.size() && box.lo.size() == x0.size() && x0.size() > 0);
  CAROM_DEMAND((box.hi - box.lo).minCoeff() > 0.0);
  const VecX range = box.range();
  OptimizeResult best = nelderMeadRun(f, x0, box, opt.initialStep * range, opt.maxEvals, opt);
  int evals = best.evals;
  // restart from the best point with a fresh, smaller simplex until it stops helping
  double step = opt.initialStep;
  for (int k = 0; k < opt.maxRestarts && evals < opt.maxEvals; ++k) {
    step = std::max(step * 0.5, 10.0 * opt.xTol);
    OptimizeResult r = nelderMeadRun(f, best.x, box, step * range, opt.maxEvals - evals, opt);
    evals += r.evals;
    ++best.restarts;
    const bool improved = r.f < best.f - opt.fTol * (std::abs(best.f) + 1e-300);
    if (r.f < best.f) {
      const int restarts = best.restarts;
      best = r;
      best.restarts = restarts;
    }
    if (!improved) break;
  }
  best.evals = evals;
  best.converged = best.converged && evals < opt.maxEvals;
  return best;
}

OptimizeResult nelderMeadMultiStart(const Objective& f, const std::vector<VecX>& starts, const Box& box,
                                    const NelderMeadOptions& opt) {
  CAROM_DEMAND(!starts.empty());
  OptimizeResult best;
  best.f = std::numeric_limits<double>::infinity();
  int evals = 0;
  for (const VecX& s : starts) {
    OptimizeResult r = nelderMead(f, s, box, opt);
    evals += r.evals;
    if (r.f < best.f || best.x.size() == 0) best = r;
  }
  best.evals = evals;
  return best;
}

OptimizeResult levenbergMarquardt(const Residuals& res, const VecX& x0, const Box& box,
                                  const LevenbergMarquardtOptions& opt) {
  CAROM_DEMAND(box.lo.size() == box.hi.size() && box.lo.size() == x0.size() && x0.size() > 0);
  const int n = box.size();
  const VecX range = box.range();
  int evals = 0;
  VecX x = box.clamp(x0), r;
  res(x, r);
  ++evals;
  auto sq = [](const VecX& v) { return v.allFinite() ? v.squaredNorm() : std::numeric_limits<double>::infinity(); };
  double f = sq(r);
  double lambda = opt.lambda0;
  bool converged = false;
  Eigen::MatrixXd J(r.size(), n);
  VecX rt;
  for (int it = 0; it < opt.maxIterations && evals + n + 1 <= opt.maxEvals && std::isfinite(f); ++it) {
    // forward-difference Jacobian, stepping inwards at the upper bound
    for (int j = 0; j < n; ++j) {
      VecX xp = x;
      double h = opt.relStep * range[j];
      if (xp[j] + h > box.hi[j]) h = -h;
      xp[j] += h;
      res(xp, rt);
      ++evals;
      if (rt.size() != r.size()) throw InternalError("levenbergMarquardt: residual size changed");
      J.col(j) = (rt - r) / h;
    }
    const Eigen::MatrixXd A = J.transpose() * J;
    const VecX g = J.transpose() * r;
    bool stepped = false;
    // try damped steps until one lowers f (or the damping is hopeless)
    for (int tries = 0; tries < 8 && evals < opt.maxEvals; ++tries) {
      Eigen::MatrixXd Ad = A;
      for (int j = 0; j < n; ++j) Ad(j, j) += lambda * std::max(A(j, j), 1e-12);
      const VecX dx = Ad.ldlt().solve(-g);
      const VecX xn = box.clamp(x + dx);
      VecX rn;
      res(xn, rn);
      ++evals;
      const double fn = sq(rn);
      if (fn < f) {
        const double gain = (f - fn) / std::max(f, 1e-300);
        const double stepSize = ((xn - x).cwiseAbs().cwiseQuotient(range)).maxCoeff();
        x = xn, r = rn, f = fn;
        lambda = std::max(lambda / 3.0, 1e-12);
        stepped = true;
        if (gain < opt.fTol || stepSize < opt.xTol) converged = true;
        break;
      }
      lambda *= 4.0;
    }
    if (!stepped) {
      converged = true;
      break;
    }
    if (converged) break;
  }
  OptimizeResult out;
  out.x = x;
  out.f = f;
  out.evals = evals;
  out.converged = converged;
  return out;
}

}  // namespace carom
