// a motion effect given as formulas in the scene (carom/physics/formula.h)
#include "carom/physics/formula.h"

#include <muParser.h>

#include <array>

#include "carom/core/error.h"
#include "physics/laws/formula_parser.h"

namespace carom::laws {
extern const Law formula;
}

namespace carom {
namespace {

// compiled expressions with the variables they read. Evaluation writes the variables (and
// muparser's stack), so one object serves one shot at a time: the scene's copy is parsed once to
// report errors at load time, and every shot evaluates its own copy (`copyForShot`).
struct Compiled {
  mutable std::array<double, 15> vars{};
  mutable std::vector<double> params;
  std::vector<std::unique_ptr<mu::Parser>> force, torque;
  FormulaSpec spec;   // what was compiled, to compile it again
  std::string where;  // the scene location, for errors
};

const char* const kVarNames[] = {"x", "y", "vx", "vy", "wx",      "wy",      "wz",      "speed",
                                 "t", "m", "R",  "g",  "sliding", "rolling", "spinning"};

std::unique_ptr<mu::Parser> compile(const std::string& expr, Compiled& c, const std::vector<std::string>& names,
                                    const std::string& where) {
  auto p = std::make_unique<mu::Parser>();
  compileFormula(*p, expr, kVarNames, c.vars.data(), names, c.params.data(), where);
  return p;
}

Wrench evalFormula(const BallView& b, const double* p, const void* data) {
  const auto& c = *static_cast<const Compiled*>(data);
  const BallState& s = b.s;
  c.vars = {s.p.x(),
            s.p.y(),
            s.v.x(),
            s.v.y(),
            s.w.x(),
            s.w.y(),
            s.w.z(),
            s.v.norm(),
            b.t,
            b.m,
            b.R,
            b.g,
            double(s.phase == Phase::Sliding),
            double(s.phase == Phase::Rolling),
            double(s.phase == Phase::Spinning)};
  for (size_t i = 0; i < c.params.size(); ++i) c.params[i] = p[i];
  Wrench w;
  for (size_t i = 0; i < c.force.size() && i < 2; ++i) w.F[int(i)] = c.force[i]->Eval();
  for (size_t i = 0; i < c.torque.size(); ++i) w.T[int(i)] = c.torque[i]->Eval();
  return w;
}

// every expression of c.spec compiled against c's own variables
void compileAll(Compiled& c) {
  const FormulaSpec& spec = c.spec;
  c.params = spec.paramValues;
  for (size_t i = 0; i < spec.force.size(); ++i)
    c.force.push_back(compile(spec.force[i], c, spec.paramNames, c.where + ".force[" + std::to_string(i) + "]"));
  for (size_t i = 0; i < spec.torque.size(); ++i)
    c.torque.push_back(compile(spec.torque[i], c, spec.paramNames, c.where + ".torque[" + std::to_string(i) + "]"));
}

// a private copy for one shot: the parsers hold the addresses of their variables, so a copy is
// compiled anew (a few microseconds per expression, once per shot)
std::shared_ptr<void> copyForShot(const void* data) {
  const auto& from = *static_cast<const Compiled*>(data);
  auto c = std::make_shared<Compiled>();
  c->spec = from.spec;
  c->where = from.where;
  compileAll(*c);
  return c;
}

}  // namespace

ActiveLaw makeFormulaLaw(const FormulaSpec& spec, const std::string& where) {
  if (spec.force.size() < 2 && spec.torque.empty())
    throw InputError(where, "a formula effect needs \"force\" (2 expressions) and/or \"torque\" (3 expressions)");
  if (!spec.force.empty() && spec.force.size() != 2 && spec.force.size() != 3)
    throw InputError(where + ".force", "expected 2 or 3 expressions");
  if (!spec.torque.empty() && spec.torque.size() != 3) throw InputError(where + ".torque", "expected 3 expressions");
  for (const auto& n : spec.paramNames)
    for (const char* v : kVarNames)
      if (n == v)
        throw InputError(where + ".params." + n, "parameter name clashes with the state variable \"" + n + "\"");
  auto c = std::make_shared<Compiled>();
  c->spec = spec;
  c->where = where;
  compileAll(*c);
  ActiveLaw a;
  a.law = &laws::formula;
  a.label = "formula";
  a.params = spec.paramValues;
  for (size_t i = 0; i < spec.paramNames.size(); ++i)
    a.info.push_back({spec.paramNames[i], "", spec.bounds[i].first, spec.bounds[i].second});
  a.data = c;
  return a;
}

namespace {
// the scene entry: {"name": "formula", "params", "bounds", "force": [...], "torque": [...]}
constexpr SceneKey kSceneKeys[] = {{"force", true}, {"torque", true}};

ActiveLaw fromScene(const SceneLawText& text, const std::string& where) {
  FormulaSpec spec;
  spec.force = text.exprs[0];
  spec.torque = text.exprs[1];
  spec.paramNames = text.paramNames;
  spec.paramValues = text.paramValues;
  spec.bounds = text.bounds;
  return makeFormulaLaw(spec, where);
}
}  // namespace

namespace laws {
extern const Law formula{.name = "formula",
                         .summary = "force and torque written as formulas in the scene",
                         .kind = LawKind::Motion,
                         .params = {},
                         .source = "user-defined",
                         .motion = evalFormula,
                         .shotData = copyForShot,
                         .dissipative = false,
                         .sceneKeys = kSceneKeys,
                         .fromScene = fromScene};
}  // namespace laws

}  // namespace carom
