#include "carom/physics/model.h"

#include <algorithm>
#include <array>
#include <iterator>
#include <limits>

#include "carom/core/error.h"

namespace carom {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// baseline_param_list.inc, the one list of the baseline parameters
constexpr BaselineParam kBaseline[] = {
#define CAROM_BASELINE_PARAM(id, def, unit, lo, hi, summary, ...) \
  BaselineParam{.spec = {#id, def, unit, lo, hi, summary}, .member = &PhysicsParams::id __VA_OPT__(, ) __VA_ARGS__},
#include "carom/physics/baseline_param_list.inc"
#undef CAROM_BASELINE_PARAM
};

constexpr std::array<ParamSpec, std::size(kBaseline)> specsOf() {
  std::array<ParamSpec, std::size(kBaseline)> out{};
  for (size_t i = 0; i < out.size(); ++i) out[i] = kBaseline[i].spec;
  return out;
}
constexpr std::array<ParamSpec, std::size(kBaseline)> kBaselineSpecs = specsOf();
}  // namespace

std::span<const BaselineParam> baselineParams() { return kBaseline; }

std::span<const ParamSpec> baselineParamSpecs() { return kBaselineSpecs; }

const BaselineParam* findBaselineParam(std::string_view name) {
  for (const BaselineParam& b : kBaseline)
    if (name == b.spec.name) return &b;
  return nullptr;
}

std::vector<const BaselineParam*> baselineCandidates() {
  std::vector<const BaselineParam*> out;
  for (const BaselineParam& b : kBaseline)
    if (b.candidateOrder > 0) out.push_back(&b);
  std::stable_sort(out.begin(), out.end(),
                   [](const BaselineParam* a, const BaselineParam* b) { return a->candidateOrder < b->candidateOrder; });
  return out;
}

double* paramByName(PhysicsParams& p, std::string_view name) {
  const BaselineParam* b = findBaselineParam(name);
  return b ? &(p.*(b->member)) : nullptr;
}

double paramByName(const PhysicsParams& p, std::string_view name) {
  const BaselineParam* b = findBaselineParam(name);
  return b ? p.*(b->member) : kNaN;
}

const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names = {"han2005", "match"};
  return names;
}

namespace {
void checkPreset(const std::string& name, const std::string& where) {
  for (const auto& n : presetNames())
    if (n == name) return;
  throw InputError(where,
                   "unknown preset \"" + name + "\" (known: han2005, match; did you mean \"" +
                       closestName(name, presetNames()) + "\"?)");
}
}  // namespace

Table tablePreset(const std::string& name, const std::string& where) {
  checkPreset(name, where);
  Table t;
  t.preset = name;
  if (name == "match") {
    t.length = 2.84;
    t.width = 1.42;
  } else {
    t.length = 2.54;
    t.width = 1.27;
  }
  return t;
}

BallSpec ballPreset(const std::string& name, const std::string& where) {
  checkPreset(name, where);
  if (name == "match") return {0.03075, 0.210};
  return {0.03275, 0.230};
}

PhysicsParams physicsPreset(const std::string& name, const std::string& where) {
  checkPreset(name, where);
  PhysicsParams p;
  if (name == "match") p.eps = 0.00625;  // 37 mm nose with 61.5 mm balls (docs/conventions.md §1)
  return p;
}

}  // namespace carom
