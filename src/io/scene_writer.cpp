#include "carom/io/scene_writer.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"

namespace carom {
namespace {
using nlohmann::json;

// the shot block of a strike; the strength as the ball speed it gives
json shotJson(const Model& model, const std::vector<std::string>& ids, const Strike& strike) {
  State s;
  s.ids = ids;
  s.balls.resize(ids.size());
  double speed = 0.0;
  if (strike.speed) {
    speed = *strike.speed;
  } else {
    // a cue speed or an impulse: the speed it gives (the strike replaces v and w)
    applyStrike(model, strike, s, "shot");
    speed = s.balls[size_t(strike.ball)].v.norm();
  }
  return {{"ball", ids[size_t(strike.ball)]}, {"speed", speed},
          {"aim_deg", strike.aimDeg},         {"side", strike.side},
          {"height", strike.height},          {"elevation_deg", strike.elevationDeg}};
}

// physics: preset, the parameters that differ from it, the laws in model order
json physicsJson(const Model& model, const json& original) {
  json p;
  p["preset"] = model.physicsPreset;
  const PhysicsParams preset = physicsPreset(model.physicsPreset);
  json params = json::object();
  for (const ParamSpec& s : baselineParamSpecs()) {
    const double v = paramByName(model.params, s.name);
    const double d = paramByName(preset, s.name);
    if (std::isnan(v)) continue;  // the paper's law (e_rail, mu_rail)
    if (!(v == d)) params[s.name] = v;
  }
  if (!params.empty()) p["params"] = params;
  // laws defined by the scene's text (Law::fromScene: formula, rail_formula) are taken from the
  // scene in order: their expressions live only there
  auto fromScene = [](const std::string& name) {
    const Law* l = findLaw(name);
    return l && l->fromScene;
  };
  std::map<std::string, std::vector<json>> written;
  if (original.is_object() && original.contains("effects") && original["effects"].is_array())
    for (const json& e : original["effects"])
      if (e.is_object() && e.contains("name") && e["name"].is_string() && fromScene(e["name"].get<std::string>()))
        written[e["name"].get<std::string>()].push_back(e);
  std::map<std::string, size_t> next;
  json effects = json::array();
  for (const ActiveLaw& a : model.laws) {
    json e;
    const std::string name = a.law ? a.law->name : a.label;
    if (fromScene(name)) {
      const std::vector<json>& list = written[name];
      if (next[name] >= list.size()) continue;  // not from this scene: cannot be written
      e = list[next[name]++];
    } else {
      e["name"] = name;
    }
    json ps = json::object();
    for (size_t k = 0; k < a.info.size() && k < a.params.size(); ++k) ps[a.info[k].name] = a.params[k];
    if (!ps.empty()) e["params"] = ps;
    effects.push_back(e);
  }
  if (!effects.empty()) p["effects"] = effects;
  return p;
}
}  // namespace

json sceneWithStrike(const std::string& sceneText, const std::string& source, const Model& model,
                     const std::vector<std::string>& ids, const Strike& strike) {
  json j = json::parse(sceneText, nullptr, false);
  if (!j.is_object()) throw InputError(source, "not a scene (expected a JSON object)");
  if (strike.ball < 0 || size_t(strike.ball) >= ids.size()) throw InputError(source, "the strike names no ball");
  j["shot"] = shotJson(model, ids, strike);
  j["physics"] = physicsJson(model, j.contains("physics") ? j["physics"] : json::object());
  // the struck ball's own velocity and spin are replaced by the strike
  return j;
}

namespace {
std::string readSceneText(const std::string& scenePath) {
  std::ifstream in(scenePath, std::ios::binary);
  if (!in) throw InputError(scenePath, "cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

void writeSceneWithStrike(const std::string& scenePath, const std::string& outPath, const Model& model,
                          const std::vector<std::string>& ids, const Strike& strike) {
  const json j = sceneWithStrike(readSceneText(scenePath), scenePath, model, ids, strike);
  writeFileAtomic(outPath, [&](std::ostream& s) { s << j.dump(2) << "\n"; });
}

json sceneWithPhysics(const std::string& sceneText, const std::string& source, const Model& model) {
  json j = json::parse(sceneText, nullptr, false);
  if (!j.is_object()) throw InputError(source, "not a scene (expected a JSON object)");
  j["physics"] = physicsJson(model, j.contains("physics") ? j["physics"] : json::object());
  return j;
}

void writeSceneWithPhysics(const std::string& scenePath, const std::string& outPath, const Model& model) {
  const json j = sceneWithPhysics(readSceneText(scenePath), scenePath, model);
  writeFileAtomic(outPath, [&](std::ostream& s) { s << j.dump(2) << "\n"; });
}

}  // namespace carom
