// Whether `empirical --fit`'s physics block is safe to paste (empirical.h): the shots it came
// from, simulated from their scenes' own strikes as `carom compare` does (no strike fit), under
// the scenes' physics and under the block. A block that makes the summed RMSE worse is refused.
#include <cmath>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/empirical.h"
#include "carom/io/scene_json.h"

namespace carom {
namespace {
// the case's model with its impact laws replaced by the block's laws
Model withBlock(const Model& model, const nlohmann::json& block) {
  Model out = model;
  for (const nlohmann::json& e : block["physics"]["effects"]) {
    ActiveLaw a = activate(e["name"].get<std::string>(), "physics.json");
    for (size_t k = 0; k < a.info.size(); ++k)
      if (e["params"].contains(a.info[k].name)) a.params[k] = e["params"][a.info[k].name].get<double>();
    std::erase_if(out.laws, [&](const ActiveLaw& x) { return x.law && x.law->kind == a.law->kind; });
    out.laws.push_back(a);
  }
  return out;
}
}  // namespace

PhysicsCheck checkEmpiricalPhysics(const std::vector<FitCase>& cases, const std::vector<std::optional<Strike>>& strikes,
                                   const EmpiricalResult& r) {
  PhysicsCheck pc;
  if (!r.lawsFitted) return pc;
  const nlohmann::json block = empiricalPhysics(r);
  double before = 0.0, after = 0.0;
  for (size_t i = 0; i < cases.size(); ++i) {
    if (i >= strikes.size() || !strikes[i]) continue;  // compare would need a strike fit
    Scene sc;
    sc.source = cases[i].name;
    sc.model = cases[i].model;
    sc.initial = cases[i].before;
    sc.strike = strikes[i];
    sc.cueBall = strikes[i]->ball;
    const double rb = compareScene(sc, cases[i].measured).comparison.rmse;
    sc.model = withBlock(cases[i].model, block);
    const double ra = compareScene(sc, cases[i].measured).comparison.rmse;
    if (!std::isfinite(rb) || !std::isfinite(ra)) continue;
    before += rb * rb, after += ra * ra;
    ++pc.shots;
  }
  if (pc.shots == 0) return pc;
  pc.checked = true;
  pc.rmseBefore = std::sqrt(before / pc.shots);
  pc.rmseAfter = std::sqrt(after / pc.shots);
  pc.refused = pc.rmseAfter > pc.rmseBefore;
  return pc;
}

}  // namespace carom
