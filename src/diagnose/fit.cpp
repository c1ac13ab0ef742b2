// fitPhysics as a list of stages (fit_problem.h): the problem, growing windows of global search
// and refinement, the profile, and the uncertainty; the result is the best of the paths and the
// start, each scored on all the data.
#include "carom/diagnose/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "carom/diagnose/tuning.h"

#include "diagnose/fit_problem.h"

namespace carom {
namespace {
// the 0.975 quantile of Student's t with `dof` degrees of freedom (table to 30, then the
// Cornish-Fisher expansion, within 1e-3 beyond)
double studentT975(int dof) {
  static constexpr double kT[] = {NAN,   12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                  2.201, 2.179,  2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080,
                                  2.074, 2.069,  2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return NAN;
  if (dof <= 30) return kT[dof];
  const double z = 1.959964, n = double(dof);
  return z + (z * z * z + z) / (4.0 * n) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96.0 * n * n);
}
}  // namespace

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

double FitResult::halfWidth95(int k) const {
  if (k < 0 || k >= stdErr.size()) return NAN;
  const bool shots = k < stdErrShots.size() && std::isfinite(stdErrShots[k]) && shotsDof >= 1;
  return (shots ? studentT975(shotsDof) : 1.959964) * stdErr[k];
}

double FitResult::effectiveResiduals(double noiseCorrelation) const {
  const double N = std::max(1, residuals);
  const double fromResiduals = N * (1.0 - rho) / (1.0 + rho);
  // white noise (1) leaves the residuals' own count as it is
  const double n = noiseCorrelation > 1.0 ? std::min(fromResiduals, N / noiseCorrelation) : fromResiduals;
  return std::max(1.0, n);
}

double deltaBicEffective(const FitResult& fit, const FitResult& reference, double noiseCorrelation) {
  const double n = fit.effectiveResiduals(noiseCorrelation);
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

  // the start, scored on all the data
  const fitting::Snapshot atStart = pb.snapshot();
  // many shots: the physics found first on small subsets of them, each fitted jointly from the
  // start (a few shots converge where many, most strikes in wrong basins under the start's
  // physics, do not); the subset physics that, with every strike fitted afresh, explains all the
  // shots best is where the windowed search starts
  const bool subsets =
      opt.subsetStarts && pb.np > 0 && !opt.holdStrike && int(cases.size()) >= 2 * kFitTuning.subsetShots;
  if (subsets) fitting::subsetStarts(pb, cases);
  fitting::searchWindows(pb, false, !subsets);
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
  // several shots: the strikes refitted as thoroughly as a held-physics refit would, then the
  // physics moved with them once more; each kept only where it lowers the error over all data
  if (opt.polish && pb.cs.size() > 1 && pb.np > 0 && !opt.holdStrike) {
    fitting::polishStrikes(pb);
    const fitting::Snapshot polished = pb.snapshot();
    if (polished.rmse < best.rmse) best = polished;
    pb.restore(best);
    fitting::jointRefine(pb, kFitTuning.jointIterationsFull);
    const fitting::Snapshot joint = pb.snapshot();
    if (joint.rmse < best.rmse) best = joint;
    pb.restore(best);
    if (opt.progress) std::fprintf(stderr, "fit: strikes polished: rmse %.2f mm (%d simulations)\n", best.rmse * 1e3, pb.evals.load());
  }
  res.startRmse = atStart.rmse;

  fitting::finish(pb, res);
  res.evals = pb.evals.load();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace carom
