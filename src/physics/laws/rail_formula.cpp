// Han's cushion impact (Eq. 12-23) with e and mu written as formulas in the scene
// (carom/physics/rail_formula.h): the free form of Eq. 26 and 27.
//
// Thread safety. A muparser object writes while it evaluates (the variables it reads live at
// fixed addresses, and its stack is a member), and models copied from one another share the
// law's data, while the cushion rule receives only `const Model&`. So the shared data is
// immutable (the expressions, compiled once at load time to report errors there, and a serial
// number), and each thread evaluates its own compiled copy: a small thread-local cache keyed by
// the serial, filled on a thread's first impact with that law (a few microseconds) and then a
// lookup among a handful of entries per impact. Serials are never reused, so a freed law's
// entry can only be evicted, never mistaken for another's.
#include "carom/physics/rail_formula.h"

#include <muParser.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "carom/core/error.h"
#include "carom/physics/impact.h"
#include "physics/laws/formula_parser.h"

namespace carom::laws {
extern const Law rail_formula;
}

namespace carom {

namespace {

const char* const kVarNames[] = {"vn", "vt", "theta"};

// what the scene gave, shared by every copy of the model (never written after construction)
struct RailFormulaData {
  RailFormulaSpec spec;  // an empty e or mu: Han's Eq. 26 / 27
  std::string where;     // the scene location, for errors
  std::uint64_t serial = 0;
};

// one thread's compiled copy of a RailFormulaData
struct Evaluator {
  std::uint64_t serial = 0;
  double vars[3] = {0.0, 0.0, 0.0};  // vn, vt, theta
  std::vector<double> params;
  mu::Parser e, mu;
};

std::atomic<std::uint64_t> nextSerial{1};

// compiles `expr` into p against ev's variables; throws InputError at `where`
void compile(mu::Parser& p, const std::string& expr, Evaluator& ev, const RailFormulaSpec& spec,
             const std::string& where) {
  compileFormula(p, expr, kVarNames, ev.vars, spec.paramNames, ev.params.data(), where);
}

std::unique_ptr<Evaluator> compileAll(const RailFormulaData& d) {
  auto ev = std::make_unique<Evaluator>();
  ev->serial = d.serial;
  ev->params = d.spec.paramValues;
  if (!d.spec.e.empty()) compile(ev->e, d.spec.e, *ev, d.spec, d.where + ".e");
  if (!d.spec.mu.empty()) compile(ev->mu, d.spec.mu, *ev, d.spec, d.where + ".mu");
  return ev;
}

// entries per thread: a fit holds a few models at once (one per candidate), more only thrash
// by recompiling, which is slower but still right
constexpr size_t kCacheSize = 8;

Evaluator& evaluatorFor(const RailFormulaData& d) {
  thread_local std::vector<std::unique_ptr<Evaluator>> cache;
  for (auto& ev : cache)
    if (ev->serial == d.serial) return *ev;
  if (cache.size() >= kCacheSize) cache.erase(cache.begin());
  cache.push_back(compileAll(d));
  return *cache.back();
}

// a formula's value, which must be finite and in [0, 1]
double evaluate(mu::Parser& p, const Evaluator& ev, const RailFormulaData& d, const char* key,
                const std::string& expr) {
  double x = NAN;
  try {
    x = p.Eval();
  } catch (const mu::Parser::exception_type& err) {
    throw formulaError(d.where + "." + key, expr, err.GetMsg());
  }
  if (!(x >= 0.0 && x <= 1.0)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " gives %s = %g at vn = %.4g m/s, theta = %.4g rad; it must lie in [0, 1]", key, x,
                  ev.vars[0], ev.vars[2]);
    const double excess = std::isfinite(x) ? std::max(x - 1.0, -x) : 1.0;
    throw FormulaRangeError(d.where + "." + key, "formula \"" + expr + "\"" + buf, excess);
  }
  return x;
}

void apply(const BallSpec& ball, const PhysicsParams& base, const double* p, const void* data, const Vec2& n,
           BallState& b) {
  // activated without a scene (carom law): the law is Han's Eq. 26 / 27
  if (!data) {
    hanCushionImpact(ball, base.eps, NAN, NAN, b.v, b.w, n);
    return;
  }
  const auto& d = *static_cast<const RailFormulaData*>(data);
  Evaluator& ev = evaluatorFor(d);
  // the variables as Han Eq. 26 / 27 read them: the centre's normal approach speed, the
  // incidence from the normal
  const double vn = std::max(b.v.dot(n), 0.0);
  const double vt = (b.v - b.v.dot(n) * n).norm();
  ev.vars[0] = vn, ev.vars[1] = vt, ev.vars[2] = std::atan2(vt, vn);
  for (size_t i = 0; i < ev.params.size(); ++i) ev.params[i] = p[i];
  // an empty formula: NaN, which hanCushionImpact reads as Han's Eq. 26 / 27
  const double e = d.spec.e.empty() ? NAN : evaluate(ev.e, ev, d, "e", d.spec.e);
  const double mu = d.spec.mu.empty() ? NAN : evaluate(ev.mu, ev, d, "mu", d.spec.mu);
  hanCushionImpact(ball, base.eps, e, mu, b.v, b.w, n);
}

}  // namespace

ActiveLaw makeRailFormulaLaw(const RailFormulaSpec& spec, const std::string& where) {
  for (const std::string& name : spec.paramNames)
    for (const char* v : kVarNames)
      if (name == v)
        throw InputError(where + ".params." + name, "parameter name clashes with the variable \"" + name + "\"");
  auto d = std::make_shared<RailFormulaData>();
  d->spec = spec;
  d->where = where;
  d->serial = nextSerial++;
  compileAll(*d);  // errors now, at load time
  ActiveLaw a;
  a.law = &laws::rail_formula;
  a.label = "rail_formula";
  a.params = spec.paramValues;
  for (size_t i = 0; i < spec.paramNames.size(); ++i)
    a.info.push_back({spec.paramNames[i], "", spec.bounds[i].first, spec.bounds[i].second});
  a.data = d;
  return a;
}

namespace {
// the scene entry: {"name": "rail_formula", "params", "bounds", "e": "...", "mu": "..."}; either
// formula may be left to Han's
constexpr SceneKey kSceneKeys[] = {{"e", false}, {"mu", false}};

ActiveLaw fromScene(const SceneLawText& text, const std::string& where) {
  RailFormulaSpec spec;
  if (!text.exprs[0].empty()) spec.e = text.exprs[0].front();
  if (!text.exprs[1].empty()) spec.mu = text.exprs[1].front();
  spec.paramNames = text.paramNames;
  spec.paramValues = text.paramValues;
  spec.bounds = text.bounds;
  return makeRailFormulaLaw(spec, where);
}
}  // namespace

namespace laws {
extern const Law rail_formula{
    .name = "rail_formula",
    .summary = "Han's cushion law with e and mu written as formulas of vn, vt, theta in the scene",
    .kind = LawKind::CushionImpact,
    .params = {},
    .source = "Han (2005) Eq. 12-23, with Eq. 26 / 27 user-defined",
    .cushion = apply,
    .candidate = false,
    .sceneKeys = kSceneKeys,
    .fromScene = fromScene};
}  // namespace laws

}  // namespace carom
