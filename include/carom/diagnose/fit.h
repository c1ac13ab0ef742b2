// Fitting physics to measurements: shared physics parameters (baseline and of the laws that are
// on) over one or many shots, each shot with its own initial state (the strike and the clock
// offset, fitInitialState).
//
// Method. Every shot first gets its initial state under the starting physics. Then:
//  - global search: Nelder-Mead over the physics parameters from several starts (the current
//    values and points spread over the box), with the initial states held; it is derivative-free
//    and steps over the jumps that events create (a grazing contact appearing or not);
//  - local refinement: Levenberg-Marquardt over physics and every shot's initial state jointly
//    (one shot directly; several shots with each shot's strike block eliminated by its Schur
//    complement, a Cauchy loss per shot so that a strike in a wrong basin does not steer the
//    shared physics: fit_joint.cpp);
//  - several shots: at the end every strike is refitted from scratch as thoroughly as a fit of
//    the strikes alone, kept where better, and the joint refinement runs once more;
//  - profile (one or two parameters): a grid with every strike refitted from scratch at each
//    point, then the joint fit from the best point;
//  - the result is the best of these and the start, each scored on all the data: a fit is
//    never worse than where it started;
//  - uncertainty: the Gauss-Newton covariance s^2 (J^T J)^-1 of the joint problem, with
//    s^2 = RSS / (N - p), scaled by (1 + rho) / (1 - rho) for the lag-1 autocorrelation rho of
//    the residuals (with model error the residuals are smooth curves, not independent noise);
//    a parameter on a bound or that did not move from its start is flagged;
//  - a profiled parameter that ends on a point the profile evaluated, the refinement from there
//    having not moved it (the residuals of long chaotic shots are not smooth on the scale of its
//    steps), is flagged "on_grid" and takes its standard error from the profile's curvature; so
//    does any profiled parameter whose profile is clearly wider than the local Jacobian says.
// Every choice is made by the model (exact or general evolver) and by counts, never by the
// clock: the same input gives the same result on any machine (tuning.h).
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "carom/diagnose/fit_initial.h"
#include "carom/measure/track.h"
#include "carom/physics/model.h"
#include "carom/physics/state.h"

namespace carom {

// A free physics parameter: a baseline one (law empty) or one of an enabled law's.
struct FreeParam {
  std::string name;  // as reported: "mu_cloth", "slope_y", or "law.param" when ambiguous
  std::string law;   // label of the enabled law, "" for a baseline parameter
  int index = -1;    // parameter index in the law
  std::string unit;
  double lo = 0.0, hi = 0.0;
};

// Resolves names ("mu_cloth", "slope_y", "table_slope.slope_y", or a law name meaning all its
// parameters) against a model. A parameter of a registered law that is not on turns that law on
// with its defaults. Throws InputError (with `what`) for an unknown name.
std::vector<FreeParam> resolveFreeParams(Model& model, const std::vector<std::string>& names,
                                         const std::string& what = "--params");

// The documented default set: mu_cloth, M_R, M_z, e_ball, plus every parameter of every law the
// scene turns on (docs/diagnosis.md).
std::vector<std::string> defaultFreeParams(const Model& model);

double getParam(const Model& model, const FreeParam& p);
void setParam(Model& model, const FreeParam& p, double value);

// One shot to fit: its model (the physics is shared: every case gets the same parameter values),
// the state before the strike and what was measured.
struct FitCase {
  std::string name;
  Model model;
  State before;
  Measurement measured;
  int ball = -1;  // struck ball, -1: the first that moves in the data
};

struct FitOptions {
  int starts = 3;           // starts of the global search
  int globalEvals = 120;    // Nelder-Mead evaluations per start
  int rounds = 2;           // alternations (several shots)
  bool progress = false;    // one line per stage on stderr
  bool holdStrike = false;  // keep each shot's strike as given (only the clock offset is free)
  bool profile = true;      // 1-2 parameters: a grid with every strike refitted at each point
  bool refine = true;       // Levenberg-Marquardt refinement in every window (false: only the global
                            // search and the profile choose, as when the refinement rejects every step)
  int jobs = 1;             // shots simulated and fitted on this many threads (the result is the same for any)
  // How the profile judges each grid point: every strike fitted from scratch (the default), or
  // refined from the current ones by Levenberg-Marquardt (about ten times fewer simulations;
  // over many shots one strike's basin matters little) on the general evolver only (motion
  // effects, where each simulation costs most) or on both.
  enum class ProfileStrikes { FromScratch, RefineOnMotion, Refine };
  // The parameters the profile runs over (indices into the free parameters, one or two; empty:
  // all of them when there are one or two). The others stay at their values on the grid and are
  // refitted jointly after it: a set's new member is profiled when the whole set is too large.
  std::vector<int> profileOnly;
  ProfileStrikes profileStrikes = ProfileStrikes::FromScratch;
  // several shots with free physics: at the end every strike is fitted from scratch as
  // thoroughly as a fit of the strikes alone and kept where better, then physics and strikes are
  // refined jointly once more (false: skip it, as screening fits that only rank may)
  bool polish = true;
  // many shots (at least twice FitTuning::subsetShots) with free physics: the physics is first
  // fitted on a few disjoint subsets of the shots, and the windowed search starts from the best
  // of those (false: from the start values; subsets are fitted without it)
  bool subsetStarts = true;
  // one shot with a free strike: the global search refits the strike at every physics it tries
  // (a few Levenberg-Marquardt iterations, fit_search.cpp), so that a far start does not leave it
  // in a valley the start's strike made. `carom fit` and the Python fit turn it on; the
  // diagnosis's candidate fits start at their laws' defaults and leave it off (it about doubles
  // their simulations)
  bool refitStrikeInSearch = false;
  InitialFitOptions initial;
};

// What a fitted value's standard error means.
enum class ParamStatus {
  Free,     // inside its bounds and moved from its start: the standard error is a real one
  AtBound,  // ended on a bound: the optimum may lie beyond it, the standard error says nothing
  Unmoved,  // did not move from its start: the data did not constrain it (or the fit stalled)
  OnGrid,   // ended on a point the profile evaluated and the refinement from it did not move it:
            // the value is only as good as the grid, the standard error is the profile's
};
const char* paramStatusName(ParamStatus s);  // "free", "at_bound", "unmoved", "on_grid"

struct CaseFit {
  std::string name;
  InitialFit initial;                                    // final strike, offset, state
  double rmse = 0.0;                                     // all balls, m
  std::vector<std::pair<std::string, double>> ballRmse;  // per measured ball, m
  int samples = 0;
};

struct FitResult {
  std::vector<FreeParam> params;
  Eigen::VectorXd value, stdErr;  // per parameter; stdErr is the one to report (see below)
  // per parameter, the two estimates stdErr is chosen from (same unit as the value; NaN where
  // there is none): the Gauss-Newton one of the local Jacobian, and the profile's (the half-width
  // where the scaled chi-square of the profile's parabola rises by 1; profiled parameters only;
  // for an OnGrid value with the grid point's offset from the parabola's minimum in quadrature).
  // stdErr is the profile's for an OnGrid parameter and where it exceeds the Jacobian's by
  // FitTuning::profileSeFactor, the Jacobian's otherwise.
  Eigen::VectorXd stdErrJacobian, stdErrProfile;
  // per parameter, over FitTuning::minShotsForShotErrors shots and more: the shot-resampling
  // error, the linearised delete-one-shot jackknife S^-1 (sum_c g_c g_c^T) S^-1 n/(n-1) with g_c
  // each shot's score with its strike eliminated (NaN with fewer shots). It sees the scatter of
  // the physics from shot to shot, whatever its cause; stdErr is then the largest of it and the
  // others, and its 95 % interval uses Student's t with shotsDof degrees of freedom.
  Eigen::VectorXd stdErrShots;
  int shotsDof = 0;
  // per parameter, several shots: how precisely the joint refinement located the minimum, added
  // to stdErr in quadrature (NaN: one shot). It is the larger of the refinement's
  // finite-difference step (FitTuning::jointRelStep of the validity range) and the step that
  // remains to the minimum of the fit's own objective (each shot's Cauchy weight, its strike
  // eliminated) as the local quadratic model puts it, remainingStep: on long chaotic shots the
  // refinement stops a few finite-difference steps from the minimum, every smaller step rejected.
  Eigen::VectorXd stdErrResolution;
  Eigen::VectorXd remainingStep;  // the Gauss-Newton step from the fitted value to that minimum
  // half-width of the stated 95 % interval of parameter k: t(0.975, shotsDof) stdErr[k] where
  // the shot-resampling error exists, 1.96 stdErr[k] otherwise
  double halfWidth95(int k) const;
  Eigen::MatrixXd corr;  // correlations of the parameters
  double rmse = 0.0;     // all shots, balls and samples, m
  double rss = 0.0;      // sum of squared residuals (x and y), m^2
  int residuals = 0;     // number of residuals (2 per sample)
  int dof = 0;           // free numbers in the fit (physics + 5 per shot)
  std::vector<CaseFit> cases;
  int evals = 0;                    // simulations run
  double seconds = 0.0;             // wall time (reported, never used for a decision)
  bool profiled = false;            // the profile grid ran (its start strikes did not matter)
  Eigen::VectorXd start;            // per parameter: the value the fit started from
  std::vector<ParamStatus> status;  // per parameter
  double rho = 0.0;                 // lag-1 autocorrelation of the residuals (0..maxRho)
  double seScale = 1.0;             // factor applied to the Gauss-Newton standard errors
  double noiseFloor = 0.0;          // noise floor of the data (2-D RMS, sample-weighted), m
  bool modelError = false;          // RMSE above FitTuning::modelErrorFloors noise floors
  double startRmse = 0.0;           // RMSE at the start (strikes and physics as given), m
  // BIC of the fit: N ln(RSS / N) + k ln N with N residuals and k free numbers
  double bic() const;
  // the number of independent residuals: N (1 - rho) / (1 + rho), or fewer when the measurement
  // error itself is time-correlated: N / noiseCorrelation, noiseCorrelation the integrated
  // autocorrelation time of the error in samples (CorrelatedError::correlationSamples in
  // noise.h; 1: white noise), whichever is smaller
  double effectiveResiduals(double noiseCorrelation = 1.0) const;
};

// Evidence for `fit` against `reference` (nested or not) as a fall of an effective BIC:
// N_eff ln(RSS_fit / RSS_ref) + (k_fit - k_ref) ln N_eff, with N_eff the fit's number of
// independent residuals (both fits over the same data; effectiveResiduals(noiseCorrelation)).
// < 0 favours `fit`.
double deltaBicEffective(const FitResult& fit, const FitResult& reference, double noiseCorrelation = 1.0);

// Fits `params` (which may be empty: initial states only). The cases' models get the fitted
// values. Initial states are fitted from scratch unless `initial` gives them (one per case).
FitResult fitPhysics(std::vector<FitCase>& cases, const std::vector<FreeParam>& params, const FitOptions& opt = {},
                     const std::vector<InitialFit>* initial = nullptr);

}  // namespace carom
