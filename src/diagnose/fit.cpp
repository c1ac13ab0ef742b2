// fitPhysics as a list of stages (fit_problem.h): the problem, growing windows of global search
// and refinement, the profile, and the uncertainty; the result is the best of the paths and the
// start, each scored on all the data.
#include "carom/diagnose/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "diagnose/fit_problem.h"

namespace carom {

const char* paramStatusName(ParamStatus s) {
  switch (s) {
    case ParamStatus::Free: return "free";
    case ParamStatus::AtBound: return "at_bound";
    case ParamStatus::Unmoved: return "unmoved";
    case ParamStatus::OnGrid: return "on_grid";
  }
  return "free";
}

double FitResult::bic() const {
  const double N = std::max(1, residuals);
  return N * std::log(std::max(rss, 1e-300) / N) + double(dof) * std::log(N);
}

double FitResult::effectiveResiduals() const {
  const double N = std::max(1, residuals);
  return std::max(1.0, N * (1.0 - rho) / (1.0 + rho));
}

double deltaBicEffective(const FitResult& fit, const FitResult& reference) {
  const double n = fit.effectiveResiduals();
  return n * std::log(std::max(fit.rss, 1e-300) / std::max(reference.rss, 1e-300)) +
      double(fit.dof - reference.dof) * std::log(n);
}

FitResult fitPhysics(std::vector<FitCase>& cases, const std::vector<FreeParam>& params, const FitOptions& opt,
                     const std::vector<InitialFit>* initial) {
  const auto start = std::chrono::steady_clock::now();  // reported only
  fitting::FitProblem pb(cases, params, opt, initial);
  FitResult res;
  res.params = params;
  res.start = pb.p;

  // the start, scored on all the data; the windowed search from it
  const fitting::Snapshot atStart = pb.snapshot();
  fitting::searchWindows(pb, false);
  fitting::Snapshot best = pb.snapshot();
  if (atStart.rmse < best.rmse) best = atStart;
  // the profile from the start, then the whole data fitted jointly from its best point
  pb.restore(atStart);
  if (fitting::profile(pb)) {
    res.profiled = true;
    fitting::searchWindows(pb, true);
    pb.profiled.refined = pb.p;  // the refinement's end: did it move from the profile's point?
    const fitting::Snapshot fromProfile = pb.snapshot();
    if (fromProfile.rmse < best.rmse) best = fromProfile;
  }
  pb.restore(best);
  res.startRmse = atStart.rmse;

  fitting::finish(pb, res);
  res.evals = pb.evals.load();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace carom
