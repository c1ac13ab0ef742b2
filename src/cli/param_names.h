// The baseline parameters' names as the help texts list them, from the one parameter table
// (physics/baseline_param_list.inc), so that a new row shows in every help without an edit here.
#pragma once
#include <string>

#include "carom/physics/model.h"

namespace carom::cli {

// "a, b, c": the diagnosis candidates among the baseline parameters, in their order.
inline std::string candidateParamNames() {
  std::string s;
  for (const BaselineParam* p : baselineCandidates()) s += (s.empty() ? "" : ", ") + std::string(p->spec.name);
  return s;
}

// "a,b,c": the parameters `carom fit` frees when no --params are given.
inline std::string defaultFitParamNames() {
  std::string s;
  for (const BaselineParam& p : baselineParams())
    if (p.fitByDefault) s += (s.empty() ? "" : ",") + std::string(p.spec.name);
  return s;
}

// "a, b, c": every baseline parameter.
inline std::string baselineParamNames() {
  std::string s;
  for (const BaselineParam& p : baselineParams()) s += (s.empty() ? "" : ", ") + std::string(p.spec.name);
  return s;
}

}  // namespace carom::cli
