// Scene reader (docs/conventions.md §6). Every error names the file and the JSON path of the key; unknown
// keys are rejected with the closest valid key.
#include "carom/io/scene_json.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "carom/core/bounds.h"
#include "carom/core/error.h"
#include "carom/core/format.h"
#include "carom/io/input_limits.h"
#include "carom/physics/evolve.h"
#include "carom/physics/law.h"

namespace carom {
namespace {
using nlohmann::json;

// " m/s" after a value in a message; nothing for a dimensionless one ("-")
// "LF" for "lf": the cue points are upper case
std::string upper(std::string s) {
  for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& path, const std::string& msg) const {
    throw InputError(file + (path.empty() ? "" : ": " + path), msg);
  }

  void checkKeys(const json& obj, const std::string& path, const std::vector<std::string>& allowed) const {
    if (!obj.is_object()) fail(path, "expected an object");
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = false;
      for (const auto& a : allowed) ok = ok || a == it.key();
      if (!ok)
        fail(join(path, it.key()),
             "unknown key \"" + it.key() + "\" (did you mean \"" + closestName(it.key(), allowed) + "\"?)");
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double number(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, "expected a number");
    double x = v.get<double>();
    if (!std::isfinite(x)) fail(path, "expected a finite number");
    return x;
  }

  double positive(const json& v, const std::string& path) const {
    double x = number(v, path);
    if (!(x > 0.0)) fail(path, "must be > 0 (got " + std::to_string(x) + ")");
    return x;
  }

  std::string string(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, "expected a string");
    return v.get<std::string>();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vec(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != N) fail(path, "expected an array of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> out;
    for (int k = 0; k < N; ++k) out[k] = number(v[size_t(k)], path + "[" + std::to_string(k) + "]");
    return out;
  }
};

void readTable(const Reader& rd, const json& j, Scene& sc, std::string& preset) {
  rd.checkKeys(j, "table", {"preset", "length", "width", "ball_radius", "ball_mass"});
  preset = j.contains("preset") ? rd.string(j["preset"], "table.preset") : "han2005";
  sc.model.table = tablePreset(preset, rd.file + ": table.preset");
  sc.model.ball = ballPreset(preset, rd.file + ": table.preset");
  if (j.contains("length"))
    sc.model.table.length = rd.positive(j["length"], "table.length"), sc.model.table.preset = "custom";
  if (j.contains("width"))
    sc.model.table.width = rd.positive(j["width"], "table.width"), sc.model.table.preset = "custom";
  if (j.contains("ball_radius")) sc.model.ball.R = rd.positive(j["ball_radius"], "table.ball_radius");
  if (j.contains("ball_mass")) sc.model.ball.m = rd.positive(j["ball_mass"], "table.ball_mass");
}

// the "params" (name: value) and "bounds" (name: [lo, hi]) of a law defined in the scene
void readSceneParams(const Reader& rd, const json& e, const std::string& path, std::vector<std::string>& names,
                     std::vector<double>& values, std::vector<std::pair<double, double>>& bounds) {
  if (e.contains("params")) {
    if (!e["params"].is_object()) rd.fail(path + ".params", "expected an object");
    for (auto it = e["params"].begin(); it != e["params"].end(); ++it) {
      names.push_back(it.key());
      values.push_back(rd.number(it.value(), path + ".params." + it.key()));
      bounds.push_back({-1e6, 1e6});
    }
  }
  if (e.contains("bounds")) {
    if (!e["bounds"].is_object()) rd.fail(path + ".bounds", "expected an object");
    for (auto it = e["bounds"].begin(); it != e["bounds"].end(); ++it) {
      auto b = rd.vec<2>(it.value(), path + ".bounds." + it.key());
      bool found = false;
      for (size_t k = 0; k < names.size(); ++k)
        if (names[k] == it.key()) bounds[k] = {b[0], b[1]}, found = true;
      if (!found) rd.fail(path + ".bounds." + it.key(), "no parameter \"" + it.key() + "\" in params");
    }
  }
}

ActiveLaw readLaw(const Reader& rd, const json& e, const std::string& path) {
  if (!e.is_object() || !e.contains("name")) rd.fail(path, "expected an object with a \"name\"");
  const std::string name = rd.string(e["name"], path + ".name");
  // a law defined by the scene's text (formula, rail_formula): its own keys, read as expressions
  const Law* law = findLaw(name);
  if (law && law->fromScene) {
    std::vector<std::string> keys = {"name", "params", "bounds"};
    for (const SceneKey& k : law->sceneKeys) keys.push_back(k.name);
    rd.checkKeys(e, path, keys);
    SceneLawText text;
    for (const SceneKey& k : law->sceneKeys) {
      std::vector<std::string>& out = text.exprs.emplace_back();
      if (!e.contains(k.name)) continue;
      const std::string kp = path + "." + k.name;
      if (!k.list) {
        out.push_back(rd.string(e[k.name], kp));
        continue;
      }
      const json& a = e[k.name];
      if (!a.is_array()) rd.fail(kp, "expected an array of expressions");
      for (size_t j = 0; j < a.size(); ++j) out.push_back(rd.string(a[j], kp + "[" + std::to_string(j) + "]"));
    }
    readSceneParams(rd, e, path, text.paramNames, text.paramValues, text.bounds);
    return law->fromScene(text, rd.file + ": " + path);
  }
  rd.checkKeys(e, path, {"name", "params"});
  ActiveLaw a = activate(name, rd.file + ": " + path + ".name");
  if (e.contains("params")) {
    const json& p = e["params"];
    if (!p.is_object()) rd.fail(path + ".params", "expected an object");
    std::vector<std::string> names;
    for (const auto& inf : a.info) names.push_back(inf.name);
    for (auto it = p.begin(); it != p.end(); ++it) {
      const std::string kp = path + ".params." + it.key();
      size_t k = 0;
      while (k < names.size() && names[k] != it.key()) ++k;
      if (k == names.size())
        rd.fail(kp,
                names.empty() ? "\"" + name + "\" takes no parameters"
                              : "unknown parameter \"" + it.key() + "\" of \"" + name + "\" (did you mean \"" +
                        closestName(it.key(), names) + "\"?)");
      double x = rd.number(it.value(), kp);
      checkBounds(x, a.info[k].lo, a.info[k].hi, a.info[k].unit, rd.file + ": " + kp);
      a.params[k] = x;
    }
  }
  return a;
}

void readPhysics(const Reader& rd, const json& j, Scene& sc, const std::string& tablePresetName) {
  rd.checkKeys(j, "physics", {"preset", "params", "effects"});
  std::string preset = j.contains("preset") ? rd.string(j["preset"], "physics.preset") : tablePresetName;
  sc.model.params = physicsPreset(preset, rd.file + ": physics.preset");
  sc.model.physicsPreset = preset;
  if (j.contains("params")) {
    const json& p = j["params"];
    if (!p.is_object()) rd.fail("physics.params", "expected an object");
    std::vector<std::string> names;
    for (const ParamSpec& s : baselineParamSpecs()) names.push_back(s.name);
    for (auto it = p.begin(); it != p.end(); ++it) {
      const std::string path = "physics.params." + it.key();
      double* dst = paramByName(sc.model.params, it.key());
      if (!dst)
        rd.fail(path,
                "unknown parameter \"" + it.key() + "\" (did you mean \"" + closestName(it.key(), names) + "\"?)");
      double x = rd.number(it.value(), path);
      for (const ParamSpec& s : baselineParamSpecs())
        if (it.key() == s.name) checkBounds(x, s.lo, s.hi, s.unit, rd.file + ": " + path);
      *dst = x;
    }
  }
  if (sc.model.params.eps >= sc.model.ball.R)
    rd.fail("physics.params.eps", "cushion contact height must be below the ball radius");
  if (j.contains("effects")) {
    const json& e = j["effects"];
    if (!e.is_array()) rd.fail("physics.effects", "expected an array");
    for (size_t i = 0; i < e.size(); ++i)
      sc.model.laws.push_back(readLaw(rd, e[i], "physics.effects[" + std::to_string(i) + "]"));
    for (size_t i = 0; i < sc.model.laws.size(); ++i)
      for (size_t k = 0; k < i; ++k)
        if (sc.model.laws[i].law == sc.model.laws[k].law && sc.model.laws[i].law->kind != LawKind::Motion)
          rd.fail("physics.effects[" + std::to_string(i) + "]",
                  "\"" + std::string(sc.model.laws[i].law->name) + "\" is given twice");
  }
}

void readBalls(const Reader& rd, const json& j, Scene& sc) {
  if (!j.is_array() || j.empty()) rd.fail("balls", "expected a non-empty array of balls");
  std::set<std::string> seen;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string path = "balls[" + std::to_string(i) + "]";
    const json& b = j[i];
    rd.checkKeys(b, path, {"id", "pos", "vel", "spin"});
    if (!b.contains("id")) rd.fail(path, "missing required key \"id\"");
    if (!b.contains("pos")) rd.fail(path, "missing required key \"pos\"");
    std::string id = rd.string(b["id"], path + ".id");
    if (id.empty()) rd.fail(path + ".id", "ball id must not be empty");
    if (!seen.insert(id).second) rd.fail(path + ".id", "duplicate ball id \"" + id + "\"");
    BallState s;
    s.p = rd.vec<2>(b["pos"], path + ".pos");
    if (b.contains("vel")) s.v = rd.vec<2>(b["vel"], path + ".vel");
    if (b.contains("spin")) s.w = rd.vec<3>(b["spin"], path + ".spin");
    // hypot: |(1e300, 0)| is 1e300, not an overflow
    const double speed = std::hypot(s.v.x(), s.v.y()), spin = std::hypot(s.w.x(), s.w.y(), s.w.z());
    if (speed > kInputLimits.ballSpeed)
      rd.fail(path + ".vel",
              "|vel| = " + fmt("%.4g", speed) + " m/s is above " + fmt("%g", kInputLimits.ballSpeed) +
                  " m/s, faster than any stroke (a unit mistake?)");
    const double wMax = kInputLimits.spinSurfaceSpeed / sc.model.ball.R;
    if (spin > wMax)
      rd.fail(path + ".spin",
              "|spin| = " + fmt("%.4g", spin) + " rad/s is above " + fmt("%.0f", wMax) + " rad/s (surface speed " +
                  fmt("%g", kInputLimits.spinSurfaceSpeed) + " m/s), more than any cue strike gives (a unit mistake?)");
    sc.initial.ids.push_back(id);
    sc.initial.balls.push_back(s);
  }
}

void readShot(const Reader& rd, const json& j, Scene& sc) {
  rd.checkKeys(j, "shot",
               {"ball", "speed", "cue_speed", "impulse", "stroke_force", "aim_deg", "cue_point", "stroke", "side",
                "height", "elevation_deg"});
  Strike st;
  if (!j.contains("ball")) rd.fail("shot", "missing required key \"ball\"");
  std::string id = rd.string(j["ball"], "shot.ball");
  st.ball = sc.initial.indexOf(id);
  if (st.ball < 0) rd.fail("shot.ball", "no ball with id \"" + id + "\"");
  int given = 0;
  if (j.contains("speed")) st.speed = rd.number(j["speed"], "shot.speed"), ++given;
  if (j.contains("cue_speed")) st.cueSpeed = rd.number(j["cue_speed"], "shot.cue_speed"), ++given;
  if (j.contains("impulse")) st.impulse = rd.number(j["impulse"], "shot.impulse"), ++given;
  if (j.contains("stroke_force"))
    st.impulse = rd.number(j["stroke_force"], "shot.stroke_force") * kTipContactTime, ++given;
  if (given != 1) rd.fail("shot", "give exactly one of \"speed\", \"cue_speed\", \"impulse\", \"stroke_force\"");
  for (const char* k : {"speed", "cue_speed", "impulse", "stroke_force"})
    if (j.contains(k) && rd.number(j[k], std::string("shot.") + k) < 0.0)
      rd.fail(std::string("shot.") + k, "must be >= 0");
  if (j.contains("aim_deg")) st.aimDeg = rd.number(j["aim_deg"], "shot.aim_deg");
  if (j.contains("elevation_deg")) st.elevationDeg = rd.number(j["elevation_deg"], "shot.elevation_deg");
  if (j.contains("cue_point")) {
    if (j.contains("side") || j.contains("height"))
      rd.fail("shot.cue_point", "give either \"cue_point\" or \"side\"/\"height\", not both");
    std::string cp = rd.string(j["cue_point"], "shot.cue_point");
    if (!cuePointOffset(cp, st.side, st.height))
      rd.fail("shot.cue_point",
              "unknown cue point \"" + cp + "\" (known: C L R F D LF LD RF RD; did you mean \"" +
                  closestName(upper(cp), {"C", "L", "R", "F", "D", "LF", "LD", "RF", "RD"}) + "\"?)");
  }
  if (j.contains("side")) st.side = rd.number(j["side"], "shot.side");
  if (j.contains("height")) st.height = rd.number(j["height"], "shot.height");
  if (j.contains("stroke")) {
    std::string m = rd.string(j["stroke"], "shot.stroke");
    if (m == "follow") st.height += 0.25;
    else if (m == "draw") st.height -= 0.25;
    else if (m != "normal") rd.fail("shot.stroke", "unknown stroke method \"" + m + "\" (known: normal, draw, follow)");
  }
  if (!(st.side * st.side + st.height * st.height < 1.0))
    rd.fail("shot", "tip offset (side, height) lies outside the ball");
  if (st.elevationDeg < 0.0 || st.elevationDeg >= 90.0)
    rd.fail("shot.elevation_deg", "cue elevation must be in [0, 90) degrees");
  // the ball speed and spin the strike gives, against the limits of a real stroke
  const char* strength = j.contains("speed") ? "speed"
      : j.contains("cue_speed")              ? "cue_speed"
      : j.contains("impulse")                ? "impulse"
                                             : "stroke_force";
  const std::string strengthKey = std::string("shot.") + strength;
  const double value = rd.number(j[strength], strengthKey);
  if (st.speed && *st.speed > kInputLimits.ballSpeed)
    rd.fail(strengthKey,
            fmt("%.4g", value) + " m/s is above " + fmt("%g", kInputLimits.ballSpeed) +
                " m/s, faster than any stroke (a unit mistake?)");
  State s = sc.initial;
  applyStrike(sc.model, st, s, rd.file + ": shot");
  const BallState& b = s.balls[size_t(st.ball)];
  const double gives = std::hypot(b.v.x(), b.v.y());
  if (!(gives <= kInputLimits.ballSpeed))
    rd.fail(strengthKey,
            fmt("%.4g", value) + " gives the ball " + fmt("%.4g", gives) + " m/s, above " +
                fmt("%g", kInputLimits.ballSpeed) + " m/s, faster than any stroke (a unit mistake?)");
  if (!(b.w.norm() * sc.model.ball.R <= kInputLimits.spinSurfaceSpeed))
    rd.fail(strengthKey,
            "the strike gives a spin of " + fmt("%.4g", b.w.norm()) + " rad/s, more than any cue strike gives");
  sc.strike = st;
  sc.cueBall = st.ball;
}

void readFrames(const Reader& rd, const json& j, Scene& sc) {
  rd.checkKeys(j, "frames", {"fps", "until"});
  if (j.contains("fps")) {
    sc.frames.fps = rd.positive(j["fps"], "frames.fps");
    if (sc.frames.fps > kInputLimits.fps)
      rd.fail("frames.fps",
              fmt("%g", sc.frames.fps) + " frames/s is above the limit of " + fmt("%g", kInputLimits.fps) +
                  " (docs/bad-inputs.md)");
  }
  if (j.contains("until")) {
    const json& u = j["until"];
    if (u.is_string()) {
      if (u.get<std::string>() != "rest") rd.fail("frames.until", "expected \"rest\" or a time in seconds");
      sc.frames.until = -1.0;
    } else {
      sc.frames.until = rd.positive(u, "frames.until");
      if (sc.frames.until > kInputLimits.until)
        rd.fail("frames.until",
                fmt("%g", sc.frames.until) + " s is beyond the simulator's " + fmt("%g", kInputLimits.until) +
                    " s cap on a shot (a time in ms?)");
    }
  }
}

}  // namespace

State Scene::struck() const {
  State s = initial;
  if (strike) applyStrike(model, *strike, s, source + ": shot");
  return s;
}

Scene parseScene(const std::string& text, const std::string& source) {
  Reader rd{source};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // locate the byte offset as line:column
    size_t pos = std::min<size_t>(e.byte, text.size());
    int line = 1, col = 1;
    for (size_t k = 0; k + 1 < pos; ++k) {
      if (text[k] == '\n') ++line, col = 1;
      else ++col;
    }
    std::string what = e.what();
    auto cut = what.find("syntax error");
    throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(col),
                     "malformed JSON: " + (cut != std::string::npos ? what.substr(cut) : what));
  } catch (const json::exception& e) {
    // a number too large for a double (1e999) and the like
    std::string what = e.what();
    auto cut = what.find("] ");
    throw InputError(source, "malformed JSON: " + (cut != std::string::npos ? what.substr(cut + 2) : what));
  }
  rd.checkKeys(j, "", {"table", "balls", "shot", "physics", "frames", "description"});
  Scene sc;
  sc.source = source;
  std::string preset = "han2005";
  readTable(rd, j.contains("table") ? j["table"] : json::object(), sc, preset);
  if (!j.contains("balls")) rd.fail("", "missing required key \"balls\"");
  readBalls(rd, j["balls"], sc);
  readPhysics(rd, j.contains("physics") ? j["physics"] : json::object(), sc, preset);
  if (j.contains("shot")) readShot(rd, j["shot"], sc);
  else {
    sc.cueBall = 0;
    for (size_t i = 0; i < sc.initial.balls.size(); ++i)
      if (sc.initial.balls[i].v.norm() > 0.0 || sc.initial.balls[i].w.norm() > 0.0) {
        sc.cueBall = int(i);
        break;
      }
  }
  if (j.contains("frames")) readFrames(rd, j["frames"], sc);
  if (sc.frames.until > 0.0)
    checkFrameBudget(sc.frames.fps, sc.frames.until, double(sc.initial.balls.size()), kInputLimits.trajectoryRows,
                     "trajectory rows", source + ": frames");
  if (j.contains("description") && !j["description"].is_string()) rd.fail("description", "expected a string");
  validatePlacement(sc.model, sc.initial, source);
  return sc;
}

Scene loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScene(ss.str(), path);
}

}  // namespace carom
