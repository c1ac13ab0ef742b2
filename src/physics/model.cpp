#include "carom/physics/model.h"

#include <array>
#include <limits>

#include "carom/core/error.h"

namespace carom {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// order fixes the order of reports and of fitted parameter vectors
constexpr std::array<ParamSpec, 10> kBaseline = {{
    {"mu_cloth", 0.069, "-", 0.0, 1.0, "ball-cloth sliding friction (Han Eq. 4)"},
    {"M_z", 3.82e-4, "N m", 0.0, 0.05, "cloth spin friction moment (Han Eq. 5)"},
    {"M_R", 3.8e-4, "N m", 0.0, 0.05, "rolling resistance moment (Han Eq. 8)"},
    {"e_ball", 0.98, "-", 0.0, 1.0, "ball-ball restitution (Han Eq. 10)"},
    {"eps", 0.00925, "m", 0.0, 0.03, "cushion contact height above the ball centre (Fig. 5)"},
    {"g", 9.81, "m/s^2", 0.1, 100.0, "gravity"},
    {"e_rail", kNaN, "-", 0.0, 1.0, "constant rail restitution (absent: Han Eq. 26)"},
    {"mu_rail", kNaN, "-", 0.0, 2.0, "constant rail friction (absent: Han Eq. 27)"},
    {"cue_mass", 0.54, "kg", 0.01, 10.0, "cue mass (cue-speed strikes)"},
    {"e_tip", 0.75, "-", 0.0, 1.0, "cue tip restitution (cue-speed strikes)"},
}};
}  // namespace

std::span<const ParamSpec> baselineParamSpecs() { return kBaseline; }

double* paramByName(PhysicsParams& p, std::string_view name) {
  if (name == "mu_cloth") return &p.mu_cloth;
  if (name == "M_z") return &p.M_z;
  if (name == "M_R") return &p.M_R;
  if (name == "e_ball") return &p.e_ball;
  if (name == "eps") return &p.eps;
  if (name == "g") return &p.g;
  if (name == "e_rail") return &p.e_rail;
  if (name == "mu_rail") return &p.mu_rail;
  if (name == "cue_mass") return &p.cue_mass;
  if (name == "e_tip") return &p.e_tip;
  return nullptr;
}

double paramByName(const PhysicsParams& p, std::string_view name) {
  double* v = paramByName(const_cast<PhysicsParams&>(p), name);
  return v ? *v : kNaN;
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
