// Every tuning constant of the fits and the diagnosis, named once, with the reason for its value.
// Nothing here depends on the machine or the clock: the same inputs take the same path and give
// the same numbers everywhere (choices are made by the model and by counts only).
#pragma once
#include <array>

namespace carom {

struct FitTuning {
  // Growing windows (a continuation): billiard trajectories are chaotic, a small error at an
  // early event grows through every later one, so strike and physics are found together on the
  // early part of each shot first. Six steps were enough for every shot of the test suite to
  // follow its basin from 25 % to the whole shot.
  std::array<double, 6> windows = {0.25, 0.4, 0.55, 0.7, 0.85, 1.0};
  // Search box of the global search: 0 to 2.5 times a nonzero start (a real cloth's M_z is near
  // 4e-4 N m while its validity bound is 0.05), 30 % of the bounds either side of a zero start.
  double searchWidthFactor = 1.5;
  double searchZeroShare = 0.3;
  // Spread of the extra starts of the global search, share of the search box per start.
  double startSpread = 0.15;
  // Profile (one or two free parameters): a grid over the search box, every shot's strike
  // refitted from scratch at each point, then rounds of halved spacing around the best point.
  // On the exact evolver a strike fit costs about 300 simulations of ~50 us.
  int profileGrid1 = 9;   // points for one parameter
  int profileGrid2 = 5;   // points per axis for two
  int profileRounds = 4;  // halvings around the best point: 1/16 of a grid step
  int profileStrikeEvals = 300;
  // The same on the general evolver (motion effects): each simulation costs several times
  // more, so a coarser grid with fewer halvings and a shorter strike fit.
  int profileGrid1Motion = 5;
  int profileGrid2Motion = 3;
  int profileRoundsMotion = 3;
  int profileStrikeEvalsMotion = 200;
  // ... or, when asked (FitOptions::profileStrikes, over many shots), Levenberg-Marquardt
  // iterations refining every strike from the current one at each grid point.
  int profileRefineIterations = 5;
  // Each shot's strike box in a fit of the physics, around the strike its initial fit found
  // (strikeBoxAround): the physics moves a strike by little, so the box is narrower than the
  // initial fit's: the speed from strikeBoxSpeedLow times it (at least strikeBoxSpeedFloor, m/s)
  // to strikeBoxSpeedHigh times it plus strikeBoxSpeedSlack (m/s), the aim within strikeBoxAim
  // deg, the clock offset within strikeBoxClock s (a few frames at 50 Hz). A stored strike
  // outside it widens it.
  double strikeBoxSpeedFloor = 0.02, strikeBoxSpeedLow = 0.6, strikeBoxSpeedHigh = 1.5, strikeBoxSpeedSlack = 0.1;
  double strikeBoxAim = 8.0, strikeBoxClock = 0.05;
  // seconds simulated past a window's last sample (its sample times move with the clock offset)
  double simMargin = 0.05;
  // Strike refits with the physics held (FitProblem::refitStrikes): Levenberg-Marquardt
  // iterations in a growing window and on the whole data, between the joint steps of a fit with
  // free physics, and where nothing but the strikes is free (the strikes are the whole problem
  // then, so more); evaluations allowed per iteration (a Jacobian of five numbers and a few trials)
  int strikeRefitIterations = 5, strikeRefitIterationsFull = 8;
  int strikeOnlyIterations = 8, strikeOnlyIterationsFull = 15;
  int strikeRefitEvalsPerIteration = 20;
  // Global search (Nelder-Mead from several starts over the search box, on the first window):
  // first simplex edge and size tolerance, shares of the search box, and one restart (the search
  // box is wide; the refinement that follows makes the value precise)
  double globalStep = 0.1, globalTol = 1e-4;
  int globalRestarts = 1;
  // Flags. A value closer than this share of its range to a bound is "at a bound"; one that
  // moved less than this share from its start "did not move": its standard error says nothing.
  double boundShare = 1e-3;
  double unmovedShare = 1e-7;
  // A profiled value within this share of its range of a point the profile evaluated, and that
  // the refinement from the profile's best point moved by less than it, is "on a grid point":
  // the profile's finest spacing is 1/144 of the search box, an accepted Levenberg-Marquardt
  // step moves far more than a millionth of the range, a rejected one not at all.
  double onGridShare = 1e-6;
  // ... and a value within this share of the profile's finest spacing of a grid point, the
  // refinement having moved it by less, is on the grid too: a tiny accepted step leaves the value
  // as good as the grid and no better (its profile error stands)
  double onGridFinestShare = 0.25;
  // Profile standard errors: a parabola (a quadratic surface for two parameters) is fitted by
  // least squares to the profile's RSS over the points within this many first-grid steps of the
  // best one (every halving round's points and the grid's neighbours: 11 points for one
  // parameter, about 40 for two); where it has no positive curvature the window doubles, up to
  // profileMaxWindow steps (the whole grid). One step is wide enough for the short strike fits'
  // scatter of the RSS to average out and narrow enough for the parabola to be local.
  double profileWindow = 1.0;
  double profileMaxWindow = 8.0;
  // The profile's standard error replaces the Jacobian's of a moved parameter when it is this
  // many times larger: on a smooth problem both measure the same curvature and agree within the
  // scatter the short strike fits give the profile's RSS (tens of per cent); a factor of two and
  // more means the local Jacobian does not see the landscape the profile walked over.
  double profileSeFactor = 2.0;
  // Residual autocorrelation: lag-1 correlation of consecutive residuals of one ball, pooled,
  // clamped to [0, maxRho]. With model error the residuals are smooth curves (rho near 1) and
  // the number of independent residuals is N (1 - rho) / (1 + rho), not N. 0.999 keeps at least
  // one independent residual in 2000 (a 13 s real shot at 50 Hz has about 2000 residuals).
  double maxRho = 0.999;
  // "Model error": the RMSE is above this many noise floors; the report then says that the
  // standard errors are scaled for it.
  double modelErrorFloors = 2.0;
  // Finite-difference steps of the Jacobian for the uncertainty, share of each box range.
  double physicsStep = 1e-4;
  double strikeStep = 1e-5;
  // A fit of the strikes alone (no free physics: `fit --params none`, the held-out shots of a
  // dataset diagnosis) refines this many distinct screened starts in the basin window and this
  // many basin results over the whole shot (InitialFitOptions::basinStarts, windowStarts; 3 and
  // 2 elsewhere). With the physics held the strike is the whole problem, and a long real shot
  // has many basins: on the 121 real shots under their fitted physics, 3/2 gave an all-ball
  // RMSE of 190 mm (cue-ball median 6.7 cm), 6/4 181 mm (6.3), 10/6 164 mm (6.3), 16/10 159 mm
  // (6.4) for 1.27, 1.62 and 2.14 times the simulations; 10/6 is where the gain levels off.
  int strikeOnlyBasinStarts = 10;
  int strikeOnlyWindowStarts = 6;
  // Joint refinement of physics and strikes over several shots (fit_joint.cpp). The Cauchy
  // scale: a shot whose RMS is this many times the median shot's counts about half as much as a
  // typical one per sample, one at ten times about a twentieth (a strike in a wrong basin is
  // typically ten to a hundred times off; spread among shots in the right basin rarely exceeds
  // three). Finite-difference steps as the refinement's (LevenbergMarquardtOptions::relStep);
  // stopping rules as hers; the damping starts and moves as hers (x1/3 after a success, x4
  // after a failure, at most jointMaxTries failures per iteration).
  double jointRobustScale = 3.0;
  double jointRelStep = 1e-5;
  double jointLambda0 = 1e-3;
  double jointFTol = 1e-6;
  double jointXTol = 1e-7;
  int jointMaxTries = 6;
  double jointLambdaDown = 3.0, jointLambdaUp = 4.0, jointLambdaMin = 1e-12;
  // the median shot RMS the Cauchy scale is taken from is at least this, m (shots fitted to the
  // exact solution of noise-free data must not make the scale zero)
  double jointMinRms = 1e-6;
  // Safeguards of the joint step: a floor of the damping at this share of a block's mean
  // curvature (a direction the data hardly see must not take a step across its box), and at most
  // this share of the box for any number in one step (a trust region).
  double jointDampingFloor = 1e-3;
  double jointMaxStep = 0.2;
  int jointIterations = 12;       // Jacobians per window before the whole data
  int jointIterationsFull = 25;   // on the whole data
  // The shot-resampling error needs shots enough to show their scatter: with fewer than this
  // the sum of n outer products has too few terms for a covariance of up to four parameters.
  int minShotsForShotErrors = 6;
  // Subset starts of a fit over many shots (FitOptions::subsetStarts): this many disjoint subsets
  // of this many shots. On 40 tracking-like shots with four shared parameters free, the joint
  // refinement from the start stalled (most strikes fitted under the wrong physics sit in wrong
  // basins and no step lowers the sum) while six of them converged from the same start to the
  // noise floor; three subsets give three chances. Each candidate is judged with every strike
  // refined and fitted afresh on a short budget (the profile's, profileStrikeEvals).
  int subsetShots = 6;
  int subsetGroups = 3;
  int subsetStrikeEvals = 300;
};

struct DiagnoseTuning {
  // "At the noise floor": the RMSE within this many noise floors (the floor is estimated from
  // the data, its own error is about 10-20 % on short tracks).
  double floorFactor = 1.5;
  // A set whose last rung still leaves more than this many noise floors (one shot's RMSE; a
  // dataset's median shot RMSE) is not named as what is missing: the verdict says no candidate
  // explains the error and names the set as the best partial one with its share. "A few" floors:
  // on the validation battery every right verdict ended within 1.3 floors and every verdict
  // whose last rung ended above 2.2 floors was wrong, partial or a false positive (docs/diagnosis.md)
  double partialFloors = 3.0;
  // Decisive evidence: an effect is taken when it lowers the effective BIC by more than this
  // (2 ln of the Bayes factor; above 10 is "very strong" on the Kass-Raftery scale). The
  // validation battery's controls (docs/diagnosis.md) check that shots with nothing hidden stay
  // below it.
  double decisiveEvidence = 10.0;
  // Practical significance: the effect must explain at least this share of the noise floor as
  // RMS (sqrt of the fall of the mean square). A smaller change moves no position by more than
  // the tracking can see, and differences between implementations of the same physics live there.
  double minExplainedFloors = 0.1;
  // Two candidates are confounded when both are decisive and their RMSEs after the fit differ by
  // less than this share (plus a tenth of the floor): the data cannot tell them apart.
  double confoundedGap = 0.05;
  // Search: the best few single candidates are tried in pairs; a forward step screens every
  // decisive single with the current set by a cheap fit (one start, this many Nelder-Mead
  // evaluations, no profile) and fits the best few of them fully.
  int pairCandidates = 3;
  int screenEvals = 40;
  int forwardCandidates = 2;
  // The screen's probes refit the strike alone (the parameter moved, the set held) with this
  // budget of simulations: the short strike fit of the profile (FitTuning::profileStrikeEvals),
  // enough to follow the strike into the basin the moved parameter asks for.
  int screenProbeEvals = 300;
  // A member of a set whose every parameter lies within this many standard errors of its null
  // value (ParamSpec::nullValue; the default where a law states none) did nothing the data can show (two standard errors: the usual 95 % band): the set's fall of
  // the error is then its strike's, and is not taken as evidence for that member.
  double inertErrors = 2.0;
  // Strike profile of the leading candidates: the strike refitted at these relative changes of
  // each parameter (where the event sequence hangs on a parameter, eps or e_ball, the joint fit
  // stops in a neighbouring basin a few per cent off).
  std::array<double, 4> profileSteps = {-0.05, -0.02, 0.02, 0.05};
  int profiledLeaders = 3;
  // The baseline is refitted from the strikes of this many best candidate fits (a basin its own
  // strike fit missed must not be credited to a candidate).
  int baselineRestarts = 2;
  // Dataset diagnosis: every candidate is first fitted on this many shots spread over the
  // dataset (each fit's cost grows with the shots; 16 shots hold thousands of samples, enough
  // for a shared parameter's evidence to show), and only the best few over every shot.
  int datasetScreenShots = 16;
  // The held-out gate (pairedGate): a shot counts as better or worse when its held-out cue-ball
  // RMSE moves by more than this many noise floors (the practical-significance rule above); the
  // rung is taken when more shots get better than worse and the one-sided sign test's p-value is
  // at most gateLevel. With fewer than minGateShots shots the test cannot reach that level
  // (5 shots all better give p = 1/32) and the held-out median must fall instead.
  // Outer folds of the nested validation by default: five (each scored fold a fifth of the
  // shots, each ladder trained on four fifths), fewer where a training fold would keep fewer than
  // two shots per choice fold.
  int outerFolds = 5;
  double gateMarginFloors = 0.1;
  double gateLevel = 0.05;
  int minGateShots = 6;
  // A fit worse than the baseline by more than this share is a failed fit, not a ranking entry.
  double failedFitShare = 1e-6;
};

inline constexpr FitTuning kFitTuning{};
inline constexpr DiagnoseTuning kDiagnoseTuning{};

}  // namespace carom
