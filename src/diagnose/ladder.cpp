// The diagnosis ladder (ladder.h, ladder_climb.h): its rules, the status and inertness of a
// member, the verdict as data, and the climb that one shot and a dataset share.
#include "carom/diagnose/ladder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "carom/core/error.h"
#include "carom/diagnose/tuning.h"
#include "diagnose/diagnose_stages.h"
#include "diagnose/ladder_climb.h"

namespace carom {

Quartiles quartilesOf(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  Quartiles q;
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  // linear interpolation between order statistics (type 7, the default of R and numpy)
  auto at = [&](double p) {
    const double h = p * double(v.size() - 1);
    const size_t lo = size_t(std::floor(h));
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - double(lo)) * (v[hi] - v[lo]);
  };
  q.q1 = at(0.25), q.median = at(0.5), q.q3 = at(0.75);
  return q;
}

PairedGate pairedGate(const std::vector<double>& before, const std::vector<double>& after, double margin) {
  PairedGate g;
  g.margin = margin;
  std::vector<double> b, a;
  for (size_t i = 0; i < before.size() && i < after.size(); ++i) {
    if (!std::isfinite(before[i]) || !std::isfinite(after[i])) continue;
    b.push_back(before[i]), a.push_back(after[i]);
    if (before[i] - after[i] > margin) ++g.better;
    else if (after[i] - before[i] > margin) ++g.worse;
  }
  // one-sided sign test: P(X >= better) for X ~ Binomial(better + worse, 1/2)
  const int n = g.better + g.worse;
  double p = 0.0;
  for (int x = g.better; x <= n; ++x) p += std::exp(std::lgamma(n + 1.0) - std::lgamma(x + 1.0) - std::lgamma(n - x + 1.0) - n * std::log(2.0));
  g.p = n > 0 ? std::min(1.0, p) : 1.0;
  g.paired = int(b.size()) >= kDiagnoseTuning.minGateShots;
  if (g.paired) {
    g.passed = g.better > g.worse && g.p <= kDiagnoseTuning.gateLevel;
  } else {
    // too few shots for the sign test to reach its level: the held-out median must fall
    g.passed = quartilesOf(a).median < quartilesOf(b).median;
  }
  return g;
}


double LadderRules::evidence(const FitResult& fit, const FitResult& ref) const {
  return deltaBicEffective(fit, ref, noiseCorrelation);
}

bool LadderRules::decisive(const FitResult& fit, const FitResult& ref) const {
  const DiagnoseTuning& T = kDiagnoseTuning;
  const double explained = std::sqrt(std::max(0.0, ref.rmse * ref.rmse - fit.rmse * fit.rmse));
  return evidence(fit, ref) < -T.decisiveEvidence && explained >= T.minExplainedFloors * floor;
}

bool LadderRules::roomLeft(const FitResult& fit) const {
  const double share = kDiagnoseTuning.minExplainedFloors;
  return fit.rmse * fit.rmse > floor * floor * (1.0 + share * share);
}

bool LadderRules::atFloor(double rmse) const { return rmse <= kDiagnoseTuning.floorFactor * floor; }

double LadderRules::subsetEvidence(const FitResult& fit, double refRss, int added) {
  const double nEff = fit.effectiveResiduals();
  return nEff * std::log(std::max(fit.rss, 1e-300) / std::max(refRss, 1e-300)) + added * std::log(nEff);
}

ParamStatus ladderStatus(const Model& scene, const FitResult& fit, size_t k) {
  const ParamStatus st = k < fit.status.size() ? fit.status[k] : ParamStatus::Free;
  if (st != ParamStatus::Unmoved) return st;
  const FreeParam& p = fit.params[k];
  Model m = scene;
  // a baseline parameter by its name, a law's by the law (all its parameters, matched by index)
  const std::vector<std::string> name = {p.law.empty() ? p.name : p.law};
  double def = NAN;
  try {
    for (const FreeParam& q : resolveFreeParams(m, name, "diagnose"))
      if (q.law == p.law && q.index == p.index) def = getParam(m, q);
  } catch (const InputError&) {}
  const double v = fit.value[Eigen::Index(k)];
  return std::isfinite(def) && std::abs(v - def) <= kFitTuning.unmovedShare * (p.hi - p.lo) ? ParamStatus::Unmoved
                                                                                            : ParamStatus::Free;
}

void describeRung(Rung& r, const Model& scene) {
  const FitResult& f = r.fit;
  r.params.clear(), r.stdErr.clear(), r.status.clear(), r.units.clear();
  for (size_t k = 0; k < f.params.size(); ++k) {
    r.params.push_back({f.params[k].name, f.value[Eigen::Index(k)]});
    r.stdErr.push_back(f.stdErr[Eigen::Index(k)]);
    r.status.push_back(ladderStatus(scene, f, k));
    r.units.push_back(f.params[k].unit);
  }
}

bool inertMember(const Model& scene, const FitResult& f, const std::string& member) {
  Model m = scene;
  const std::vector<FreeParam> mine = resolveFreeParams(m, {member}, "diagnose");
  for (const FreeParam& p : mine)
    for (size_t k = 0; k < f.params.size(); ++k) {
      if (f.params[k].law != p.law || f.params[k].index != p.index || (p.law.empty() && f.params[k].name != p.name))
        continue;
      if (ladderStatus(scene, f, k) == ParamStatus::Unmoved) continue;
      const double se = f.stdErr[Eigen::Index(k)];
      double null = getParam(m, p);
      for (const ActiveLaw& a : m.laws)
        if (!p.law.empty() && a.label == p.law && a.law && p.index >= 0 && size_t(p.index) < a.law->params.size() &&
            std::isfinite(a.law->params[size_t(p.index)].nullValue))
          null = a.law->params[size_t(p.index)].nullValue;
      if (std::isfinite(se) && std::abs(f.value[Eigen::Index(k)] - null) <= kDiagnoseTuning.inertErrors * se)
        continue;
      return false;
    }
  return true;
}

std::vector<std::string> openCandidates(const std::vector<std::string>& names, const std::vector<std::string>& set) {
  std::vector<std::string> out;
  for (const std::string& n : names) {
    if (std::find(set.begin(), set.end(), n) != set.end()) continue;
    if (std::all_of(set.begin(), set.end(), [&](const std::string& s) { return diagnosis::compatible(s, n); }))
      out.push_back(n);
  }
  return out;
}

std::string joinedSet(const std::vector<std::string>& set) {
  std::string s;
  for (const std::string& n : set) s += (s.empty() ? "" : "+") + n;
  return s.empty() ? "baseline" : s;
}

double Verdict::floors() const {
  if (!(floor > 0.0)) return INFINITY;
  return (kind == VerdictKind::Missing ? finalRmse : baselineRmse) / floor;
}

std::string verdictLine(const Verdict& v) {
  switch (v.kind) {
    case VerdictKind::NoMissingEffect: return "no missing effect";
    case VerdictKind::Missing: return "most likely missing: " + joinedSet(v.set);
    case VerdictKind::Unexplained: break;
  }
  char b[160];
  std::snprintf(b, sizeof b, "no candidate explains the error (RMSE %.1f mm, %.1f noise floors)", v.baselineRmse * 1e3,
                v.floors());
  std::string s = b;
  if (!v.partialSet.empty()) {
    std::snprintf(b, sizeof b, "; best partial set %s explains %.0f %% of it", joinedSet(v.partialSet).c_str(),
                  100.0 * v.explainedShare);
    s += b;
  }
  return s;
}

Verdict verdictOf(const std::vector<Rung>& ladder, const LadderRules& rules, const Model& scene, size_t cases,
                  double (*errorOf)(const Rung&)) {
  CAROM_DEMAND(!ladder.empty());
  const Rung& base = ladder.front();
  const Rung& last = ladder.back();
  Verdict v;
  v.set = last.laws;
  v.baselineRmse = base.fit.rmse;
  v.finalRmse = last.fit.rmse;
  v.floor = rules.floor;
  v.cases = cases;
  v.baselineError = errorOf(base);
  v.finalError = errorOf(last);
  if (v.set.empty()) {
    v.kind = rules.atFloor(base.fit.rmse) ? VerdictKind::NoMissingEffect : VerdictKind::Unexplained;
    return v;
  }
  v.kind = VerdictKind::Missing;
  v.smallButDecisive = rules.atFloor(base.fit.rmse);
  v.partial = !rules.atFloor(last.fit.rmse);
  for (size_t k = 1; k < ladder.size(); ++k) v.evidence += ladder[k].evidence;
  const FitResult& fit = last.fit;
  Model m = scene;
  for (const FreeParam& p : resolveFreeParams(m, v.set, "diagnose"))
    for (size_t k = 0; k < fit.params.size(); ++k)
      if (fit.params[k].law == p.law && fit.params[k].index == p.index &&
          (p.law.empty() ? fit.params[k].name == p.name : true))
        v.values.push_back({fit.params[k].name, fit.params[k].unit, fit.value[Eigen::Index(k)],
                            fit.stdErr[Eigen::Index(k)], ladderStatus(scene, fit, k)});
  v.modelError = fit.modelError;
  v.seScale = fit.seScale;
  // a set that still leaves more than a few noise floors explains only part of the error: the
  // verdict is that no candidate explains it, with the set named as the best partial one
  if (rules.floor > 0.0 && v.finalError > kDiagnoseTuning.partialFloors * rules.floor) {
    const double b2 = v.baselineError * v.baselineError, l2 = v.finalError * v.finalError;
    const double f2 = rules.floor * rules.floor;
    v.kind = VerdictKind::Unexplained;
    v.partialSet = std::move(v.set);
    v.set.clear();
    v.explainedShare = std::clamp((b2 - l2) / std::max(b2 - f2, 1e-30), 0.0, 1.0);
    v.smallButDecisive = v.partial = false;
  }
  return v;
}

namespace ladder {

void climb(Scorer& s, std::vector<Rung>& ladder, const std::vector<std::string>& names, int maxRungs) {
  const DiagnoseTuning& T = kDiagnoseTuning;
  const LadderRules& rules = s.rules();
  for (int step = 0; int(ladder.back().laws.size()) < maxRungs && step < 2 * maxRungs; ++step) {
    Rung& cur = ladder.back();
    if (!s.worthStep(cur)) break;
    // the best decisive, not inert option the scorer accepts (the strongest evidence first, ties
    // in the scorer's order; at most forwardCandidates checked)
    auto choose = [&](const std::vector<Option>& options) {
      std::vector<double> evidence;
      for (const Option& o : options) evidence.push_back(rules.evidence(o.fit, cur.fit));
      std::vector<size_t> order(options.size());
      for (size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return evidence[a] < evidence[b]; });
      std::optional<Rung> taken;
      int checked = 0;
      for (size_t i : order) {
        const Option& o = options[i];
        if (!rules.decisive(o.fit, cur.fit) || s.inert(o.fit, o.name)) continue;
        if (checked++ >= T.forwardCandidates) break;
        Rung r = s.rungOf(o, cur);
        if (s.accept(r, cur, o.name)) {
          taken = std::move(r);
          break;
        }
      }
      return taken;
    };
    std::optional<Rung> next = choose(s.forward(cur, openCandidates(names, cur.laws)));
    // before the climb stops above the floor: the candidates the step screened out, fitted fully
    if (!next && !rules.atFloor(cur.fit.rmse)) next = choose(s.forwardRest(cur));
    if (!next) break;
    // backward: an earlier member no longer decisive with the new one in is dropped (an effect
    // that only helped while its partner was missing, or one whose parameters went back to none)
    bool changed = false;
    for (size_t m = 0; next->laws.size() > 1 && m + 1 < next->laws.size();) {
      std::vector<std::string> without = next->laws;
      without.erase(without.begin() + long(m));
      FitResult fw = s.without(*next, without);
      s.progress("backward step: " + joinedSet(without));
      if (rules.decisive(next->fit, fw)) {
        ++m;
        continue;
      }
      next->dropped.push_back(next->laws[m]);
      next->laws = std::move(without);
      next->fit = std::move(fw);
      changed = true;
    }
    s.finish(*next, ladder.back(), changed);
    ladder.push_back(std::move(*next));
  }
}

}  // namespace ladder
}  // namespace carom
