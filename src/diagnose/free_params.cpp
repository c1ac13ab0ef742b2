// Free physics parameters: names resolved against a model, values read and set.
#include <string>
#include <vector>

#include "carom/core/error.h"
#include "carom/diagnose/fit.h"
#include "carom/physics/law.h"

namespace carom {
namespace {
const ActiveLaw* findActive(const Model& model, const std::string& label) {
  for (const ActiveLaw& a : model.laws)
    if (a.label == label) return &a;
  return nullptr;
}
ActiveLaw* findActive(Model& model, const std::string& label) {
  for (ActiveLaw& a : model.laws)
    if (a.label == label) return &a;
  return nullptr;
}

}  // namespace

std::vector<std::string> defaultFreeParams(const Model& model) {
  std::vector<std::string> names;
  for (const BaselineParam* b : baselineCandidates())
    if (b->fitByDefault) names.push_back(b->spec.name);
  for (const ActiveLaw& a : model.laws)
    for (const ParamInfo& p : a.info) names.push_back(a.label + "." + p.name);
  return names;
}

std::vector<FreeParam> resolveFreeParams(Model& model, const std::vector<std::string>& names, const std::string& what) {
  std::vector<FreeParam> out;
  auto baseline = [&](const std::string& n) -> bool {
    for (const ParamSpec& s : baselineParamSpecs())
      if (n == s.name) {
        FreeParam p;
        p.name = n;
        p.unit = s.unit;
        p.lo = s.lo, p.hi = s.hi;
        out.push_back(p);
        return true;
      }
    return false;
  };
  auto fromLaw = [&](ActiveLaw& a, int k) {
    FreeParam p;
    p.law = a.label;
    p.index = k;
    p.name = a.info[size_t(k)].name;
    p.unit = a.info[size_t(k)].unit;
    p.lo = a.info[size_t(k)].lo, p.hi = a.info[size_t(k)].hi;
    out.push_back(p);
  };
  auto addLawParams = [&](const std::string& lawName, const std::string& param) -> bool {
    ActiveLaw* a = findActive(model, lawName);
    if (!a) {
      const Law* l = findLaw(lawName);
      if (!l || l->params.empty()) return false;
      model.laws.push_back(activate(lawName, what));
      a = &model.laws.back();
    }
    bool any = false;
    for (size_t k = 0; k < a->info.size(); ++k)
      if (param.empty() || a->info[k].name == param) fromLaw(*a, int(k)), any = true;
    return any;
  };
  for (const std::string& n : names) {
    if (n.empty()) continue;
    if (baseline(n)) continue;
    const size_t dot = n.find('.');
    if (dot != std::string::npos) {
      if (addLawParams(n.substr(0, dot), n.substr(dot + 1))) continue;
      throw InputError(what, "unknown parameter \"" + n + "\"");
    }
    // a law name (all its parameters), a parameter of a law that is on, or of a registered law
    if (findActive(model, n) || (findLaw(n) && !findLaw(n)->params.empty())) {
      if (addLawParams(n, "")) continue;
    }
    bool found = false;
    for (ActiveLaw& a : model.laws)
      for (size_t k = 0; k < a.info.size() && !found; ++k)
        if (a.info[k].name == n) fromLaw(a, int(k)), found = true;
    if (!found)
      for (const Law* l : registeredLaws())
        for (const ParamSpec& s : l->params)
          if (!found && n == s.name) found = addLawParams(l->name, n);
    if (!found) {
      std::vector<std::string> all;
      for (const ParamSpec& s : baselineParamSpecs()) all.push_back(s.name);
      for (const Law* l : registeredLaws()) {
        all.push_back(l->name);
        for (const ParamSpec& s : l->params) all.push_back(s.name);
      }
      const std::string close = closestName(n, all);
      throw InputError(what,
                       "unknown parameter \"" + n + "\"" + (close.empty() ? "" : " (did you mean \"" + close + "\"?)"));
    }
  }
  // names as reported: bare unless two parameters share one
  for (FreeParam& p : out) {
    int same = 0;
    for (const FreeParam& q : out) same += q.name == p.name;
    if (same > 1 && !p.law.empty()) p.name = p.law + "." + p.name;
  }
  // a parameter named twice is fitted once
  std::vector<FreeParam> unique;
  for (const FreeParam& p : out) {
    bool dup = false;
    for (const FreeParam& q : unique) dup = dup || (q.law == p.law && q.index == p.index && q.name == p.name);
    if (!dup) unique.push_back(p);
  }
  return unique;
}

double getParam(const Model& model, const FreeParam& p) {
  if (p.law.empty()) return paramByName(model.params, p.name);
  const ActiveLaw* a = findActive(model, p.law);
  CAROM_DEMAND(a && p.index >= 0 && size_t(p.index) < a->params.size());
  return a->params[size_t(p.index)];
}

void setParam(Model& model, const FreeParam& p, double value) {
  if (p.law.empty()) {
    double* v = paramByName(model.params, p.name);
    CAROM_DEMAND(v);
    *v = value;
    return;
  }
  ActiveLaw* a = findActive(model, p.law);
  CAROM_DEMAND(a && p.index >= 0 && size_t(p.index) < a->params.size());
  a->params[size_t(p.index)] = value;
}

}  // namespace carom
