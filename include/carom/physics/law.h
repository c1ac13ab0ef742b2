// The seam for new physics (docs/conventions.md §5, STYLE §3): a law is a plain struct — name, parameter
// table, function pointers — defined in one .cpp under src/physics/laws/ and listed once in
// src/physics/laws/law_list.inc. A scene turns a law on by name; fitting sees its parameters.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "carom/core/params.h"
#include "carom/core/vec.h"
#include "carom/physics/state.h"

namespace carom {

struct BallSpec;
struct PhysicsParams;
struct Model;
struct Strike;

enum class LawKind {
  Motion,         // force and torque at the ball centre, added to the cloth's
  CushionImpact,  // the ball-cushion impact rule (han2005, Han Eq. 12-27, by default)
  BallImpact,     // the ball-ball impact rule (han2005_ball, Han Eq. 9-11, by default)
  CueStrike,      // changes how the cue strike becomes v and w
};
const char* lawKindName(LawKind k);  // "motion", "cushion_impact", "ball_impact", "shot"

// Force F (N) and torque T (N m) at the ball centre, table frame.
struct Wrench {
  Vec3 F = Vec3::Zero();
  Vec3 T = Vec3::Zero();
};

// What a motion effect sees of one ball.
struct BallView {
  const BallState& s;
  double m;  // mass, kg
  double R;  // radius, m
  double g;  // gravity, m/s^2
  double t;  // time, s
};

// Motion: a local shape of the bed (bed_dip): which of the law's parameters hold its centre,
// depth and width, so the diagnosis can start its fit where the data show a local force
// (candidate_seeds.h) and read a verdict naming it as a place on the table.
struct LocalBed {
  int x0 = -1, y0 = -1;  // centre, m
  int depth = -1;        // depth at the centre, m (< 0: a bump)
  int sigma = -1;        // width, m
};

// A cushion law's rail restitution as a function of the normal approach speed alone, as the law
// states it about itself (Law::restitution): for figures, and for the check of the speeds where
// Han's Eq. 26 was measured (rail_range.h).
struct RailRestitution {
  enum class Form {
    Unknown,    // not a function of vn alone, or the law does not say
    HanEq26,    // Han's Eq. 26 itself (impact.h hanRailRestitution)
    Quadratic,  // e = c[0] + c[1] vn + c[2] vn^2 (a constant: c[1] = c[2] = 0)
  };
  Form form = Form::Unknown;
  double c[3] = {0.0, 0.0, 0.0};  // Quadratic: coefficients, -, s/m, s^2/m^2
  std::string text;               // Quadratic: the law in words, for a legend
  // Quadratic: e at vn (m/s), unclamped
  double at(double vn) const { return c[0] + c[1] * vn + c[2] * vn * vn; }
};

// One key of the scene entry of a law defined by the scene's text (Law::sceneKeys).
struct SceneKey {
  const char* name;  // the JSON key
  bool list;         // an array of expressions (else one expression)
};

// The text a scene gives for such a law: per Law::sceneKeys entry its expressions (none when the
// key is absent), and the named parameters of "params" and "bounds".
struct SceneLawText {
  std::vector<std::vector<std::string>> exprs;
  std::vector<std::string> paramNames;
  std::vector<double> paramValues;
  std::vector<std::pair<double, double>> bounds;  // per parameter
};

struct ActiveLaw;

struct Law {
  const char* name;
  const char* summary;
  LawKind kind;
  std::span<const ParamSpec> params;
  const char* source = "";  // where the formula comes from
  // Motion: the wrench on one ball. `data` is the law's per-scene data (formula effects).
  Wrench (*motion)(const BallView& ball, const double* p, const void* data) = nullptr;
  // Motion, for a law whose evaluation writes into its data (a formula's variables, the
  // parser's stack): a private copy of `data` for one shot, which the evolver passes to `motion`
  // instead. Models copied from one another share `data`, so without the copy two shots run on
  // different threads would race. nullptr: `motion` only reads `data`.
  std::shared_ptr<void> (*shotData)(const void* data) = nullptr;
  // CushionImpact: replace v, w of `b` hitting the cushion whose outward normal is n. `data` is
  // the law's per-scene data (rail_formula's expressions; nullptr when the law was activated
  // without a scene, e.g. by `carom law`); the law must not write into it.
  void (*cushion)(const BallSpec& ball, const PhysicsParams& base, const double* p, const void* data, const Vec2& n,
                  BallState& b) = nullptr;
  // BallImpact: replace v, w of both balls at contact (b1 at p1 touching b2 at p2).
  void (*ballBall)(const BallSpec& ball, const PhysicsParams& base, const double* p, BallState& b1,
                   BallState& b2) = nullptr;
  // CueStrike: adjust the just-struck ball (squirt, swerve) given the strike.
  void (*shot)(const Model& model, const Strike& strike, const double* p, BallState& b) = nullptr;
  bool dissipative = true;  // Motion: never adds kinetic energy (checked over the registry)
  // Motion: the wrench is the same for every ball state and time (a slope); the general
  // evolver then evaluates it once per shot
  bool uniform = false;
  // a candidate of the diagnosis (false: a law meant to carry what is measured from the data,
  // such as rail_quadratic from `carom empirical --fit`, whose many coefficients a global fit
  // of one shot cannot pin down)
  bool candidate = true;
  // Motion: the law is a local shape of the bed (its parameters' roles); nullptr: it is not
  const LocalBed* local = nullptr;
  // CushionImpact, optional: the rail restitution the law applies with these values, when it
  // can say (nullptr: RailRestitution::Form::Unknown)
  RailRestitution (*restitution)(const PhysicsParams& base, const double* p) = nullptr;
  // A law defined by the scene's text (formula, rail_formula): the keys its scene entry takes
  // beyond name, params and bounds, and the builder of the enabled law from what the scene gives
  // (`where`: the scene location, for errors). nullptr: a law enabled by name (activate). The
  // scene writer copies such a law's entry from the scene it came from.
  std::span<const SceneKey> sceneKeys = {};
  ActiveLaw (*fromScene)(const SceneLawText& text, const std::string& where) = nullptr;
};

// A parameter of an enabled law: its name, unit and bounds (from the law's ParamSpec table, or
// from the scene for a formula effect).
struct ParamInfo {
  std::string name;
  std::string unit;
  double lo = 0.0;
  double hi = 0.0;
};

// An enabled law with its parameter values (in the order of `info`).
struct ActiveLaw {
  const Law* law = nullptr;
  std::vector<double> params;
  std::vector<ParamInfo> info;
  std::shared_ptr<const void> data;  // per-scene data (a compiled formula), may be empty
  std::string label;                 // name as written in the scene
};

// The registry, in list order (fixed, so output is reproducible).
std::span<const Law* const> registeredLaws();
// The law called `name`, or nullptr.
const Law* findLaw(const std::string& name);
// Names of every registered law (for "did you mean" and listings).
std::vector<std::string> lawNames();

// An ActiveLaw with default parameters. Throws InputError for an unknown name.
ActiveLaw activate(const std::string& name, const std::string& where = "");

// The law of an impact kind that applies when no enabled law replaces it: the registered
// han2005 (CushionImpact) or han2005_ball (BallImpact), without per-scene data. Both read their
// values from the baseline (PhysicsParams eps, e_rail, mu_rail, e_ball).
const ActiveLaw& defaultLaw(LawKind kind);

}  // namespace carom
