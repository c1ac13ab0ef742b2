// scoreFit() and addFitScores() (fit_scores.h).
#include "carom/diagnose/fit_scores.h"

#include <cmath>
#include <fstream>

#include "carom/diagnose/prediction.h"
#include "carom/diagnose/json_report.h"

namespace carom {

FitScores scoreFit(const std::vector<FitCase>& asGiven, const std::vector<FitCase>& fitted, const FitResult& fit,
                   const std::vector<InitialFit>* held, const FitScoreOptions& opt) {
  FitScores s;
  s.scoreWindow = opt.scoreWindow;
  FitOptions fo = opt.fit;
  fo.progress = false;
  if (!asGiven.empty() && !fit.params.empty()) {
    std::vector<FitCase> base = asGiven;
    const bool useHeld = held && !held->empty();
    s.baselineRmse = fitPhysics(base, {}, fo, useHeld ? held : nullptr).rmse;
  }
  if (opt.predict && fitted.size() > 1) {
    PredictionOptions po;
    po.window = opt.scoreWindow;
    po.jobs = fo.jobs;
    const std::vector<ShotPrediction> pr = predictShots(fitted, po);
    std::vector<double> refit;
    for (size_t i = 0; i < pr.size(); ++i) {
      s.predictCueShot.push_back(pr[i].cue), s.predictAllShot.push_back(pr[i].all);
      double e = i < fit.cases.size() ? fit.cases[i].rmse : NAN;
      if (i < fit.cases.size())
        for (const auto& [id, v] : fit.cases[i].ballRmse)
          if (pr[i].ball >= 0 && id == fitted[i].before.ids[size_t(pr[i].ball)]) e = v;
      refit.push_back(e);
    }
    s.refitCue = quartilesOf(refit);
    s.predictCue = quartilesOf(s.predictCueShot);
    s.predictAll = quartilesOf(s.predictAllShot);
    s.predicted = true;
  }
  return s;
}

void addHeldPhysics(nlohmann::json& j, const std::string& physicsPath) {
  if (physicsPath.empty()) return;
  std::ifstream in(physicsPath);
  const nlohmann::json earlier = nlohmann::json::parse(in, nullptr, false);
  if (!earlier.is_object() || !earlier.contains("params") || !earlier["params"].is_object()) return;
  for (const auto& [name, e] : earlier["params"].items())
    if (!j["params"].contains(name)) {
      j["params"][name] = e;
      j["params"][name]["held"] = true;
    }
}

void addFitScores(nlohmann::json& j, const FitScores& s, const FitResult& fit) {
  using nlohmann::json;
  if (std::isfinite(s.baselineRmse)) {
    j["baseline_rmse_m"] = s.baselineRmse;
    j["worse_than_baseline"] = fit.rmse > s.baselineRmse;
  }
  if (!s.predicted) return;
  auto q = [](const Quartiles& x) {
    return json{{"q1", jsonNumber(x.q1)}, {"median", jsonNumber(x.median)}, {"q3", jsonNumber(x.q3)}};
  };
  json p;
  p["window_s"] = s.scoreWindow;
  p["window"] = s.scoreWindow > 0.0 ? "seconds after the strike" : "through the cue ball's 3rd event";
  p["cue_rmse_m"] = q(s.predictCue);
  p["rmse_m"] = q(s.predictAll);
  p["refit_cue_rmse_m"] = q(s.refitCue);
  p["shots"] = json::object();
  for (size_t i = 0; i < s.predictCueShot.size() && i < fit.cases.size(); ++i)
    p["shots"][fit.cases[i].name] = {{"cue_rmse_m", jsonNumber(s.predictCueShot[i])},
                                     {"rmse_m", jsonNumber(s.predictAllShot[i])}};
  j["prediction"] = p;
}

}  // namespace carom
