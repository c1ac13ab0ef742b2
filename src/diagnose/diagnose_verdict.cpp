// Stage 5 of diagnose(): the verdict, with the last rung's numbers (diagnose.h says what each
// verdict means, and nothing else).
#include <cmath>
#include <cstdio>

#include "carom/core/format.h"
#include "carom/diagnose/tuning.h"
#include "diagnose/diagnose_stages.h"

namespace carom::diagnosis {
namespace {

// "c_drag = 4.28e-03 +- 2.1e-04 1/m", or the flag instead of a meaningless error (a value on a
// profile grid point keeps the profile's error and says where it stands)
std::string valueText(const FreeParam& p, double v, double se, ParamStatus st) {
  std::string s = p.name + " = " + fmt("%.4g", v);
  if (st == ParamStatus::AtBound) return s + " " + p.unit + " (on its bound)";
  if (st == ParamStatus::Unmoved) return s + " " + p.unit + " (did not move from its start)";
  s += (std::isfinite(se) ? " +- " + fmt("%.2g", se) : "") + " " + p.unit;
  if (st == ParamStatus::OnGrid) s += " (on a profile grid point: the refinement did not move it)";
  return s;
}

}  // namespace

void verdict(Context& c) {
  const DiagnoseTuning& T = kDiagnoseTuning;
  Diagnosis& d = c.d;
  const Rung& last = d.ladder.back();
  const FitResult& fit = d.rungFits.back();
  d.chosen = last.laws;
  d.finalRmse = last.rmse;
  d.finalModel = c.modelAt(d.chosen, fit);
  const double atFloor = T.floorFactor * c.floor;
  const double floors = c.floor > 0.0 ? c.base.rmse / c.floor : INFINITY;
  char b[900];
  if (d.chosen.empty()) {
    if (c.base.rmse <= atFloor) {
      d.verdict = "no missing effect";
      std::snprintf(b, sizeof b,
                    "no missing effect: the error is at the noise floor (RMSE %.2f mm, floor %.2f mm) and no "
                    "candidate's evidence passes the threshold",
                    c.base.rmse * 1e3, c.floor * 1e3);
      d.sentence = b;
    } else {
      std::snprintf(b, sizeof b, "no candidate explains the error (RMSE %.1f mm, %.1f noise floors)", c.base.rmse * 1e3,
                    floors);
      d.verdict = b;
      d.sentence = d.verdict +
          ": something is missing that no candidate covers; see the localization below and the "
          "baseline's comparison report";
    }
    return;
  }
  std::string joined;
  for (const std::string& n : d.chosen) joined += (joined.empty() ? "" : "+") + n;
  d.verdict = "most likely missing: " + joined;
  // the chosen candidates' parameters as the last rung fitted them
  std::string detail;
  Model m = c.shot.model;
  const std::vector<FreeParam> mine = resolveFreeParams(m, d.chosen, "diagnose");
  for (const FreeParam& p : mine)
    for (size_t k = 0; k < fit.params.size(); ++k)
      if (fit.params[k].law == p.law && fit.params[k].index == p.index &&
          (p.law.empty() ? fit.params[k].name == p.name : true))
        detail += (detail.empty() ? "" : ", ") +
            valueText(fit.params[k], fit.value[Eigen::Index(k)], fit.stdErr[Eigen::Index(k)], c.statusOf(fit, k));
  d.smallButDecisive = c.base.rmse <= atFloor;
  double evidence = 0.0;
  for (size_t k = 1; k < d.ladder.size(); ++k) evidence += d.ladder[k].evidence;
  std::snprintf(b, sizeof b, "most likely missing: %s%s (%s; error %.2f -> %.2f mm, evidence %.0f)", joined.c_str(),
                d.smallButDecisive ? ", small but decisive" : "", detail.c_str(), c.base.rmse * 1e3, last.rmse * 1e3,
                evidence);
  d.sentence = b;
  if (last.rmse > atFloor) {
    std::snprintf(b, sizeof b, "; it explains part: %.1f mm remain, %.1f noise floors", last.rmse * 1e3,
                  c.floor > 0.0 ? last.rmse / c.floor : INFINITY);
    d.sentence += b;
  }
  if (fit.modelError) {
    std::snprintf(b, sizeof b, "; standard errors scaled x%.1f for the model error left", fit.seScale);
    d.sentence += b;
  }
}

}  // namespace carom::diagnosis
