#include "carom/diagnose/battery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "carom/core/format.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/evolve.h"
#include "carom/physics/impact.h"

namespace carom {
namespace {

// Tuning of the case generator: one place, each value with its reason.
struct BatteryTuning {
  // the strike: a realistic shot (a soft 1.5 m/s to a firm 4 m/s), tip offsets
  // within Han's 0.5 R cue points, a level cue
  double speedLo = 1.5, speedHi = 4.0;  // m/s
  double tipRadius = 0.5;               // ball radii
  // layout: balls at least this far from a cushion nose and from each other (surface to
  // surface), so that no shot starts frozen to a cushion or to a ball
  double cushionClearance = 0.03;  // m
  double ballGap = 0.02;           // m
  // sampling: common camera rates from webcams to high-speed, tracker noise 0.5-2 mm (2-D RMS),
  // up to 5 % of the positions lost
  std::array<double, 7> fps = {50.0, 60.0, 100.0, 120.0, 240.0, 300.0, 600.0};  // 1/s
  double noiseLo = 0.5e-3, noiseHi = 2.0e-3;                                    // m
  double dropHi = 0.05;
  double strikeTimeHi = 2.0;  // s: the measurement clock starts anywhere before the strike
  // tracking-like sampling (docs/diagnosis.md): 50 Hz, 1 mm rounding, a row after 2 mm of motion
  double trackFps = 50.0, trackRound = 1e-3, trackMinMove = 2e-3;
  // a hidden effect alone must move the balls by this RMS (over the shot, every ball) against
  // the preset's physics with the same strike: 5 mm, and 3 noise floors; less may be absorbed
  // by the fitted strike, and the case would test the noise instead of the diagnosis
  double visibleAbs = 5e-3;      // m
  double visibleNoise = 3.0;     // noise floors
  double visibilityStep = 0.02;  // s between compared positions
};
constexpr BatteryTuning kTune{};

// Realistic values; see docs/diagnosis.md "Validation battery". Margins: e_ball's range lies
// 0.02 below its default 0.98 already; eps keeps 1.5 mm (16 % of han2005's 9.25 mm, 24 % of
// match's 6.25 mm) from the default; M_R 0.6e-4 N m (16 % of 3.8e-4) and mu_cloth 0.02 (the
// range starts 0.03 above 0.069). The rail constants replace Han's empirical laws, not a number:
// their margin is the mean distance to Eq. 26 / Eq. 27 over the shot's own cushion impacts.
constexpr BatteryEffect kEffects[] = {
    {"table_slope", "table_slope", "slope", 1e-4, 8e-4, 0.0, true},
    {"e_ball", "", "e_ball", 0.88, 0.96, 0.02, false},
    {"air_drag", "air_drag", "c_drag", 2e-3, 1.5e-2, 0.0, true},
    {"eps", "", "eps", 0.006, 0.014, 0.0015, false},
    {"mu_cloth", "", "mu_cloth", 0.10, 0.25, 0.02, true},
    {"ball_friction_constant", "ball_friction_constant", "mu_ball", 0.03, 0.10, 0.0, false},
    {"M_R", "", "M_R", 1.5e-4, 8e-4, 0.6e-4, true},
    {"e_rail", "", "e_rail", 0.70, 0.92, 0.05, false},
    {"mu_rail", "", "mu_rail", 0.10, 0.35, 0.05, false},
};

// the case mix, one letter per case of a block: C control, S single, P pair
constexpr char kBlock[] = "CSSPSCSSSCSP";
constexpr int kBlockSize = 12;

// A portable random stream (splitmix64): the same cases on every standard library.
struct Stream {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double unit() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int below(int n) { return int(next() % std::uint64_t(n)); }
};

// the n-th single (or pair) before case `index`: how many cases of that kind precede it
int countBefore(int index, char kind) {
  int n = (index / kBlockSize) * int(std::count(kBlock, kBlock + kBlockSize, kind));
  for (int k = 0; k < index % kBlockSize; ++k) n += kBlock[k] == kind;
  return n;
}

std::vector<const BatteryEffect*> effectsOf(bool motion) {
  std::vector<const BatteryEffect*> out;
  for (const BatteryEffect& e : kEffects)
    if (e.motion == motion) out.push_back(&e);
  return out;
}

// the effects hidden in case `index` (empty for a control)
std::vector<const BatteryEffect*> effectsFor(int index) {
  switch (batteryKind(index)) {
    case BatteryKind::Control: return {};
    case BatteryKind::Single: {
      const int n = countBefore(index, 'S');
      return {&kEffects[size_t(n) % std::size(kEffects)]};
    }
    case BatteryKind::Pair: {
      // every (motion, impact) combination in turn: the sizes 4 and 5 are coprime
      const int n = countBefore(index, 'P');
      const auto motion = effectsOf(true), impact = effectsOf(false);
      return {motion[size_t(n) % motion.size()], impact[size_t(n) % impact.size()]};
    }
  }
  return {};
}

// a value of effect `e` with its margin from the preset's default
HiddenEffect drawEffect(const BatteryEffect& e, const PhysicsParams& preset, Stream& rng) {
  HiddenEffect h;
  h.law = e.law;
  if (std::string(e.param) == "slope") {
    // one axis or both, random signs
    const int axes = rng.below(3);  // 0: x, 1: y, 2: both
    auto slope = [&] { return (rng.unit() < 0.5 ? -1.0 : 1.0) * rng.uniform(e.lo, e.hi); };
    if (axes != 1) h.params.push_back({"slope_x", slope()});
    if (axes != 0) h.params.push_back({"slope_y", slope()});
    return h;
  }
  const double def = paramByName(preset, e.param);
  double v = rng.uniform(e.lo, e.hi);
  if (std::isfinite(def) && e.margin > 0.0) {
    // draw from the range with the window around the default cut out
    const double cutLo = std::max(e.lo, def - e.margin), cutHi = std::min(e.hi, def + e.margin);
    const double cut = std::max(0.0, cutHi - cutLo);
    v = rng.uniform(e.lo, e.hi - cut);
    if (cut > 0.0 && v >= cutLo) v += cut;
  }
  h.params.push_back({e.param, v});
  return h;
}

// the cue ball meets a cushion and another ball
bool nonTrivial(const Simulation& s, int cue) {
  bool cushion = false, ball = false;
  for (const Event& e : s.events) {
    if (e.type == EventType::BallCushion && e.ball == cue) cushion = true;
    if (e.type == EventType::BallBall && (e.ball == cue || e.other == cue)) ball = true;
  }
  return cushion && ball;
}

bool usable(const Simulation& s, int cue, double maxSeconds) {
  return s.final.warnings.total() == 0 && nonTrivial(s, cue) && s.restTime - s.startTime() <= maxSeconds;
}

// RMS displacement between two shots of the same balls, over every ball, until both rest
double displacement(const Model& ma, const Simulation& a, const Model& mb, const Simulation& b) {
  const double t0 = a.startTime(), t1 = std::max(a.restTime, b.restTime);
  double ss = 0.0;
  size_t n = 0;
  for (double t = t0; t <= t1; t += kTune.visibilityStep)
    for (size_t i = 0; i < a.ids.size(); ++i) {
      ss += (a.stateAt(ma, int(i), t).p - b.stateAt(mb, int(i), t).p).squaredNorm();
      ++n;
    }
  return n ? std::sqrt(ss / double(n)) : 0.0;
}

// mean distance of a constant rail restitution or friction to Han's Eq. 26 / 27 over the
// cushion impacts of `shot` (under the preset's physics)
double railGap(HanRailLaw hanLaw, double value, const Model& model, const Simulation& shot) {
  double sum = 0.0;
  int n = 0;
  for (const Event& e : shot.events) {
    if (e.type != EventType::BallCushion) continue;
    const Vec2 v = shot.stateBefore(model, e.ball, e.t).v;
    const double vn = e.speed, vt = std::sqrt(std::max(0.0, v.squaredNorm() - vn * vn));
    const double law = hanRailLaw(hanLaw, vn, vt);
    sum += std::abs(value - law);
    ++n;
  }
  return n ? sum / n : 0.0;
}

// the scene of one draw as JSON (what `carom diagnose` would read)
std::string sceneText(const std::string& preset, const std::array<Vec2, 3>& pos, double speed, double aimDeg,
                      double side, double height) {
  using nlohmann::json;
  const char* ids[] = {"white", "yellow", "red"};
  json j;
  j["table"] = {{"preset", preset}};
  j["balls"] = json::array();
  for (size_t i = 0; i < 3; ++i) j["balls"].push_back({{"id", ids[i]}, {"pos", {pos[i].x(), pos[i].y()}}});
  j["shot"] = {{"ball", "white"}, {"speed", speed}, {"aim_deg", aimDeg}, {"side", side}, {"height", height}};
  j["physics"] = {{"preset", preset}};
  j["frames"] = {{"fps", 600}, {"until", "rest"}};
  return j.dump(2);
}

}  // namespace

std::span<const BatteryEffect> batteryEffects() { return kEffects; }

const char* batteryKindName(BatteryKind k) {
  switch (k) {
    case BatteryKind::Control: return "control";
    case BatteryKind::Single: return "single";
    case BatteryKind::Pair: return "pair";
  }
  return "?";
}

BatteryKind batteryKind(int index) {
  switch (kBlock[index % kBlockSize]) {
    case 'C': return BatteryKind::Control;
    case 'S': return BatteryKind::Single;
    default: return BatteryKind::Pair;
  }
}

std::string BatteryCase::hiddenSpec() const {
  std::string out;
  for (const HiddenEffect& h : hidden) {
    if (!out.empty()) out += ";";
    std::string params;
    for (const auto& [name, value] : h.params) params += (params.empty() ? "" : ",") + name + "=" + fmtSig(value, 6);
    out += h.law.empty() ? params : h.law + ":" + params;
  }
  return out;
}

FitCase BatteryCase::fitCase() const {
  FitCase c;
  char name[32];
  std::snprintf(name, sizeof name, "battery_%03d", index);
  c.name = name;
  c.model = scene.model;
  c.before = scene.initial;
  c.measured = measured;
  return c;
}

BatteryCase makeBatteryCase(int index, const BatteryOptions& opt) {
  BatteryCase c;
  c.index = index;
  c.seed = opt.seed;
  c.kind = batteryKind(index);
  c.tracking = opt.trackingLike && index % 3 == 2;
  const std::vector<const BatteryEffect*> effects = effectsFor(index);
  for (const BatteryEffect* e : effects) c.expected.push_back(e->name);

  Stream rng{Stream{opt.seed}.next() ^ Stream{0xC0FFEEULL + std::uint64_t(index)}.next()};
  // the sampling first, so that a case's sampling does not depend on how many draws it took
  int rates = 0;  // the rates up to maxFps (the list is ascending)
  while (rates < int(kTune.fps.size()) && kTune.fps[size_t(rates)] <= opt.maxFps) ++rates;
  if (rates == 0) throw std::runtime_error("battery: no frame rate up to maxFps");
  c.sampling.fps = kTune.fps[size_t(rng.below(rates))];
  c.sampling.noise = rng.uniform(kTune.noiseLo, kTune.noiseHi);
  c.sampling.drop = rng.uniform(0.0, kTune.dropHi);
  c.sampling.seed = rng.next();
  c.sampling.strikeTime = rng.uniform(0.0, kTune.strikeTimeHi);
  if (c.tracking) {
    c.sampling.fps = kTune.trackFps;
    c.sampling.round = kTune.trackRound;
    c.sampling.minMove = kTune.trackMinMove;
  }
  const double visible = std::max(kTune.visibleAbs, kTune.visibleNoise * c.sampling.noise);

  for (c.draws = 1; c.draws <= opt.maxDraws; ++c.draws) {
    // layout and strike
    const std::string preset = rng.unit() < 0.5 ? "han2005" : "match";
    const Table table = tablePreset(preset);
    const double R = ballPreset(preset).R, clear = R + kTune.cushionClearance;
    std::array<Vec2, 3> pos;
    bool placed = true;
    for (size_t i = 0; i < 3; ++i) {
      bool free = false;
      for (int tries = 0; tries < 100 && !free; ++tries) {
        pos[i] = {rng.uniform(clear, table.length - clear), rng.uniform(clear, table.width - clear)};
        free = true;
        for (size_t k = 0; k < i; ++k)
          if ((pos[i] - pos[k]).norm() < 2.0 * R + kTune.ballGap) free = false;
      }
      placed = placed && free;
    }
    const double speed = rng.uniform(kTune.speedLo, kTune.speedHi);
    const double aimDeg = rng.uniform(0.0, 360.0);
    const double tipR = kTune.tipRadius * std::sqrt(rng.unit()), tipA = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const double side = tipR * std::cos(tipA), height = tipR * std::sin(tipA);
    std::vector<HiddenEffect> hidden;
    const PhysicsParams presetParams = physicsPreset(preset);
    for (const BatteryEffect* e : effects) hidden.push_back(drawEffect(*e, presetParams, rng));
    if (!placed) continue;

    // the shot under the preset's physics must be usable too (it is the baseline's shot)
    const std::string text = sceneText(preset, pos, speed, aimDeg, side, height);
    Scene sc = parseScene(text, "battery case " + std::to_string(index));
    const Simulation base = simulate(sc);
    if (!usable(base, sc.cueBall, opt.maxShotSeconds)) continue;
    Model truth = sc.model;
    applyHiddenEffects(truth, hidden, "battery");
    const Simulation shot = effects.empty() ? base : simulate(sc, truth);
    if (!usable(shot, sc.cueBall, opt.maxShotSeconds)) continue;

    // each hidden effect alone shows, and a rail constant is not Han's law in disguise
    bool shows = true;
    double least = INFINITY;
    for (size_t k = 0; k < hidden.size() && shows; ++k) {
      Model one = sc.model;
      applyHiddenEffects(one, {hidden[k]}, "battery");
      const Simulation s1 = hidden.size() == 1 ? shot : simulate(sc, one);
      const double d = displacement(sc.model, base, one, s1);
      least = std::min(least, d);
      if (!(d >= visible)) shows = false;
      const BatteryEffect& e = *effects[k];
      const BaselineParam* b = e.law[0] ? nullptr : findBaselineParam(e.param);
      if (b && b->nanLaw != HanRailLaw::None)
        if (railGap(b->nanLaw, hidden[k].params[0].second, sc.model, base) < e.margin) shows = false;
    }
    if (!shows) continue;

    c.sceneJson = text;
    c.scene = std::move(sc);
    c.hidden = std::move(hidden);
    c.shotSeconds = shot.restTime - shot.startTime();
    c.visibility = effects.empty() ? 0.0 : least;
    c.measured = synthesize(truth, shot, c.sampling);
    return c;
  }
  throw std::runtime_error("battery case " + std::to_string(index) + ": no usable shot in " +
                           std::to_string(opt.maxDraws) + " draws");
}

const char* batteryOutcomeName(BatteryOutcome o) {
  switch (o) {
    case BatteryOutcome::Right: return "right";
    case BatteryOutcome::Partial: return "partial";
    case BatteryOutcome::Wrong: return "wrong";
    case BatteryOutcome::FalsePositive: return "false_positive";
    case BatteryOutcome::Missed: return "missed";
    case BatteryOutcome::NoCandidate: return "no_candidate";
  }
  return "?";
}

CaseScore scoreVerdict(const BatteryCase& c, const Verdict& verdict,
                       const std::vector<std::pair<std::string, double>>& lastRungParams) {
  CaseScore s;
  s.index = c.index;
  s.kind = c.kind;
  s.expected = c.expected;
  s.verdict = verdictLine(verdict);
  if (verdict.kind == VerdictKind::Missing) s.named = verdict.set;
  const std::set<std::string> want(s.expected.begin(), s.expected.end()), got(s.named.begin(), s.named.end());
  bool overlap = false;
  for (const std::string& n : got) overlap = overlap || want.count(n);
  if (verdict.kind == VerdictKind::Unexplained) s.outcome = BatteryOutcome::NoCandidate;
  else if (want.empty()) s.outcome = got.empty() ? BatteryOutcome::Right : BatteryOutcome::FalsePositive;
  else if (got.empty()) s.outcome = BatteryOutcome::Missed;
  else if (got == want) s.outcome = BatteryOutcome::Right;
  else s.outcome = overlap ? BatteryOutcome::Partial : BatteryOutcome::Wrong;
  if (s.outcome != BatteryOutcome::Right) return s;
  // every hidden parameter against the last rung (a law's parameter may be "law.param" there)
  for (const HiddenEffect& h : c.hidden)
    for (const auto& [name, value] : h.params) {
      ParamRecovery r;
      r.name = name;
      r.hidden = value;
      r.fitted = NAN;
      for (const auto& [fn, fv] : lastRungParams)
        if (fn == name || (!h.law.empty() && fn == h.law + "." + name)) r.fitted = fv;
      r.relError = std::isfinite(r.fitted) ? std::abs(r.fitted - value) / std::abs(value) : INFINITY;
      s.recovery.push_back(r);
    }
  return s;
}

CaseScore scoreCase(const BatteryCase& c, const Diagnosis& d) {
  CaseScore s = scoreVerdict(c, d.verdict,
                             d.ladder.empty() ? std::vector<std::pair<std::string, double>>{} : d.ladder.back().params);
  s.noiseFloor = d.noiseFloor;
  s.baselineRmse = d.baselineRmse;
  s.finalRmse = d.ladder.empty() ? d.baselineRmse : d.ladder.back().fit.rmse;
  s.seconds = d.seconds;
  return s;
}

std::string batteryLabel(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : "+") + n;
  return out.empty() ? "none" : out;
}

BatterySummary summarizeBattery(const std::vector<CaseScore>& scores, double tolerance) {
  BatterySummary s;
  s.tolerance = tolerance;
  std::vector<double> errors;
  for (const CaseScore& c : scores) {
    BatterySummary::Share& share = c.kind == BatteryKind::Control ? s.controls
        : c.kind == BatteryKind::Single                           ? s.singles
                                                                  : s.pairs;
    ++share.cases;
    share.right += c.outcome == BatteryOutcome::Right;
    s.falsePositives += c.outcome == BatteryOutcome::FalsePositive;
    ++s.outcomes[c.outcome];
    // labels of sorted names, so that a pair named in another order lands in its own column
    auto sorted = [](std::vector<std::string> v) {
      std::sort(v.begin(), v.end());
      return v;
    };
    const std::string named = c.outcome == BatteryOutcome::NoCandidate ? "no candidate" : batteryLabel(sorted(c.named));
    ++s.confusion[batteryLabel(sorted(c.expected))][named];
    for (const ParamRecovery& r : c.recovery) {
      ++s.recovered;
      s.within += r.relError <= tolerance;
      errors.push_back(r.relError);
    }
  }
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    const size_t n = errors.size();
    s.medianRelError = n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
  }
  return s;
}

}  // namespace carom
