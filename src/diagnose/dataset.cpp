#include "carom/diagnose/dataset.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "carom/core/bounds.h"
#include "carom/core/error.h"
#include "carom/diagnose/align.h"
#include "carom/diagnose/noise.h"
#include "carom/io/scene_json.h"
#include "carom/io/simulate_scene.h"
#include "carom/measure/formats.h"
#include "carom/diagnose/json_report.h"

namespace fs = std::filesystem;

namespace carom {

FitCase loadFitCase(const std::string& scenePath, const std::string& measuredPath, std::string name) {
  const Scene sc = loadScene(scenePath);
  ReadOptions ro;
  ro.tableLength = sc.model.table.length;
  ro.tableWidth = sc.model.table.width;
  // the scene as given must simulate: a formula law whose own values are unphysical at one of
  // its impacts is bad input, refused in one line (a fit's trials are scored instead)
  if (sc.strike) (void)simulate(sc);
  Measurement m = readMeasurement(measuredPath, ro);
  // a dense track is thinned on reading: say so where the run is watched
  if (m.thinned > 0)
    for (const std::string& n : m.notes)
      if (n.rfind("thinned", 0) == 0) std::fprintf(stderr, "carom: note: %s: %s\n", measuredPath.c_str(), n.c_str());
  checkAgainstScene(m, sc.model, sc.initial.ids);
  if (m.sampleCount() == 0) throw InputError(measuredPath, "no usable samples");
  FitCase c;
  if (name.empty()) {
    name = fs::path(scenePath).parent_path().filename().string();
    if (name.empty() || name == ".") name = fs::path(scenePath).stem().string();
  }
  c.name = name;
  c.model = sc.model;
  c.before = sc.initial;
  c.measured = std::move(m);
  return c;
}

std::vector<FitCase> loadDataset(const std::string& dir, int limit, const std::vector<std::string>& only,
                                 std::vector<std::string>* skipped) {
  const fs::path shots = fs::path(dir) / "shots";
  std::error_code ec;
  if (!fs::is_directory(shots, ec))
    throw InputError(dir, "no shots/ folder (expected DIR/shots/NNN/{scene.json,measured.csv}, docs/real-data.md)");
  // the shot folders; an entry whose status cannot be read (a symlink loop, a dangling link to
  // a folder) is a shot that fails to load, not an exception from the file system
  std::vector<std::string> names;
  std::vector<std::pair<std::string, std::string>> broken;  // name, why
  for (fs::directory_iterator it(shots, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code es;
    const bool folder = it->is_directory(es);
    const std::string name = it->path().filename().string();
    if (folder) names.push_back(name);
    else if (es && it->is_symlink()) broken.emplace_back(name, es.message());
  }
  if (ec) throw InputError(shots.string(), "cannot list the shots: " + ec.message());
  std::sort(broken.begin(), broken.end());
  for (const auto& [name, why] : broken) {
    if (!skipped) throw InputError((shots / name).string(), "not a readable shot folder: " + why);
    if (only.empty()) skipped->push_back(name + ": " + (shots / name).string() + ": not a readable shot folder: " + why);
  }
  std::sort(names.begin(), names.end());
  if (!only.empty()) {
    std::vector<std::string> keep;
    for (const std::string& n : only) {
      if (std::find(names.begin(), names.end(), n) == names.end())
        throw InputError(dir, "no shot \"" + n + "\" under shots/");
      keep.push_back(n);
    }
    names = keep;
  }
  if (limit > 0 && int(names.size()) > limit) names.resize(size_t(limit));
  if (names.empty()) throw InputError(dir, "no shots found under shots/");
  std::vector<FitCase> out;
  for (const std::string& n : names) {
    const fs::path sp = shots / n / "scene.json", mp = shots / n / "measured.csv";
    try {
      for (const fs::path& p : {sp, mp}) {
        std::error_code es;
        if (!fs::exists(p, es)) throw InputError((shots / n).string(), "shot " + n + " has no " + p.filename().string());
        if (fs::is_directory(p, es)) throw InputError(p.string(), "is a folder, not a file");
      }
      out.push_back(loadFitCase(sp.string(), mp.string(), n));
    } catch (const InputError& e) {
      if (!skipped) throw;
      skipped->push_back(n + ": " + e.what());
    }
  }
  if (out.empty()) throw InputError(dir, "no usable shot under shots/ (every one was left out)");
  return out;
}

nlohmann::json fitJson(const FitResult& r, const std::vector<FitCase>& cases) {
  using nlohmann::json;
  json j;
  j["params"] = json::object();
  std::vector<std::string> names;
  for (size_t k = 0; k < r.params.size(); ++k) {
    const FreeParam& p = r.params[k];
    json e;
    e["value"] = jsonNumber(r.value[Eigen::Index(k)]);
    e["stderr"] = jsonNumber(r.stdErr[Eigen::Index(k)]);
    // the estimates stderr is the largest of, each labelled (docs/diagnosis.md, "Uncertainties")
    if (k < size_t(r.stdErrJacobian.size())) e["stderr_gauss_newton"] = jsonNumber(r.stdErrJacobian[Eigen::Index(k)]);
    if (k < size_t(r.stdErrProfile.size())) e["stderr_profile"] = jsonNumber(r.stdErrProfile[Eigen::Index(k)]);
    if (k < size_t(r.stdErrShots.size())) e["stderr_shots"] = jsonNumber(r.stdErrShots[Eigen::Index(k)]);
    if (k < size_t(r.stdErrResolution.size()))
      e["stderr_resolution"] = jsonNumber(r.stdErrResolution[Eigen::Index(k)]);
    if (k < size_t(r.remainingStep.size())) e["remaining_step"] = jsonNumber(r.remainingStep[Eigen::Index(k)]);
    {
      const double h = r.halfWidth95(int(k)), v = r.value[Eigen::Index(k)];
      e["ci95"] = {jsonNumber(v - h), jsonNumber(v + h)};
    }
    e["unit"] = p.unit;
    e["bounds"] = {p.lo, p.hi};
    e["law"] = p.law.empty() ? json(nullptr) : json(p.law);
    if (k < r.status.size()) e["status"] = paramStatusName(r.status[k]);
    if (k < size_t(r.start.size())) e["start"] = jsonNumber(r.start[Eigen::Index(k)]);
    j["params"][p.name] = e;
    names.push_back(p.name);
  }
  json corr = json::array();
  for (Eigen::Index a = 0; a < r.corr.rows(); ++a) {
    json row = json::array();
    for (Eigen::Index b = 0; b < r.corr.cols(); ++b) row.push_back(jsonNumber(r.corr(a, b)));
    corr.push_back(row);
  }
  j["correlations"] = {{"names", names}, {"matrix", corr}};
  j["rmse_m"] = r.rmse;
  j["residuals"] = r.residuals;
  j["bic"] = r.bic();
  j["noise_floor_m"] = r.noiseFloor;
  // standard errors: Gauss-Newton, scaled by se_scale for the residuals' autocorrelation rho
  j["uncertainty"] = {{"rho", r.rho}, {"se_scale", r.seScale}, {"model_error", r.modelError}};
  j["start_rmse_m"] = jsonNumber(r.startRmse);
  j["simulations"] = r.evals;
  j["shots"] = json::object();
  for (size_t i = 0; i < r.cases.size(); ++i) {
    const CaseFit& c = r.cases[i];
    json s;
    s["rmse_m"] = c.rmse;
    s["samples"] = c.samples;
    s["balls"] = json::object();
    for (const auto& [id, v] : c.ballRmse) s["balls"][id]["rmse_m"] = v;
    const InitialFit& f = c.initial;
    json init = json::object();
    for (size_t b = 0; b < f.state.balls.size(); ++b) {
      const BallState& st = f.state.balls[b];
      init[f.state.ids[b]] = {
          {"pos", {st.p.x(), st.p.y()}}, {"vel", {st.v.x(), st.v.y()}}, {"spin", {st.w.x(), st.w.y(), st.w.z()}}};
    }
    s["initial_state"] = init;
    s["strike"] = {{"ball", i < cases.size() ? cases[i].before.ids[size_t(f.ball)] : std::to_string(f.ball)},
                   {"speed", f.strike.speed ? *f.strike.speed : 0.0},
                   {"aim_deg", f.strike.aimDeg},
                   {"side", f.strike.side},
                   {"height", f.strike.height},
                   {"elevation_deg", f.strike.elevationDeg}};
    s["time_offset_s"] = f.timeOffset;
    // a held given state: "strike" only names the moving ball, initial_state is the start
    if (f.stateGiven) s["state_given"] = true;
    j["shots"][c.name] = s;
  }
  return j;
}

namespace {
// a fit.json read whole; InputError naming the file when it cannot be opened or parsed
nlohmann::json readFitJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  return j;
}
}  // namespace

std::vector<InitialFit> readFitStrikes(const std::string& path, const std::vector<FitCase>& cases) {
  nlohmann::json j = readFitJson(path);
  std::vector<InitialFit> out(cases.size());
  if (!j.is_object() || !j.contains("shots") || !j["shots"].is_object()) return out;
  for (size_t i = 0; i < cases.size(); ++i) {
    const FitCase& c = cases[i];
    if (!j["shots"].contains(c.name)) continue;
    const auto& s = j["shots"][c.name];
    // a held given state is no strike to start from: that shot is fitted anew (or held again)
    if (s.is_object() && s.contains("state_given") && s["state_given"] == true) continue;
    const std::string where = "shots." + c.name;
    if (!s.is_object() || !s.contains("strike") || !s["strike"].is_object() || !s.contains("time_offset_s") ||
        !s["time_offset_s"].is_number())
      throw InputError(path, where + ": expected \"strike\" and \"time_offset_s\"");
    const auto& st = s["strike"];
    for (const char* k : {"speed", "aim_deg", "side", "height", "elevation_deg"})
      if (!st.contains(k) || !st[k].is_number()) throw InputError(path, where + ".strike." + k + ": expected a number");
    if (!st.contains("ball") || !st["ball"].is_string())
      throw InputError(path, where + ".strike.ball: expected a ball id");
    const std::string id = st["ball"].get<std::string>();
    int ball = -1;
    for (size_t b = 0; b < c.before.ids.size(); ++b)
      if (c.before.ids[b] == id) ball = int(b);
    if (ball < 0) throw InputError(path, where + ".strike.ball: no ball \"" + id + "\" in the shot's scene");
    InitialFit f;
    f.ok = true;
    f.ball = ball;
    f.strike.ball = ball;
    f.strike.speed = st["speed"].get<double>();
    f.strike.aimDeg = st["aim_deg"].get<double>();
    f.strike.side = st["side"].get<double>();
    f.strike.height = st["height"].get<double>();
    f.strike.elevationDeg = st["elevation_deg"].get<double>();
    if (!(*f.strike.speed > 0.0) || !std::isfinite(*f.strike.speed))
      throw InputError(path, where + ".strike.speed: expected a positive speed");
    f.timeOffset = s["time_offset_s"].get<double>();
    f.state = c.before;
    applyStrike(c.model, f.strike, f.state, path + ": " + where);
    out[i] = f;
  }
  return out;
}

std::vector<std::string> applyFitPhysics(Model& model, const std::string& path) {
  nlohmann::json j = readFitJson(path);
  if (!j.is_object() || !j.contains("params") || !j["params"].is_object())
    throw InputError(path, "expected a fit.json with a \"params\" object");
  std::vector<std::string> names;
  for (auto it = j["params"].begin(); it != j["params"].end(); ++it) {
    const auto& e = it.value();
    if (!e.is_object() || !e.contains("value") || !e["value"].is_number())
      throw InputError(path, "params." + it.key() + ": expected an object with a numeric \"value\"");
    std::string name = it.key();
    if (e.contains("law") && e["law"].is_string() && name.find('.') == std::string::npos)
      name = e["law"].get<std::string>() + "." + name;
    const std::vector<FreeParam> ps = resolveFreeParams(model, {name}, path);
    for (const FreeParam& p : ps) {
      checkBounds(e["value"].get<double>(), p.lo, p.hi, p.unit, path + ": params." + it.key());
      setParam(model, p, e["value"].get<double>());
    }
    names.push_back(it.key());
  }
  return names;
}

InitialFit sceneStrikeFit(const Scene& sc, const FitCase& c, bool givenState) {
  InitialFit f;
  f.ok = true;
  if (!sc.strike) {
    // the balls' given velocities and spins, held as they are
    int moving = -1;
    for (size_t b = 0; b < sc.initial.balls.size() && moving < 0; ++b)
      if (sc.initial.balls[b].v.norm() > 0.0 || sc.initial.balls[b].w.norm() > 0.0) moving = int(b);
    if (!givenState || moving < 0)
      throw InputError(sc.source, givenState ? "no \"shot\" and no ball with a velocity or spin: nothing to hold "
                                               "(leave out --hold-initial to fit the initial state)"
                                             : "no \"shot\" to hold: use --initial to fit the initial state, or "
                                               "--hold-initial to hold the balls' given velocities and spins");
    f.ball = moving;
    f.state = sc.initial;
    f.stateGiven = true;
    const Vec2 v = f.state.balls[size_t(moving)].v;
    f.strike.ball = moving;
    f.strike.speed = v.norm();
    f.strike.aimDeg = v.norm() > 0.0 ? std::atan2(v.y(), v.x()) * 180.0 / std::numbers::pi : 0.0;
  } else {
    f.ball = sc.strike->ball;
    f.strike = *sc.strike;
    f.state = sc.struck();
    f.strike.speed = f.state.balls[size_t(f.ball)].v.norm();
    f.strike.cueSpeed.reset();
    f.strike.impulse.reset();
  }
  const NoiseEstimate ne = estimateNoise(c.measured);
  const StrikeEstimate st = estimateStrike(c.measured, c.before.ids, ne.sigma);
  f.timeOffset = st.found ? st.t : 0.0;
  return f;
}

}  // namespace carom
