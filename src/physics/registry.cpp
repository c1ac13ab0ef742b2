// The law registry: src/physics/laws/law_list.inc included twice as an X-macro, once to
// declare the laws and once to build the table (no static self-registration: a static library
// would drop object files nothing refers to).
#include "carom/core/error.h"
#include "carom/physics/law.h"

namespace carom {

namespace laws {
#define CAROM_LAW(id) extern const Law id;
#include "physics/laws/law_list.inc"
#undef CAROM_LAW
}  // namespace laws

namespace {
const Law* const kLaws[] = {
#define CAROM_LAW(id) &laws::id,
#include "physics/laws/law_list.inc"
#undef CAROM_LAW
};
}  // namespace

const char* lawKindName(LawKind k) {
  switch (k) {
    case LawKind::Motion: return "motion";
    case LawKind::CushionImpact: return "cushion_impact";
    case LawKind::BallImpact: return "ball_impact";
    case LawKind::CueStrike: return "shot";
  }
  return "?";
}

std::span<const Law* const> registeredLaws() { return kLaws; }

const Law* findLaw(const std::string& name) {
  for (const Law* l : kLaws)
    if (name == l->name) return l;
  return nullptr;
}

std::vector<std::string> lawNames() {
  std::vector<std::string> names;
  for (const Law* l : kLaws) names.push_back(l->name);
  return names;
}

ActiveLaw activate(const std::string& name, const std::string& where) {
  const Law* law = findLaw(name);
  if (!law) {
    std::string known;
    for (const auto& n : lawNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError(
        where,
        "unknown law \"" + name + "\" (did you mean \"" + closestName(name, lawNames()) + "\"? known: " + known + ")");
  }
  ActiveLaw a;
  a.law = law;
  a.label = name;
  for (const ParamSpec& s : law->params) {
    a.params.push_back(s.defaultValue);
    a.info.push_back({s.name, s.unit, s.lo, s.hi});
  }
  return a;
}

const ActiveLaw& defaultLaw(LawKind kind) {
  CAROM_DEMAND(kind == LawKind::CushionImpact || kind == LawKind::BallImpact);
  static const ActiveLaw cushion = activate(laws::han2005.name), ball = activate(laws::han2005_ball.name);
  return kind == LawKind::BallImpact ? ball : cushion;
}

}  // namespace carom
