#include "carom/report/dataset_diagnosis_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/core/format.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/tuning.h"
#include "carom/diagnose/json_report.h"
#include "carom/report/compare_figures.h"
#include "carom/report/figure_sink.h"

namespace fs = std::filesystem;

namespace carom {
namespace {

using nlohmann::json;

json quartilesJson(const Quartiles& q) {
  return {{"q1_m", jsonNumber(q.q1)}, {"median_m", jsonNumber(q.median)}, {"q3_m", jsonNumber(q.q3)}};
}

std::string rungName(const Rung& r) {
  if (r.laws.empty()) return "baseline";
  std::string s;
  for (const std::string& l : r.laws) s += (s.empty() ? "" : " + ") + l;
  return s;
}

// the cases ordered from the worst final cue-ball RMSE down
std::vector<size_t> worstFirst(const DatasetDiagnosis& d) {
  const Rung& last = d.ladder.back();
  std::vector<size_t> order(last.shots.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return last.shots[a].cue > last.shots[b].cue; });
  return order;
}

}  // namespace

std::string datasetSentence(const DatasetDiagnosis& d) {
  const Verdict& v = d.verdict;
  const Rung& base = d.ladder.front();
  const Rung& last = d.ladder.back();
  char buf[512];
  switch (v.kind) {
    case VerdictKind::NoMissingEffect:
      std::snprintf(buf, sizeof buf,
                    "The baseline is at the noise floor over the %zu shots (RMSE %.2f mm, floor %.2f mm) and no "
                    "candidate passes the evidence threshold.",
                    v.cases, v.baselineRmse * 1e3, v.floor * 1e3);
      break;
    case VerdictKind::Unexplained:
      if (!v.partialSet.empty()) {
        std::snprintf(buf, sizeof buf,
                      "No candidate explains the error: the best set found, %s, still leaves a median shot RMSE of "
                      "%.2f mm (%.1f noise floors) over the %zu shots and explains %.0f %% of the error above the "
                      "noise; median cue-ball RMSE %.1f -> %.1f cm in sample, %.1f -> %.1f cm in the choice folds' "
                      "validation (%d folds).",
                      joinedSet(v.partialSet).c_str(), v.finalError * 1e3, v.finalError / v.floor, v.cases,
                      100.0 * v.explainedShare, base.cue.median * 100, last.cue.median * 100,
                      base.cueHeldOut.median * 100, last.cueHeldOut.median * 100, d.folds);
        break;
      }
      std::snprintf(buf, sizeof buf,
                    "No candidate is decisive and passes the held-out gate: the baseline leaves %.1f mm (%.0f noise "
                    "floors) over the %zu shots, median cue-ball RMSE %.1f cm.",
                    v.baselineRmse * 1e3, v.floors(), v.cases, base.cue.median * 100);
      break;
    case VerdictKind::Missing:
      std::snprintf(
          buf, sizeof buf,
          "%s over the %zu shots: median cue-ball RMSE %.1f -> %.1f cm in sample, %.1f -> %.1f cm in the choice "
          "folds' validation (%d folds)%s.",
          joinedSet(v.set).c_str(), v.cases, base.cue.median * 100, last.cue.median * 100,
          base.cueHeldOut.median * 100, last.cueHeldOut.median * 100, d.folds,
          v.partial ? (", it explains part: " + std::to_string(int(std::lround(v.floors()))) + " noise floors remain").c_str()
                    : "");
      break;
  }
  return buf;
}

json datasetDiagnosisJson(const DatasetDiagnosis& d) {
  json j;
  j["verdict"] = verdictLine(d.verdict);
  j["sentence"] = datasetSentence(d);
  j["local_effects"] = localEffectsJson(d.local);
  j["shots"] = d.shots.size();
  j["folds"] = d.folds;
  j["noise_floor_m"] = d.noiseFloor;
  j["evidence_threshold"] = kDiagnoseTuning.decisiveEvidence;
  j["chosen"] = d.set;
  if (!d.verdict.partialSet.empty()) {
    j["partial_set"] = d.verdict.partialSet;
    j["explained_share"] = d.verdict.explainedShare;
  }
  j["candidates"] = d.candidates;
  j["not_tested"] = d.notTested;
  j["simulations"] = d.evals;
  j["ladder"] = json::array();
  for (const Rung& r : d.ladder) {
    json e = rungJson(r);
    e["reprofiled"] = r.reprofiled;
    e["rmse_before_reprofile_m"] = jsonNumber(r.rmseBeforeReprofile);
    e["params"] = json::object();
    for (size_t k = 0; k < r.fit.params.size(); ++k)
      e["params"][r.fit.params[k].name] = {{"value", r.fit.value[Eigen::Index(k)]},
                                           {"stderr", jsonNumber(r.fit.stdErr[Eigen::Index(k)])},
                                           {"unit", r.fit.params[k].unit},
                                           {"status", paramStatusName(r.fit.status[k])}};
    e["uncertainty"] = {{"rho", r.fit.rho}, {"se_scale", r.fit.seScale}, {"model_error", r.fit.modelError}};
    e["cue_ball_rmse"] = quartilesJson(r.cue);
    e["all_balls_rmse"] = quartilesJson(r.all);
    // the choice folds' scores: a validation score (they chose the rung), not held out
    e["validation_cue_ball_rmse"] = quartilesJson(r.cueHeldOut);
    e["validation_all_balls_rmse"] = quartilesJson(r.allHeldOut);
    e["shots_improved"] = r.improved;
    e["tried"] = json::array();
    for (const Candidate& c : r.tried) {
      json t = {{"law", c.name},
                {"rmse_m", c.rmseAfter},
                {"delta_bic", c.deltaBic},
                {"decisive", c.decisive},
                {"failed", c.failed},
                {"validation_checked", c.heldOutChecked},
                {"validation_cue_ball_median_m", jsonNumber(c.heldOutCueMedian)},
                {"gate",
                 {{"better", c.gate.better},
                  {"worse", c.gate.worse},
                  {"margin_m", c.gate.margin},
                  {"p", c.gate.p},
                  {"sign_test", c.gate.paired},
                  {"passed", c.gate.passed}}},
                {"full_fit", c.fullFit},
                {"screening",
                 {{"delta_bic", c.screenBic},
                  {"rmse_m", jsonNumber(c.screenRmse)},
                  {"rung_rmse_m", jsonNumber(c.screenRefRmse)}}}};
      t["params"] = json::object();
      for (size_t k = 0; k < c.paramNames.size(); ++k) t["params"][c.paramNames[k]] = c.values[k];
      e["tried"].push_back(t);
    }
    j["ladder"].push_back(e);
  }
  // the nested validation: the only scores called held out (docs/diagnosis.md)
  const NestedValidation& nv = d.nested;
  if (nv.folds > 0) {
    json h;
    h["outer_folds"] = nv.folds;
    h["fold_by"] = nv.foldBy;
    h["refit_cue_ball_rmse"] = quartilesJson(nv.refitQ);
    h["prediction_cue_ball_rmse"] = quartilesJson(nv.predictQ);
    h["baseline_refit_cue_ball_rmse"] = quartilesJson(nv.refitBaseQ);
    h["baseline_prediction_cue_ball_rmse"] = quartilesJson(nv.predictBaseQ);
    h["refit_better_than_baseline"] = nv.refitBetter;
    h["prediction_better_than_baseline"] = nv.predictBetter;
    h["folds"] = json::array();
    for (const NestedValidation::Fold& f : nv.perFold) {
      json e = {{"chosen", f.set}, {"verdict", verdictLine(f.verdict)}, {"params", json::object()}};
      for (const auto& [n, v] : f.params) e["params"][n] = v;
      h["folds"].push_back(e);
    }
    h["parameter_spread"] = json::object();
    for (const NestedValidation::Spread& sp : nv.spread) {
      json vals = json::array();
      for (double v : sp.values) vals.push_back(jsonNumber(v));
      h["parameter_spread"][sp.name] = {{"per_fold", vals},
                                        {"mean", jsonNumber(sp.mean)},
                                        {"sd", jsonNumber(sp.sd)},
                                        {"jackknife_se", jsonNumber(sp.jackknife)}};
    }
    j["held_out"] = h;
  }
  j["per_shot"] = json::array();
  for (size_t i = 0; i < d.shots.size(); ++i) {
    json s = {{"shot", d.shots[i]}, {"cue_ball", d.cueBall[i]}, {"fold", d.fold[i]}};
    if (nv.folds > 0 && i < nv.fold.size())
      s["held_out"] = {{"outer_fold", nv.fold[i]},
                       {"refit_cue_ball_rmse_m", jsonNumber(nv.refit[i])},
                       {"prediction_cue_ball_rmse_m", jsonNumber(nv.predict[i])},
                       {"baseline_refit_cue_ball_rmse_m", jsonNumber(nv.refitBase[i])},
                       {"baseline_prediction_cue_ball_rmse_m", jsonNumber(nv.predictBase[i])}};
    s["rungs"] = json::array();
    for (const Rung& r : d.ladder)
      s["rungs"].push_back({{"cue_ball_rmse_m", jsonNumber(r.shots[i].cue)},
                            {"all_balls_rmse_m", jsonNumber(r.shots[i].all)},
                            {"validation_cue_ball_rmse_m", jsonNumber(r.shots[i].cueHeldOut)},
                            {"validation_all_balls_rmse_m", jsonNumber(r.shots[i].allHeldOut)}});
    j["per_shot"].push_back(s);
  }
  return j;
}

plot::Figure ladderCdfFigure(const DatasetDiagnosis& d) {
  plot::Figure fig;
  fig.title = "Share of shots against cue-ball RMSE, per rung (" + std::to_string(d.shots.size()) + " shots)";
  fig.width = 820;
  fig.height = 480;
  fig.x.label = "cue-ball RMSE per shot (cm)";
  fig.y.label = "share of shots";
  fig.x.min = 0.0;
  fig.y.min = 0.0;
  fig.y.max = 1.0;
  double top = 0.0;
  auto cdf = [&](std::vector<double> v, const std::string& label, plot::SeriesStyle style, size_t colour) {
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
    std::sort(v.begin(), v.end());
    plot::Series s;
    s.label = label;
    s.style = style;
    s.colour = plot::paletteColour(colour);
    // a step: the share jumps at each shot's error
    double share = 0.0;
    s.x.push_back(0.0), s.y.push_back(0.0);
    for (double x : v) {
      s.x.push_back(x * 100), s.y.push_back(share);
      share += 1.0 / double(v.size());
      s.x.push_back(x * 100), s.y.push_back(share);
    }
    if (!v.empty()) top = std::max(top, v[size_t(0.95 * double(v.size() - 1))] * 100);
    fig.series.push_back(std::move(s));
  };
  for (size_t k = 0; k < d.ladder.size(); ++k) {
    const Rung& r = d.ladder[k];
    std::vector<double> v;
    for (const ShotScore& s : r.shots) v.push_back(s.cue);
    cdf(v, (k == 0 ? "baseline" : "+ " + r.added) + " (median " + fmt("%.1f", r.cue.median * 100, "-") + " cm)",
        plot::SeriesStyle::Line, k);
  }
  if (d.ladder.size() > 1) {
    const Rung& r = d.ladder.back();
    std::vector<double> v;
    for (const ShotScore& s : r.shots) v.push_back(s.cueHeldOut);
    cdf(v, "last rung, validation (median " + fmt("%.1f", r.cueHeldOut.median * 100, "-") + " cm)",
        plot::SeriesStyle::Dashed, d.ladder.size() - 1);
  }
  // the 95th percentile of the worst rung sets the range: a few wild shots do not squash the rest
  if (top > 0.0) fig.x.max = top * 1.05;
  fig.refs.push_back({plot::RefDirection::Horizontal, 0.5, "half the shots", 0x999999, true, 1.0});
  fig.legend = plot::LegendPlace::BottomRight;
  return fig;
}

namespace {

// the nested validation: what each outer fold chose and how its shots scored
void nestedMarkdown(std::ostream& o, const DatasetDiagnosis& d) {
  const NestedValidation& nv = d.nested;
  if (nv.folds > 0) {
    o << "## Held out (nested validation)\n\n";
    o << "The shots were split into " << nv.folds << " outer folds (" << nv.foldBy
      << "). For each, the whole ladder climbed again on the other folds from the scenes' physics (screening, "
         "evidence, gate, re-profiling and its own choice folds), and the fold's shots were scored under what it "
         "chose: no choice saw them. Refit: the strike fitted to the whole track; prediction: the strike fitted "
         "through the cue ball's 3rd event (or the stated window), the rest predicted.\n\n";
    o << "| cue-ball RMSE, median (quartiles) | refit | prediction |\n|---|---|---|\n";
    auto q = [&](const Quartiles& x) {
      return fmt("%.1f", x.median * 100, "-") + " cm (" + fmt("%.1f", x.q1 * 100, "-") + "-" +
          fmt("%.1f", x.q3 * 100, "-") + ")";
    };
    o << "| the scenes' physics (baseline) | " << q(nv.refitBaseQ) << " | " << q(nv.predictBaseQ) << " |\n";
    o << "| the physics each fold's ladder chose | " << q(nv.refitQ) << " | " << q(nv.predictQ) << " |\n\n";
    o << "Better than the baseline on " << nv.refitBetter << " (refit) and " << nv.predictBetter
      << " (prediction) of " << d.shots.size() << " shots.\n\n";
    o << "| outer fold | chosen | fitted |\n|---|---|---|\n";
    for (size_t k = 0; k < nv.perFold.size(); ++k) {
      std::string ps;
      for (const auto& [n, v] : nv.perFold[k].params) ps += (ps.empty() ? "" : ", ") + n + " " + fmt("%.4g", v, "-");
      std::string set;
      for (const std::string& l : nv.perFold[k].set) set += (set.empty() ? "" : "+") + l;
      o << "| " << k + 1 << " | " << (set.empty() ? "baseline" : set) << " | " << (ps.empty() ? "-" : ps) << " |\n";
    }
    if (!nv.spread.empty()) {
      o << "\nSpread of the final set's parameters over the outer folds (delete-a-fold jackknife error where "
           "every fold fitted the parameter):\n\n| parameter | mean | sd | jackknife error |\n|---|---|---|---|\n";
      for (const NestedValidation::Spread& sp : nv.spread)
        o << "| " << sp.name << " | " << fmt("%.4g", sp.mean, "-") << " | " << fmt("%.2g", sp.sd, "-") << " | "
          << fmt("%.2g", sp.jackknife, "-") << " |\n";
    }
    o << "\n";
  }
}

// the rungs: fitted values, scores, evidence, and what was profiled again
void ladderMarkdown(std::ostream& o, const DatasetDiagnosis& d) {
  const Rung& last = d.ladder.back();
  o << "## Ladder\n\n";
  o << "| rung | fitted (shared) | cue-ball RMSE, median (quartiles) | validation | all balls (median) | validation | "
       "shots improved | BIC | evidence |\n|---|---|---|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < d.ladder.size(); ++k) {
    const Rung& r = d.ladder[k];
    std::string params;
    for (size_t p = 0; p < r.fit.params.size(); ++p) {
      params += (params.empty() ? "" : ", ") + r.fit.params[p].name + " = " +
          fmt("%.4g", r.fit.value[Eigen::Index(p)], "-");
      const ParamStatus st = r.fit.status[p];
      if (st == ParamStatus::Free || st == ParamStatus::OnGrid)
        params += " ± " + fmt("%.2g", r.fit.stdErr[Eigen::Index(p)], "-");
      if (st == ParamStatus::OnGrid) params += " (on a profile grid point: the refinement did not move it)";
      else if (st != ParamStatus::Free) params += std::string(" (") + paramStatusName(st) + ")";
    }
    std::string dropped;
    for (const std::string& x : r.dropped) dropped += ", - " + x;
    o << "| " << (k == 0 ? "baseline" : "+ " + r.added + dropped) << " | " << (params.empty() ? "-" : params) << " | "
      << fmt("%.1f", r.cue.median * 100, "-") << " cm (" << fmt("%.1f", r.cue.q1 * 100, "-") << " / "
      << fmt("%.1f", r.cue.q3 * 100, "-") << ") | " << fmt("%.1f", r.cueHeldOut.median * 100, "-") << " cm | "
      << fmt("%.1f", r.all.median * 100, "-") << " cm | " << fmt("%.1f", r.allHeldOut.median * 100, "-") << " cm | "
      << (k == 0 ? "-" : std::to_string(r.improved)) << " | " << fmt("%.0f", r.fit.bic(), "-") << " | "
      << (k == 0 ? "-" : fmt("%+.1f", r.evidence, "-")) << " |\n";
  }
  for (const Rung& r : d.ladder)
    if (!r.reprofiled.empty()) {
      std::string names;
      for (const std::string& x : r.reprofiled) names += (names.empty() ? "" : ", ") + x;
      o << "\nAt + " << r.added << ", profiled again with the set in (one member at a time, every strike refitted "
        << "at each point): " << names << "; the joint fit's RMSE " << fmt("%.2f", r.rmseBeforeReprofile * 1e3, "-")
        << " -> " << fmt("%.2f", r.fit.rmse * 1e3, "-") << " mm.\n";
    }
  o << "\n![share of shots against cue-ball RMSE](" << (FigureSink::drawsPng() ? "ladder_cdf.png" : "ladder_cdf.svg")
    << ")\n\n";
  if (last.fit.modelError)
    o << "The error of the last rung is " << fmt("%.0f", d.noiseFloor > 0 ? last.fit.rmse / d.noiseFloor : NAN, "-")
      << " noise floors: standard errors are scaled x" << fmt("%.1f", last.fit.seScale, "-")
      << " for the model error (residual autocorrelation " << fmt("%.3f", last.fit.rho, "-") << ").\n\n";
}

// every candidate tried at each rung, screened and fitted
void candidatesMarkdown(std::ostream& o, const DatasetDiagnosis& d) {
  o << "## Candidates tried at each rung\n\n";
  for (size_t k = 0; k < d.ladder.size(); ++k) {
    const Rung& r = d.ladder[k];
    if (r.tried.empty()) continue;
    o << "From " << rungName(r) << " (screened on a subset of shots, the best fitted over every shot):\n\n"
      << "| candidate | screening: RMSE (mm) | screening dBIC | every shot: RMSE (mm) | dBIC | decisive | held-out "
         "cue "
         "median |\n|---|---|---|---|---|---|---|\n";
    for (const Candidate& c : r.tried)
      o << "| " << c.name << (c.failed ? " (failed fit)" : "") << " | " << fmt("%.2f", c.screenRefRmse * 1e3, "-")
        << " -> " << fmt("%.2f", c.screenRmse * 1e3, "-") << " | " << fmt("%+.1f", c.screenBic, "-") << " | "
        << (c.fullFit ? fmt("%.2f", c.rmseAfter * 1e3, "-") : "-") << " | "
        << (c.fullFit ? fmt("%+.1f", c.deltaBic, "-") : "-") << " | "
        << (c.fullFit ? (c.decisive ? "yes" : "no") : "-") << " | "
        << (c.heldOutChecked ? fmt("%.1f", c.heldOutCueMedian * 100, "-") + " cm" : "-") << " |\n";
    o << "\n";
  }
  if (!d.notTested.empty()) {
    o << "Not tested:\n\n";
    for (const std::string& s : d.notTested) o << "- " << s << "\n";
    o << "\n";
  }
}

// the per-shot table, with links to the worst shots' reports
void shotsMarkdown(std::ostream& o, const DatasetDiagnosis& d, const std::vector<size_t>& worst) {
  const Rung& last = d.ladder.back();
  o << "## Shots\n\nCue-ball RMSE (cm) per rung, in sample and in the choice folds' validation; the worst five under the final physics "
       "have their comparison report in `worst/`.\n\n| shot | cue ball | fold |";
  for (size_t k = 0; k < d.ladder.size(); ++k) o << " " << (k == 0 ? "baseline" : "+ " + d.ladder[k].added) << " |";
  o << " validation (last) | report |\n|---|---|---|";
  for (size_t k = 0; k < d.ladder.size(); ++k) o << "---|";
  o << "---|---|\n";
  for (size_t i = 0; i < d.shots.size(); ++i) {
    o << "| " << d.shots[i] << " | " << d.cueBall[i] << " | " << d.fold[i] << " |";
    for (const Rung& r : d.ladder) o << " " << fmt("%.1f", r.shots[i].cue * 100, "-") << " |";
    const bool bad = std::find(worst.begin(), worst.end(), i) != worst.end();
    o << " " << fmt("%.1f", last.shots[i].cueHeldOut * 100, "-") << " | "
      << (bad ? "[worst](worst/" + d.shots[i] + "/report.md)" : "") << " |\n";
  }
}

}  // namespace

void writeDatasetDiagnosisReport(const std::string& dir, const DatasetDiagnosis& d, const std::vector<FitCase>& cases,
                                 const DatasetReportFiles& files, FigureSink& sink) {
  const fs::path D(dir);
  fs::create_directories(D);
  const Rung& last = d.ladder.back();
  const json fit = fitJson(last.fit, cases);
  writeJsonFile((D / "fit.json").string(), fit);
  json rj = datasetDiagnosisJson(d);
  rj["skipped"] = files.skipped;
  writeJsonFile((D / "report.json").string(), rj);
  sink.chart(ladderCdfFigure(d), (D / "ladder_cdf.svg").string());
  const FigureWriter figures = comparisonFigures(sink);
  // the worst shots under the final physics
  const std::vector<size_t> order = worstFirst(d);
  std::vector<size_t> worst(order.begin(), order.begin() + long(std::min<size_t>(order.size(), size_t(files.worst))));
  for (size_t i : worst)
    if (i < files.scenePaths.size())
      writeFitCaseReport((D / "worst" / d.shots[i]).string(), cases[i], last.fit.cases[i], files.scenePaths[i],
                         files.measuredPaths[i], figures);

  writeFileAtomic((D / "report.md").string(), [&](std::ostream& o) {
    o << "# Diagnosis of a dataset: " << d.shots.size() << " shots\n\n";
    o << "**" << datasetSentence(d) << "**\n\n";
    o << "Verdict: `" << verdictLine(d.verdict) << "`.\n\n";
    if (!d.local.empty()) o << localEffectsMarkdown(d.local) << "\n";
    o << "Physics shared by every shot, each shot with its own strike; every rung refitted jointly. Evidence: the "
         "fall of the effective BIC of the joint fit (decisive below -"
      << fmt("%.0f", kDiagnoseTuning.decisiveEvidence, "-")
      << "); a decisive candidate is taken only when it also passes the gate on the choice folds' scores ("
      << d.folds << " folds over shots; the shots of a fold keep the physics trained on the others and get their "
         "strikes fitted from scratch; a sign test over shots at level "
      << fmt("%.2f", kDiagnoseTuning.gateLevel, "-") << " with a margin of "
      << fmt("%.1f", kDiagnoseTuning.gateMarginFloors, "-")
      << " noise floors, or the median rule below " << kDiagnoseTuning.minGateShots
      << " shots). Those scores chose the rungs: they are validation scores, not held out. The cue "
         "ball is the first ball to move. Noise floor "
      << fmt("%.2f", d.noiseFloor * 1e3, "-") << " mm.\n\n";
    nestedMarkdown(o, d);
    if (!files.skipped.empty()) {
      o << "Left out (`--skip-bad`):\n\n";
      for (const std::string& s : files.skipped) o << "- " << s << "\n";
      o << "\n";
    }
    ladderMarkdown(o, d);
    candidatesMarkdown(o, d);
    shotsMarkdown(o, d, worst);
    o << "\n`carom fit --dataset DIR --physics fit.json --params none` holds this physics on other shots.\n";
  });
}

}  // namespace carom
