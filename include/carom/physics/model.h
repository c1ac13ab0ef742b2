// The constant part of a simulation: table, ball constants, baseline parameters, laws (STYLE §1).
#pragma once
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "carom/core/params.h"
#include "carom/physics/law.h"
#include "carom/table/table.h"

namespace carom {

// Ball constants shared by all balls of a set.
struct BallSpec {
  double R = 0.03275;                                 // radius, m
  double m = 0.230;                                   // mass, kg
  double inertia() const { return 0.4 * m * R * R; }  // I = 2/5 m R^2, kg m^2
};

// Baseline parameters of Han (2005), Table 1, with the names of docs/conventions.md: one double
// field per row of baseline_param_list.inc (mu_cloth, M_z, M_R, e_ball, eps, g, e_rail, mu_rail,
// cue_mass, e_tip), each defaulting to the han2005 preset's value. e_rail / mu_rail: NaN selects
// the paper's empirical laws Eq. 26 / Eq. 27.
struct PhysicsParams {
#define CAROM_BASELINE_PARAM(id, def, ...) double id = def;
#include "carom/physics/baseline_param_list.inc"
#undef CAROM_BASELINE_PARAM
};

// The impact rule a parameter (or a law) belongs to: a law that replaces the rule leaves the
// rule's own parameters unused, and two diagnosis candidates of one rule do not combine.
enum class ImpactGroup { None, Cushion, Ball };

// Han's empirical rail laws, which a NaN rail constant stands for (impact.h hanRailLaw).
enum class HanRailLaw { None, Eq26, Eq27 };

// One row of baseline_param_list.inc: a baseline parameter and every role it plays.
struct BaselineParam {
  ParamSpec spec;                  // name, han2005 default, unit, bounds, meaning (null value: the default)
  double PhysicsParams::*member;   // where a Model keeps it
  int candidateOrder = 0;          // > 0: a diagnosis candidate, tried and listed in this order; 0: not one
  bool fitByDefault = false;       // freed by `carom fit` when no --params are given
  ImpactGroup group = ImpactGroup::None;  // the impact rule it belongs to (None: every rule uses it)
  HanRailLaw nanLaw = HanRailLaw::None;   // the empirical law its NaN default selects
  double fitStart = NAN;           // where a fit starts when the value is NaN (an empirical law)
};

// Every baseline parameter, in the table's fixed order.
std::span<const BaselineParam> baselineParams();
// Their ParamSpecs, in the same order.
std::span<const ParamSpec> baselineParamSpecs();
// The row of the parameter called `name`, or nullptr.
const BaselineParam* findBaselineParam(std::string_view name);
// The diagnosis candidates among them, in candidateOrder.
std::vector<const BaselineParam*> baselineCandidates();
// Address of the parameter called `name` in p, or nullptr.
double* paramByName(PhysicsParams& p, std::string_view name);
double paramByName(const PhysicsParams& p, std::string_view name);

struct Model {
  Table table;
  BallSpec ball;
  PhysicsParams params;
  std::string physicsPreset = "han2005";
  // the laws the scene turns on, in scene order (docs/conventions.md §5); an impact kind that
  // none of them replaces keeps its default law (impactLaw)
  std::vector<ActiveLaw> laws;

  // the law of a kind the scene turns on (the last one given wins), or nullptr
  const ActiveLaw* activeImpact(LawKind kind) const {
    const ActiveLaw* out = nullptr;
    for (const ActiveLaw& l : laws)
      if (l.law->kind == kind) out = &l;
    return out;
  }
  // the impact law of a kind that applies: the scene's, else the default (han2005 for
  // CushionImpact, han2005_ball for BallImpact)
  const ActiveLaw& impactLaw(LawKind kind) const {
    const ActiveLaw* on = activeImpact(kind);
    return on ? *on : defaultLaw(kind);
  }
  // the rail restitution of the cushion law that applies, as the law states it (Law::restitution)
  RailRestitution railRestitution() const {
    const ActiveLaw& l = impactLaw(LawKind::CushionImpact);
    return l.law && l.law->restitution ? l.law->restitution(params, l.params.data()) : RailRestitution{};
  }
  bool hasMotionEffects() const {
    for (const ActiveLaw& l : laws)
      if (l.law->kind == LawKind::Motion) return true;
    return false;
  }
  const ActiveLaw* find(const std::string& name) const {
    for (const ActiveLaw& l : laws)
      if (l.label == name) return &l;
    return nullptr;
  }

  // derived constants of the baseline motion (Han Eq. 6-8), the one derivation both evolvers use
  double slideDecel() const { return params.mu_cloth * params.g; }                    // |dv/dt| sliding
  double slideSpinDecel() const { return 2.5 * slideDecel() / ball.R; }               // |dw/dt| sliding, 5 mu g / (2R)
  double rollDecel() const { return 5.0 / 7.0 * params.M_R / (ball.m * ball.R); }     // Eq. 7
  double rollSpinDecel() const { return rollDecel() / ball.R; }                       // |dw/dt| rolling (w = v / R)
  double spinDecel() const { return 2.5 * params.M_z / (ball.m * ball.R * ball.R); }  // Eq. 6
  double thetaA() const { return std::asin(params.eps / ball.R); }                    // Fig. 5
};

// Presets of docs/conventions.md §1. Throws InputError for an unknown name (with the closest known name).
Table tablePreset(const std::string& name, const std::string& where = "");
BallSpec ballPreset(const std::string& name, const std::string& where = "");
PhysicsParams physicsPreset(const std::string& name, const std::string& where = "");
const std::vector<std::string>& presetNames();

}  // namespace carom
