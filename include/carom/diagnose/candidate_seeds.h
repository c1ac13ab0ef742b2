// Start points of a candidate's fit read from the data, and a local law's reading as a place.
//
// A global effect (a slope, a cloth coefficient) is fitted well from its default: every part of
// every track feels it. A local one (a law with LocalBed, law.h: bed_dip) acts only where the
// balls pass near its centre, and a fit started at the table's centre stays in the nearest local
// minimum. So its fit also starts where the data point to it (candidateStarts):
//  - at each hotspot of the shots' pooled rolling runs (carom empirical's matched filter,
//    motionField): the centre, the width of the kernel, the depth of the dip giving the pull;
//  - where a baseline's simulation first leaves the data (a ball's error leaving the noise): the
//    measured place, and one dip width back along the track (the pull came before the error
//    showed), as a dip and as a bump of a typical depth.
// The caller fits from each start and keeps the best (diagnose_rank.cpp, dataset_diagnosis.cpp).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "carom/core/vec.h"
#include "carom/diagnose/fit.h"
#include "carom/physics/model.h"

namespace carom {

// A place on the table where the data show something local.
struct LocalHint {
  Vec2 c = Vec2::Zero();  // centre, m
  double sigma = 0.0;     // width, m
  double depth = 0.0;     // depth of the dip there (< 0: a bump), m
  double z = 0.0;         // the hotspot's evidence (its z score), 0 for a localisation place
  std::string from;       // "hotspot" or "localisation"
};

// What the data say about where a local candidate should start.
struct CandidateHints {
  std::vector<LocalHint> local;  // hotspots (strongest first), then localisation places
  int rollingRuns = 0;           // rolling runs the hotspot search pooled
};

// The hints of `cases` (their models: the physics the baseline was fitted under): the hotspots of
// their pooled rolling runs, and, when `baseline` gives their fitted initial states (one per case,
// in order) and `floor` the noise floor (m), the places where that baseline first leaves the data.
CandidateHints hintsFromData(const std::vector<FitCase>& cases, const std::vector<InitialFit>* baseline = nullptr,
                             double floor = 0.0);

// Adds a localisation place at `p` (a dip and a bump there, of the width real beds show) named
// `from`; false, and nothing added, when a hint already sits within 2 cm of it.
bool addPlace(CandidateHints& h, const Vec2& p, const std::string& from);

// Whether `candidate` has starts of its own (a local law): the ladder then starts it from them.
bool seededCandidate(const std::string& candidate);

// Models to start the fit of `candidate` from, besides `start` itself: `start` (in which the
// candidate is on) with the candidate's parameters at each hint, within their bounds. Empty for a
// candidate without starts of its own.
std::vector<Model> candidateStarts(const Model& start, const std::string& candidate, const CandidateHints& hints);

// `cases` (their models with `candidate` on at its starting values, `params` resolved on them)
// fitted from each of the candidate's starts as well: every start screened by the error it gives
// with the strikes `strikes` held (one simulation per case), the best `fits` fitted fully with
// `opt`; the best of those and `best` (the fit from the starting values) is returned and the
// cases get its models. `evals` counts the simulations.
FitResult fitFromStarts(std::vector<FitCase>& cases, const std::vector<FreeParam>& params, const FitOptions& opt,
                        const std::vector<InitialFit>& strikes, const std::string& candidate,
                        const CandidateHints& hints, FitResult best, int& evals, size_t fits = 2);

// A local law of a verdict, read as a place: "a local dip near (x, y) m, depth D mm".
struct LocalEffect {
  std::string law;         // label of the law (bed_dip)
  bool dip = true;         // a dip (depth > 0) or a bump
  double x = 0.0, y = 0.0; // centre, m
  double depth = 0.0;      // |depth|, m
  double sigma = 0.0;      // width, m
  double xErr = NAN, yErr = NAN, depthErr = NAN;  // standard errors of the fit (NaN: none), m
  std::string sentence;    // the reading in words
};

// The local laws among `chosen` as `model` holds them (errors from `fit` where it has them).
std::vector<LocalEffect> localEffects(const Model& model, const std::vector<std::string>& chosen,
                                      const FitResult* fit = nullptr);

// For report.json: per effect {law, kind ("dip" or "bump"), x_m, y_m, depth_m, sigma_m, and the
// standard errors x_stderr_m, y_stderr_m, depth_stderr_m (null: none), sentence}.
nlohmann::json localEffectsJson(const std::vector<LocalEffect>& effects);
// For report.md: one line per effect, the sentence with the fit's errors.
std::string localEffectsMarkdown(const std::vector<LocalEffect>& effects);

}  // namespace carom
