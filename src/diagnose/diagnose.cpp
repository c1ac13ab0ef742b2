// diagnose(): the stages of diagnose_stages.h in order, and what they share.
#include "carom/diagnose/diagnose.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "carom/core/error.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/tuning.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/evolve.h"
#include "carom/physics/law.h"
#include "diagnose/diagnose_stages.h"

namespace carom {
namespace {
bool lawIsOn(const Model& m, const Law* l) {
  for (const ActiveLaw& a : m.laws)
    if (a.law == l) return true;
  return false;
}
bool kindReplaced(const Model& m, LawKind k) {
  for (const ActiveLaw& a : m.laws)
    if (a.law && a.law->kind == k) return true;
  return false;
}
// the impact rule a candidate changes (a baseline parameter's row, a law's kind)
ImpactGroup impactGroup(const std::string& name) {
  if (const BaselineParam* b = findBaselineParam(name)) return b->group;
  const Law* l = findLaw(name);
  if (!l) return ImpactGroup::None;
  if (l->kind == LawKind::CushionImpact) return ImpactGroup::Cushion;
  if (l->kind == LawKind::BallImpact) return ImpactGroup::Ball;
  return ImpactGroup::None;
}
LawKind lawKindOf(ImpactGroup g) { return g == ImpactGroup::Ball ? LawKind::BallImpact : LawKind::CushionImpact; }
}  // namespace

std::vector<std::string> candidateNames(const Model& model, std::vector<std::string>* notTested) {
  std::vector<std::string> out;
  for (const Law* l : registeredLaws()) {
    if (lawIsOn(model, l)) continue;
    if (l->params.empty()) continue;  // formula effects are the user's own
    if (!l->candidate) {
      if (notTested)
        notTested->push_back(std::string(l->name) +
                             ": a law for coefficients measured from the data "
                             "(carom empirical --fit), not fitted by the diagnosis");
      continue;
    }
    if (l->kind == LawKind::CueStrike) {
      if (notTested)
        notTested->push_back(std::string(l->name) + ": a deflection at the cue is absorbed by the fitted aim");
      continue;
    }
    if ((l->kind == LawKind::CushionImpact || l->kind == LawKind::BallImpact) && kindReplaced(model, l->kind)) {
      if (notTested) notTested->push_back(std::string(l->name) + ": another law already replaces that impact rule");
      continue;
    }
    out.push_back(l->name);
  }
  // the baseline parameters the data can show (baseline_param_list.inc's candidates)
  for (const BaselineParam* b : baselineCandidates()) {
    const std::string n = b->spec.name;
    if (b->group != ImpactGroup::None && kindReplaced(model, lawKindOf(b->group))) {
      if (notTested)
        notTested->push_back(n + ": a law replaces the " + (b->group == ImpactGroup::Ball ? "ball-ball" : "cushion") +
                             " rule, which then does not use it");
      continue;
    }
    out.push_back(n);
  }
  return out;
}

namespace diagnosis {

bool compatible(const std::string& a, const std::string& b) {
  if (a == b) return false;
  const ImpactGroup ga = impactGroup(a), gb = impactGroup(b);
  return ga == ImpactGroup::None || ga != gb;
}

std::string Context::key(std::vector<std::string> set) {
  std::sort(set.begin(), set.end());
  std::string k;
  for (const std::string& s : set) k += (k.empty() ? "" : "+") + s;
  return k;
}

std::vector<std::string> Context::members(const std::string& k) {
  std::vector<std::string> out;
  if (k.empty()) return out;
  for (size_t a = 0, b; a <= k.size(); a = b + 1) {
    b = k.find('+', a);
    if (b == std::string::npos) b = k.size();
    out.push_back(k.substr(a, b - a));
  }
  return out;
}

Model Context::modelAt(const std::vector<std::string>& set, const FitResult& fit) const {
  Model model = shot.model;
  std::vector<std::string> all = own;
  all.insert(all.end(), set.begin(), set.end());
  const std::vector<FreeParam> ps = resolveFreeParams(model, all, "diagnose");
  // by name: the fit may hold the parameters in another order (or a subset of them)
  for (const FreeParam& p : ps)
    for (size_t k = 0; k < fit.params.size(); ++k)
      if (fit.params[k].law == p.law && fit.params[k].index == p.index &&
          (p.law.empty() ? fit.params[k].name == p.name : true))
        setParam(model, p, fit.value[Eigen::Index(k)]);
  return model;
}

FitResult Context::fitOnce(const std::vector<std::string>& set, const std::string& startKey,
                           const FitOptions& options) {
  const FitResult& from = fits.at(startKey);
  // the start's values, the new members at their starting values
  Model start = modelAt(members(startKey), from);
  startSeededMembers(*this, set, startKey, start);
  return fitFromModel(set, start, from.cases[0].initial, options);
}

FitResult Context::fitFromModel(const std::vector<std::string>& set, const Model& model, const InitialFit& init,
                                const FitOptions& options) {
  std::vector<FitCase> cs = {shot};
  cs[0].model = model;
  std::vector<std::string> all = own;
  all.insert(all.end(), set.begin(), set.end());
  const std::vector<FreeParam> ps = resolveFreeParams(cs[0].model, all, "diagnose");
  const std::vector<InitialFit> inits = {init};
  FitResult f = fitPhysics(cs, ps, options, &inits);
  d.evals += f.evals;
  return f;
}

const FitResult& Context::keep(const std::vector<std::string>& set, FitResult f) {
  const std::string k = key(set);
  const auto hit = fits.find(k);
  if (hit != fits.end() && hit->second.rss <= f.rss) return hit->second;
  return fits[k] = std::move(f);
}

double rmseUnder(const Model& model, const FitCase& c, const InitialFit& f) {
  const SampleSet ss = flattenSamples(c.measured, c.before.ids);
  if (ss.t.empty()) return INFINITY;
  Eigen::VectorXd r;
  positionResiduals(model, simulateStruck(model, f.state, f.ball, c.measured.t1() - f.timeOffset + 0.05), ss,
                    f.timeOffset, r);
  return r.allFinite() ? std::sqrt(r.squaredNorm() / double(ss.t.size())) : INFINITY;
}

const FitResult& Context::fitSet(const std::vector<std::string>& set, const std::vector<std::string>& startKeys,
                                 const FitOptions* options) {
  const std::string k = key(set);
  const auto hit = fits.find(k);
  if (hit != fits.end() && !options) return hit->second;
  FitResult best;
  bool any = false;
  for (const std::string& sk : startKeys) {
    const auto from = fits.find(sk);
    if (from == fits.end() || from->second.cases.empty()) continue;
    FitResult f = fitOnce(set, sk, options ? *options : opt.fit);
    if (!any || f.rss < best.rss) best = std::move(f), any = true;
  }
  CAROM_DEMAND(any);
  if (hit != fits.end() && hit->second.rss <= best.rss) return hit->second;
  return fits[k] = std::move(best);
}

ParamStatus Context::statusOf(const FitResult& fit, size_t k) const { return ladderStatus(shot.model, fit, k); }

double Context::evidence(const FitResult& fit, const FitResult& ref) const { return rules().evidence(fit, ref); }

bool Context::decisive(const FitResult& fit, const FitResult& ref) const { return rules().decisive(fit, ref); }

}  // namespace diagnosis

Diagnosis diagnose(const FitCase& shot, const DiagnoseOptions& opt) {
  const auto start = std::chrono::steady_clock::now();  // reported only
  Diagnosis d;
  diagnosis::Context c(shot, opt, d);
  diagnosis::baseline(c);
  diagnosis::localize(c);  // where the error sits: starts of the local candidates' fits in rank
  const double baselineRss = c.base.rss;
  diagnosis::rank(c);                                // may refit the baseline from a better strike basin
  if (c.base.rss != baselineRss) diagnosis::localize(c);  // ... and then the error sits elsewhere
  diagnosis::search(c);
  diagnosis::verdict(c);
  d.local = localEffects(d.finalModel, d.verdict.set, d.ladder.empty() ? nullptr : &d.ladder.back().fit);
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return d;
}

}  // namespace carom
