// The problem fitPhysics solves, shared by its stages (fit_search.cpp, fit_profile.cpp,
// fit_uncertainty.cpp): every shot's samples and strike as a point of the joint search, the free
// physics parameters with their validity and search boxes, and the residuals of both.
#pragma once
#include <atomic>
#include <optional>
#include <vector>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit.h"
#include "carom/diagnose/optimize.h"
#include "diagnose/strike_vector.h"

namespace carom::fitting {

// the strike of one shot as a point in the joint search (a StrikeVector of StrikeVector::kDims:
// the elevation is not fitted here)
struct StrikeBox {
  Box box;
  double maxOffset = 0.8;
  int ball = -1;
  double elevationDeg = 0.0;  // kept from the initial fit (not fitted here)
};

StrikeVector strikeVector(const InitialFit& f);
Strike strikeOf(const StrikeBox& sb, const StrikeVector& x);
StrikeBox strikeBoxAround(const InitialFit& f, const InitialFitOptions& o);

struct CaseData {
  FitCase* c = nullptr;
  SampleSet samples;      // the current window's samples
  size_t allSamples = 0;  // samples over the whole measurement
  StrikeBox sb;
  StrikeVector x;     // current strike
  double tEnd = 0.0;  // end of the current window, measurement clock, s
  bool held = false;  // only the clock offset (x.clock()) is free
  // held: the scene's given state (balls' velocities and spins), simulated as it is instead of
  // the strike x describes (InitialFit::stateGiven)
  std::optional<State> given;
};

// where the fit stands: physics and every strike
struct Snapshot {
  double rmse = INFINITY;  // over all the data
  VecX p;
  std::vector<StrikeVector> x;
  std::vector<StrikeBox> sb;
};

// what the profile evaluated: the points and their RSS for the profile's standard errors, the
// best point and where the refinement from it ended for the stall flag (fit_uncertainty.cpp)
struct ProfileRecord {
  std::vector<int> dims;     // the profiled physics parameters (indices), empty: no profile ran
  VecX step;                 // spacing of the first grid, per profiled parameter (dims.size())
  std::vector<VecX> points;  // physics at every evaluated point (np each)
  std::vector<double> rss;   // there, every strike refitted: sum of squared residuals (x and y), m^2
  VecX best;                 // the best point: where the refinement started (np)
  VecX refined;              // where the refinement from it ended (np; empty: it did not run)
};

struct FitProblem {
  FitProblem(std::vector<FitCase>& cases, const std::vector<FreeParam>& params, const FitOptions& opt,
             const std::vector<InitialFit>* initial);

  std::vector<CaseData> cs;
  std::vector<FreeParam> params;
  const FitOptions& opt;
  int np = 0;                 // free physics parameters
  int ns = 0;                 // free strike numbers per shot
  Box pbox;                   // validity bounds of the physics
  Box searchBox;              // plausible range around the start (global search and profile)
  VecX p;                     // current physics
  std::atomic<int> evals{0};  // simulations run (shots are simulated on opt.jobs threads)
  bool motion = false;        // the model runs on the general evolver (motion effects on)
  ProfileRecord profiled;     // filled by profile(), refined by fitPhysics

  // the free part of a strike vector and back
  VecX freeStrike(const CaseData& d, const VecX& x) const;
  StrikeVector fullStrike(const CaseData& d, const VecX& f) const;
  Box freeBox(const CaseData& d) const;

  void setPhysics(const VecX& x);
  // residuals of one shot for a strike vector (the shot's model holds the physics)
  void caseResiduals(const CaseData& d, const StrikeVector& xs, VecX& r);
  // residuals of every shot for physics x, strikes held
  void physicsResiduals(const VecX& x, VecX& r);
  // one shot: physics then its free strike numbers
  void jointResiduals(const VecX& x, VecX& r);
  // each shot's strike refitted with the physics held (Levenberg-Marquardt)
  void refitStrikes(int maxIterations);
  // the data up to `frac` of each shot (1: all of it)
  void setWindow(double frac);
  size_t residualCount() const;

  Snapshot snapshot();  // scored on all the data (leaves the window at 1)
  void restore(const Snapshot& s);
};

// Stages of fitPhysics, in order.
// Growing windows from the current point: global search on the first window (unless
// `wholeOnly` or not `global`: the subset starts were the global search), local refinement in
// every window.
void searchWindows(FitProblem& pb, bool wholeOnly, bool global = true);
// Several shots: physics and every strike refined jointly by Levenberg-Marquardt with each
// shot's strike block eliminated (fit_joint.cpp), a Cauchy loss per shot; at most
// `maxIterations` Jacobians. Returns the robust objective reached (+inf when it could not start).
double jointRefine(FitProblem& pb, int maxIterations);
// The Cauchy loss of the joint refinement: its squared scale from the shots' mean squares
// (FitTuning::jointRobustScale times their median RMS, at least jointMinRms; the non-finite ones
// left out; NaN when none is finite), and a shot's weight under it (IRLS).
double robustScale2(const std::vector<double>& meanSquares);
inline double robustWeight(double meanSquare, double scale2) { return 1.0 / (1.0 + meanSquare / scale2); }
// One or two parameters: the profile grid with every strike refitted from scratch; moves the
// problem to the best grid point. Returns false when it does not apply.
bool profile(FitProblem& pb);
// Physics fitted jointly on FitTuning::subsetGroups disjoint subsets of FitTuning::subsetShots
// shots spread over the cases (each a fitPhysics of its own from the current strikes); each
// result, and the current physics, is scored over every shot with every strike fitted afresh
// (a short fit from scratch, kept where better than the current strike), and the problem moves
// to the best. `cases` are the problem's cases.
void subsetStarts(FitProblem& pb, std::vector<FitCase>& cases);
// The initial fit a shot's current strike vector stands for.
InitialFit initialOf(const CaseData& d);
// Every shot's strike fitted from scratch under the current physics, as thoroughly as a fit of
// the strikes alone (FitTuning::strikeOnlyBasinStarts), kept where it lowers the shot's error:
// the in-sample strikes are then as good as the ones a held-physics refit would find.
void polishStrikes(FitProblem& pb);
// Final residuals, per-shot results and the uncertainty of the parameters.
void finish(FitProblem& pb, FitResult& res);

}  // namespace carom::fitting
