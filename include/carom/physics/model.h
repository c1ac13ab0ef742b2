// The constant part of a simulation: table, ball constants, baseline parameters, laws (STYLE §1).
#pragma once
#include <cmath>
#include <span>
#include <string>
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

// Baseline parameters of Han (2005), Table 1, with the names of docs/conventions.md.
// e_rail / mu_rail: NaN selects the paper's empirical laws Eq. 26 / Eq. 27.
struct PhysicsParams {
  double mu_cloth = 0.069;  // ball-cloth Coulomb friction, -
  double M_z = 3.82e-4;     // cloth spin friction moment, N m (Han Eq. 5)
  double M_R = 3.8e-4;      // rolling resistance moment, N m (Han Eq. 8)
  double e_ball = 0.98;     // ball-ball restitution, -
  double eps = 0.00925;     // cushion contact height above the ball centre, m
  double g = 9.81;          // gravity, m/s^2
  double e_rail = NAN;      // constant rail restitution, or NaN for Han Eq. 26
  double mu_rail = NAN;     // constant rail friction, or NaN for Han Eq. 27
  double cue_mass = 0.54;   // cue mass for cue-speed strikes, kg
  double e_tip = 0.75;      // cue tip restitution for cue-speed strikes, -
};

// Every named baseline parameter with its unit and bounds, in a fixed order.
std::span<const ParamSpec> baselineParamSpecs();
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

  // derived constants of the baseline motion (Han Eq. 6-8)
  double slideDecel() const { return params.mu_cloth * params.g; }                    // |dv/dt| sliding
  double rollDecel() const { return 5.0 / 7.0 * params.M_R / (ball.m * ball.R); }     // Eq. 7
  double spinDecel() const { return 2.5 * params.M_z / (ball.m * ball.R * ball.R); }  // Eq. 6
  double thetaA() const { return std::asin(params.eps / ball.R); }                    // Fig. 5
};

// Presets of docs/conventions.md §1. Throws InputError for an unknown name (with the closest known name).
Table tablePreset(const std::string& name, const std::string& where = "");
BallSpec ballPreset(const std::string& name, const std::string& where = "");
PhysicsParams physicsPreset(const std::string& name, const std::string& where = "");
const std::vector<std::string>& presetNames();

}  // namespace carom
