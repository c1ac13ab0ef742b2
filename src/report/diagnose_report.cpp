#include "carom/report/diagnose_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/core/format.h"
#include "carom/diagnose/tuning.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/evolve.h"
#include "carom/plot/figure.h"
#include "carom/report/compare_figures.h"
#include "carom/report/figure_sink.h"
#include "carom/diagnose/json_report.h"

namespace fs = std::filesystem;

namespace carom {
namespace {

std::string joinLaws(const std::vector<std::string>& l) {
  if (l.empty()) return "baseline";
  std::string s = "baseline";
  for (const std::string& x : l) s += " + " + x;
  return s;
}

void writeRungReport(const std::string& dir, const Model& model, const FitResult& fit, const FitCase& shot,
                     const std::string& sceneFile, const std::string& measuredFile, const FigureWriter& figures) {
  if (fit.cases.empty()) return;
  const InitialFit& init = fit.cases[0].initial;
  const Simulation s = simulateStruck(model, init.state, init.ball);
  CompareOptions co;
  co.timeOffset = init.timeOffset;
  co.cueBall = init.ball;
  const Comparison c = compareShot(model, s, shot.measured, co);
  ReportInput in;
  in.sceneFile = sceneFile;
  in.measuredFile = measuredFile;
  in.model = &model;
  in.shot = &s;
  in.measurement = &shot.measured;
  in.comparison = &c;
  in.initial = &init.state;
  in.fit = init;
  in.usedFit = true;
  writeReport(dir, in, figures);
}
}  // namespace

plot::Figure ladderFigure(const Diagnosis& d) {
  plot::Figure fig;
  fig.title = "RMSE per rung of the ladder";
  fig.width = 760;
  fig.height = 420;
  fig.x.label = "rung (candidate added)";
  // log scale: the noise floor is a few tenths of a mm, the baseline error up to hundreds
  fig.y.label = "RMSE (mm, log scale)";
  fig.y.scale = plot::AxisScale::Log;
  plot::Series s;
  s.label = "RMSE with every rung's parameters and the strike refitted";
  s.style = plot::SeriesStyle::LinePoints;
  s.colour = 0x0072b2;
  s.markerSize = 9.0;
  for (size_t k = 0; k < d.ladder.size(); ++k) {
    s.x.push_back(double(k));
    s.y.push_back(d.ladder[k].fit.rmse * 1e3);
    fig.x.ticks.push_back({double(k),
                           k == 0 ? "baseline"
                                  : "+ " +
                                   (d.ladder[k].added.empty() && !d.ladder[k].laws.empty() ? d.ladder[k].laws.back()
                                                                                           : d.ladder[k].added)});
  }
  if (fig.x.ticks.empty()) fig.x.ticks.push_back({0.0, "baseline"});
  fig.series.push_back(std::move(s));
  fig.refs.push_back({plot::RefDirection::Horizontal, d.noiseFloor * 1e3,
                      "noise floor " + fmt("%.2f", d.noiseFloor * 1e3) + " mm", 0xd55e00, true, 1.5});
  return fig;
}

namespace {
// "c_drag = 4.28e-03 +- 2.1e-04 1/m", or the flag instead of a meaningless error (a value on a
// profile grid point keeps the profile's error and says where it stands)
std::string valueText(const VerdictValue& p) {
  std::string s = p.name + " = " + fmt("%.4g", p.value);
  if (p.status == ParamStatus::AtBound) return s + " " + p.unit + " (on its bound)";
  if (p.status == ParamStatus::Unmoved) return s + " " + p.unit + " (did not move from its start)";
  s += (std::isfinite(p.stdErr) ? " +- " + fmt("%.2g", p.stdErr) : "") + " " + p.unit;
  if (p.status == ParamStatus::OnGrid) s += " (on a profile grid point: the refinement did not move it)";
  return s;
}
}  // namespace

std::string diagnosisSentence(const Diagnosis& d) {
  const Verdict& v = d.verdict;
  char b[900];
  switch (v.kind) {
    case VerdictKind::NoMissingEffect:
      std::snprintf(b, sizeof b,
                    "no missing effect: the error is at the noise floor (RMSE %.2f mm, floor %.2f mm) and no "
                    "candidate's evidence passes the threshold",
                    v.baselineRmse * 1e3, v.floor * 1e3);
      return b;
    case VerdictKind::Unexplained:
      if (!v.partialSet.empty()) break;
      return verdictLine(v) +
          ": something is missing that no candidate covers; see the localization below and the "
          "baseline's comparison report";
    case VerdictKind::Missing: break;
  }
  std::string detail;
  for (const VerdictValue& p : v.values) detail += (detail.empty() ? "" : ", ") + valueText(p);
  if (v.kind == VerdictKind::Unexplained) {
    std::snprintf(b, sizeof b,
                  ": the best set found, %s (%s), still leaves %.2f mm (%.1f noise floors) and explains %.0f %% of "
                  "the error above the noise; something is missing that no candidate covers, or the set is wrong "
                  "(see the localization below and the last rung's comparison report)",
                  joinedSet(v.partialSet).c_str(), detail.c_str(), v.finalRmse * 1e3, v.finalRmse / v.floor,
                  100.0 * v.explainedShare);
    return verdictLine(v) + b;
  }
  std::snprintf(b, sizeof b, "most likely missing: %s%s (%s; error %.2f -> %.2f mm, evidence %.0f)",
                joinedSet(v.set).c_str(), v.smallButDecisive ? ", small but decisive" : "", detail.c_str(),
                v.baselineRmse * 1e3, v.finalRmse * 1e3, v.evidence);
  std::string s = b;
  if (v.partial) {
    std::snprintf(b, sizeof b, "; it explains part: %.1f mm remain, %.1f noise floors", v.finalRmse * 1e3, v.floors());
    s += b;
  }
  if (v.modelError) {
    std::snprintf(b, sizeof b, "; standard errors scaled x%.1f for the model error left", v.seScale);
    s += b;
  }
  return s;
}

nlohmann::json rungJson(const Rung& r) {
  return {{"laws", r.laws},       {"added", r.added}, {"dropped", r.dropped},
          {"rmse_m", r.fit.rmse}, {"bic", r.fit.bic()}, {"evidence", r.evidence}};
}

nlohmann::json diagnosisJson(const Diagnosis& d) {
  using nlohmann::json;
  json j;
  j["verdict"] = verdictLine(d.verdict);
  j["sentence"] = diagnosisSentence(d);
  j["noise_floor_m"] = d.noiseFloor;
  j["baseline_rmse_m"] = d.baselineRmse;
  j["chosen"] = d.verdict.set;
  j["final_rmse_m"] = d.verdict.finalRmse;
  j["worse_than_baseline"] = d.verdict.finalRmse > d.baselineRmse;
  if (d.correlatedNoise.found)
    j["correlated_noise"] = {{"sd_m", d.correlatedNoise.sd},
                             {"tau_s", d.correlatedNoise.tau},
                             {"white_sd_m", d.correlatedNoise.whiteSd},
                             {"windows", d.correlatedNoise.windows},
                             {"log_likelihood_gain", d.correlatedNoise.logLikelihood},
                             {"correlation_samples", d.correlatedNoise.correlationSamples()}};
  j["small_but_decisive"] = d.verdict.smallButDecisive;
  if (!d.verdict.partialSet.empty()) {
    j["partial_set"] = d.verdict.partialSet;
    j["explained_share"] = d.verdict.explainedShare;
  }
  j["local_effects"] = localEffectsJson(d.local);
  j["evidence_threshold"] = kDiagnoseTuning.decisiveEvidence;
  j["ranking"] = json::array();
  auto candidate = [&](const Candidate& r) {
    json e;
    e["law"] = r.name;
    e["kind"] = r.isParameter ? "parameter" : "law";
    e["params"] = json::object();
    e["stderr"] = json::object();
    e["units"] = json::object();
    for (size_t k = 0; k < r.paramNames.size(); ++k) {
      e["params"][r.paramNames[k]] = jsonNumber(r.values[k]);
      e["stderr"][r.paramNames[k]] = jsonNumber(r.stdErr[k]);
      e["units"][r.paramNames[k]] = r.units[k];
    }
    e["status"] = json::object();
    for (size_t k = 0; k < r.paramNames.size() && k < r.status.size(); ++k)
      e["status"][r.paramNames[k]] = paramStatusName(r.status[k]);
    e["rmse_before_m"] = r.rmseBefore;
    e["rmse_after_m"] = r.rmseAfter;
    e["delta_bic"] = r.deltaBic;
    e["delta_bic_plain"] = r.plainDeltaBic;
    e["decisive"] = r.decisive;
    return e;
  };
  for (const Candidate& r : d.ranking) j["ranking"].push_back(candidate(r));
  j["failed_fits"] = json::array();
  for (const Candidate& r : d.failed) j["failed_fits"].push_back(candidate(r));
  j["ladder"] = json::array();
  for (const Rung& r : d.ladder) {
    json e = rungJson(r);
    e["params"] = json::object();
    e["stderr"] = json::object();
    e["status"] = json::object();
    for (size_t k = 0; k < r.params.size(); ++k) {
      e["params"][r.params[k].first] = jsonNumber(r.params[k].second);
      if (k < r.stdErr.size()) e["stderr"][r.params[k].first] = jsonNumber(r.stdErr[k]);
      if (k < r.status.size()) e["status"][r.params[k].first] = paramStatusName(r.status[k]);
    }
    j["ladder"].push_back(e);
  }
  json loc;
  if (d.firstDivergence) {
    const Divergence& v = *d.firstDivergence;
    loc["first_divergence"] = {{"t", v.t},
                               {"ball", v.ball >= 0 ? json(v.ball) : json(nullptr)},
                               {"event", v.event},
                               {"event_t", v.eventTime},
                               {"sentence", v.sentence}};
  } else {
    loc["first_divergence"] = nullptr;
  }
  loc["segments"] = json::array();
  for (const Localized& l : d.localization)
    loc["segments"].push_back({{"ball", l.ball},
                               {"from", l.from},
                               {"to", l.to},
                               {"t0", l.t0},
                               {"t1", l.t1},
                               {"rmse_m", l.rmse},
                               {"along_rms_m", l.alongRms},
                               {"cross_rms_m", l.crossRms},
                               {"growth", l.growth},
                               {"sliding_share", l.slidingShare},
                               {"centroid", {l.centroid.x(), l.centroid.y()}},
                               {"character", l.character}});
  loc["on_scene_strike"] = d.localizedOnScene;
  j["localization"] = loc;
  j["confounded"] = json::array();
  for (const auto& [a, b] : d.confounded) j["confounded"].push_back({a, b});
  j["not_tested"] = d.notTested;
  j["simulations"] = d.evals;
  return j;
}

void writeDiagnosisReport(const std::string& dir, const Diagnosis& d, const FitCase& shot, const std::string& sceneFile,
                          const std::string& measuredFile, FigureSink& sink) {
  fs::create_directories(dir);
  const fs::path D(dir);
  writeJsonFile((D / "report.json").string(), diagnosisJson(d));
  sink.chart(ladderFigure(d), (D / "ladder.svg").string());
  const bool png = FigureSink::drawsPng();
  const FigureWriter figures = comparisonFigures(sink);
  // the comparison of the first and the last rung
  if (!d.ladder.empty()) {
    writeRungReport((D / "baseline").string(), d.baselineModel, d.ladder.front().fit, shot, sceneFile, measuredFile,
                    figures);
    if (d.ladder.size() > 1)
      writeRungReport((D / "final").string(), d.finalModel, d.ladder.back().fit, shot, sceneFile, measuredFile, figures);
  }
  writeFileAtomic((D / "report.md").string(), [&](std::ostream& o) {
    o << "# Diagnosis: " << sceneFile << " against " << measuredFile << "\n\n";
    o << "**" << diagnosisSentence(d) << "**\n\n";
    if (!d.local.empty()) o << localEffectsMarkdown(d.local) << "\n";
    o << "Noise floor (estimated from the data): " << fmt("%.2f", d.noiseFloor * 1e3) << " mm. Baseline RMSE with the "
      << "initial state fitted: " << fmt("%.2f", d.baselineRmse * 1e3) << " mm.\n\n";
    if (d.correlatedNoise.found)
      o << "The floor includes a time-correlated tracking error found on " << d.correlatedNoise.windows
        << " quiet windows (rolling or at rest): " << fmt("%.2f", d.correlatedNoise.sd * 1e3)
        << " mm per axis, correlation time " << fmt("%.2f", d.correlatedNoise.tau)
        << " s; the evidence counts its residuals as " << fmt("%.1f", d.correlatedNoise.correlationSamples())
        << " times fewer.\n\n";
    if (d.verdict.finalRmse > d.baselineRmse)
      o << "**The last rung ends worse than the baseline** (" << fmt("%.2f", d.verdict.finalRmse * 1e3) << " against "
        << fmt("%.2f", d.baselineRmse * 1e3) << " mm).\n\n";
    o << "## Where the baseline leaves the data\n\n";
    if (!d.localizedOn.empty()) o << "Read from " << d.localizedOn << ".\n\n";
    if (d.firstDivergence) o << d.firstDivergence->sentence << "\n\n";
    else o << "The baseline follows the data within the divergence threshold throughout.\n\n";
    if (!d.localization.empty()) {
      o << "Segments whose error is above "
        << "the noise floor:\n\n";
      for (const Localized& l : d.localization) o << "- " << l.character << "\n";
      o << "\n";
    }
    o << "## Ranking of the candidates\n\nEach candidate is fitted with the initial state; ΔBIC < 0 is better: "
         "N_eff ln(RSS/RSS_baseline) + Δk ln N_eff, with N_eff the number of independent residuals (the "
         "residuals' autocorrelation counted). Decisive: ΔBIC < −"
      << fmt("%.0f", kDiagnoseTuning.decisiveEvidence)
      << " and a visible fall of the error.\n\n| rank | candidate | fitted | RMSE before (mm) | RMSE after (mm) | ΔBIC "
         "| decisive |\n|---:|---|---|---:|---:|---:|:---:|\n";
    int rank = 1;
    for (const Candidate& r : d.ranking) {
      std::string p;
      for (size_t k = 0; k < r.paramNames.size(); ++k) {
        char b[160];
        const ParamStatus st = k < r.status.size() ? r.status[k] : ParamStatus::Free;
        if (st == ParamStatus::Free || st == ParamStatus::OnGrid)
          std::snprintf(b, sizeof b, "%s%s = %.4g ± %.2g %s%s", k ? ", " : "", r.paramNames[k].c_str(), r.values[k],
                        r.stdErr[k], r.units[k].c_str(),
                        st == ParamStatus::OnGrid ? " (on a profile grid point: the refinement did not move it)" : "");
        else
          std::snprintf(b, sizeof b, "%s%s = %.4g %s (%s)", k ? ", " : "", r.paramNames[k].c_str(), r.values[k],
                        r.units[k].c_str(), st == ParamStatus::AtBound ? "on its bound" : "did not move");
        p += b;
      }
      o << "| " << rank++ << " | " << r.name << (r.isParameter ? " (parameter)" : "") << " | " << p << " | "
        << fmt("%.2f", r.rmseBefore * 1e3) << " | " << fmt("%.2f", r.rmseAfter * 1e3) << " | "
        << fmt("%+.1f", r.deltaBic) << " | " << (r.decisive ? "yes" : "") << " |\n";
    }
    if (!d.failed.empty()) {
      o << "\nFailed fits (ended worse than the baseline, not ranked):";
      for (const Candidate& r : d.failed) o << " " << r.name << " (" << fmt("%.2f", r.rmseAfter * 1e3) << " mm);";
      o << "\n";
    }
    if (!d.confounded.empty()) {
      o << "\nConfounded: the data cannot tell these apart (similar error after the fit):";
      for (const auto& [a, b] : d.confounded) o << " " << a << " / " << b << ";";
      o << "\n";
    }
    if (!d.notTested.empty()) {
      o << "\nNot tested:\n";
      for (const std::string& n : d.notTested) o << "- " << n << "\n";
    }
    o << "\n## The ladder\n\nEach rung is refitted jointly; a member no longer needed is dropped.\n\n"
         "| rung | model | RMSE (mm) | evidence | fitted |\n|---:|---|---:|---:|---|\n";
    for (size_t k = 0; k < d.ladder.size(); ++k) {
      std::string p;
      for (const auto& [n, v] : d.ladder[k].params) p += (p.empty() ? "" : ", ") + n + " = " + fmt("%.4g", v);
      std::string model = joinLaws(d.ladder[k].laws);
      if (!d.ladder[k].dropped.empty()) model += " (dropped " + joinLaws(d.ladder[k].dropped) + ")";
      o << "| " << k << " | " << model << " | " << fmt("%.2f", d.ladder[k].fit.rmse * 1e3) << " | "
        << (k ? fmt("%+.1f", d.ladder[k].evidence) : std::string("")) << " | " << p << " |\n";
    }
    o << "\n![RMSE per rung](" << (png ? "ladder.png" : "ladder.svg") << ")\n\n";
    if (png) o << "(also as [ladder.svg](ladder.svg))\n\n";
    o << "Comparison of the baseline: [baseline/report.md](baseline/report.md)";
    if (d.ladder.size() > 1) o << "; of the last rung: [final/report.md](final/report.md)";
    o << " (path overlays and error against time in each).\n\n";
    o << d.evals << " simulations.\n";
  });
}

}  // namespace carom
