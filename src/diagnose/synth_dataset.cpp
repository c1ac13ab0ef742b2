// synthesizeDataset() and writeSynthDataset() (synth_dataset.h).
#include "carom/diagnose/synth_dataset.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "carom/io/simulate_scene.h"
#include "carom/measure/formats.h"
#include "carom/physics/law.h"
#include "carom/diagnose/json_report.h"

namespace fs = std::filesystem;

namespace carom {
namespace {

// uniform in [0, 1) from 53 bits of the generator (the same on every standard library)
double uniform01(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& g, double lo, double hi) { return lo + (hi - lo) * uniform01(g); }

// positions clear of the cushions (a ball radius plus 1 cm) and of each other (two radii plus
// 1 cm), drawn uniformly by rejection
std::vector<Vec2> placeBalls(const Model& model, size_t n, std::mt19937_64& g) {
  const double R = model.ball.R, margin = R + 0.01;
  const double L = model.table.length, W = model.table.width;
  std::vector<Vec2> p;
  while (p.size() < n) {
    const Vec2 q(uniform(g, margin, L - margin), uniform(g, margin, W - margin));
    bool clear = true;
    for (const Vec2& o : p) clear = clear && (q - o).norm() > 2.0 * R + 0.01;
    if (clear) p.push_back(q);
  }
  return p;
}

// the strike of ball 0: aimed at an object ball with a cut that still hits it, or anywhere
Strike drawStrike(const Model& model, const std::vector<Vec2>& pos, const SynthDatasetOptions& opt,
                  std::mt19937_64& g) {
  Strike s;
  s.ball = 0;
  s.speed = uniform(g, opt.minSpeed, opt.maxSpeed);
  const double r = opt.maxOffset * std::sqrt(uniform01(g)), a = uniform(g, 0.0, 2.0 * std::numbers::pi);
  s.side = r * std::cos(a);
  s.height = r * std::sin(a);
  if (pos.size() > 1 && uniform01(g) < opt.aimAtBall) {
    const size_t target = 1 + size_t(uniform01(g) * double(pos.size() - 1));
    const Vec2 d = pos[std::min(target, pos.size() - 1)] - pos[0];
    // a full hit at cut 0, a thin one near asin(2R / d); 80 % of that keeps it a hit
    const double maxCut = std::asin(std::min(1.0, 2.0 * model.ball.R / d.norm())) * 0.8;
    s.aimDeg = (std::atan2(d.y(), d.x()) + uniform(g, -maxCut, maxCut)) * 180.0 / std::numbers::pi;
  } else {
    s.aimDeg = uniform(g, 0.0, 360.0);
  }
  return s;
}

std::string shotName(int i) {
  char b[16];
  std::snprintf(b, sizeof b, "%03d", i + 1);
  return b;
}

}  // namespace

std::vector<SynthShot> synthesizeDataset(const Scene& scene, const std::vector<HiddenEffect>& hidden,
                                         const SynthDatasetOptions& opt) {
  if (opt.shots < 1) throw InputError("--shots", "expected at least one shot");
  if (!(opt.minSpeed > 0.0 && opt.maxSpeed >= opt.minSpeed))
    throw InputError("--speed", "expected 0 < min speed <= max speed");
  if (scene.initial.balls.empty()) throw InputError(scene.source, "balls: the scene has no balls");
  Model truth = scene.model;
  applyHiddenEffects(truth, hidden);
  std::mt19937_64 g(opt.seed);
  std::vector<SynthShot> out;
  for (int i = 0; i < opt.shots; ++i) {
    SynthShot s;
    s.name = shotName(i);
    s.before = scene.initial;
    const std::vector<Vec2> pos = placeBalls(truth, s.before.balls.size(), g);
    for (size_t b = 0; b < pos.size(); ++b) {
      BallState& st = s.before.balls[b];
      st = BallState{};
      st.p = pos[b];
    }
    s.strike = drawStrike(truth, pos, opt, g);
    State struck = s.before;
    applyStrike(truth, s.strike, struck, "synth: shot " + s.name);
    const Simulation shot = simulateStruck(truth, struck, s.strike.ball, opt.maxDuration);
    s.restTime = shot.restTime - shot.startTime();
    SynthOptions so = opt.track;
    so.seed = opt.seed * 1000003ULL + std::uint64_t(i + 1);
    s.measured = synthesize(truth, shot, so);
    out.push_back(std::move(s));
  }
  return out;
}

void writeSynthDataset(const std::string& dir, const std::string& sceneText, const std::string& sceneSource,
                       const Scene& scene, const std::vector<std::string>& hiddenSpecs,
                       const std::vector<HiddenEffect>& hidden, const SynthDatasetOptions& opt,
                       const std::vector<SynthShot>& shots) {
  using nlohmann::json;
  json tmpl;
  try {
    tmpl = json::parse(sceneText);
  } catch (const std::exception& e) {
    throw InputError(sceneSource, std::string("not valid JSON: ") + e.what());
  }
  const fs::path target(dir);
  std::error_code ec;
  if (fs::exists(target) && !(fs::is_directory(target) && fs::is_empty(target, ec)))
    throw InputError(dir, "exists and is not an empty folder (a dataset is written into a new one)");
  fs::path tmp = target;
  tmp += ".tmp-" + std::to_string(opt.seed) + "-" + std::to_string(shots.size());
  fs::remove_all(tmp, ec);
  TemporaryPath guard(tmp);  // removed on an interrupt (atomic_file.h)
  try {
    fs::create_directories(tmp / "shots");
    json truth;
    truth["template_scene"] = sceneSource;
    truth["hidden"] = hiddenSpecs;
    json effects = json::array();
    for (const HiddenEffect& h : hidden) {
      json e;
      e["law"] = h.law.empty() ? json(nullptr) : json(h.law);
      e["params"] = json::object();
      for (const auto& [n, v] : h.params) e["params"][n] = v;
      effects.push_back(e);
    }
    truth["effects"] = effects;
    // the physics the shots were simulated with: every law on and its values, and the baseline
    // parameters a hidden effect set (what a fit of those names should find)
    Model model = scene.model;
    applyHiddenEffects(model, hidden);
    json physics = json::object();
    for (const ActiveLaw& a : model.laws) {
      json ps = json::object();
      for (size_t k = 0; k < a.info.size() && k < a.params.size(); ++k) ps[a.info[k].name] = jsonNumber(a.params[k]);
      physics[a.label] = ps;
    }
    for (const HiddenEffect& h : hidden)
      if (h.law.empty())
        for (const auto& [n, v] : h.params) physics[n] = v;
    truth["physics"] = physics;
    truth["sampling"] = {{"fps", opt.track.fps},         {"noise_m", opt.track.noise},
                         {"round_m", opt.track.round},    {"min_move_m", opt.track.minMove},
                         {"drop", opt.track.drop},        {"ar_sd_m", opt.track.arSd},
                         {"ar_tau_s", opt.track.arTau},   {"seed", opt.seed}};
    truth["shots"] = json::object();
    std::ofstream index(tmp / "shots.csv");
    index << "shot,cue_ball,samples,duration_s\n";
    for (const SynthShot& s : shots) {
      const fs::path sd = tmp / "shots" / s.name;
      fs::create_directories(sd);
      json sc;
      sc["table"] = tmpl.contains("table") ? tmpl["table"] : json{{"preset", scene.model.table.preset}};
      sc["balls"] = json::array();
      for (size_t b = 0; b < s.before.balls.size(); ++b)
        sc["balls"].push_back({{"id", s.before.ids[b]}, {"pos", {s.before.balls[b].p.x(), s.before.balls[b].p.y()}}});
      if (tmpl.contains("physics")) sc["physics"] = tmpl["physics"];
      sc["frames"] = {{"fps", opt.track.fps}, {"until", "rest"}};
      std::ofstream(sd / "scene.json") << sc.dump(2) << "\n";
      {
        std::ofstream m(sd / "measured.csv");
        writeCaromCsv(m, s.measured);
        if (!m) throw InputError((sd / "measured.csv").string(), "write failed");
      }
      const std::string cue = s.before.ids[size_t(s.strike.ball)];
      index << s.name << "," << cue << "," << s.measured.sampleCount() << "," << s.measured.t1() - s.measured.t0()
            << "\n";
      truth["shots"][s.name] = {{"strike",
                                 {{"ball", cue},
                                  {"speed", *s.strike.speed},
                                  {"aim_deg", s.strike.aimDeg},
                                  {"side", s.strike.side},
                                  {"height", s.strike.height},
                                  {"elevation_deg", s.strike.elevationDeg}}},
                                {"time_offset_s", opt.track.strikeTime},
                                {"rest_time_s", s.restTime}};
    }
    if (!index) throw InputError((tmp / "shots.csv").string(), "write failed");
    index.close();
    std::ofstream(tmp / "truth.json") << truth.dump(2) << "\n";
    if (fs::exists(target)) fs::remove(target);
    guard.renameTo(target, ec);
    if (ec) throw fs::filesystem_error("cannot rename", tmp, target, ec);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace carom
