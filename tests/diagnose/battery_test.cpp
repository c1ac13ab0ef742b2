// The validation battery: its generator and scorer, and a fixed subset of its cases diagnosed.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "carom/diagnose/battery.h"
#include "carom/physics/law.h"

using namespace carom;

namespace {
// the subset the suite diagnoses, kept affordable: the shortest shots the strikes give often
// enough (the truth at rest within 7.5 s; with 1.5-4 m/s strikes about one draw in ten, under
// 6 s one in thousands) at up to 120 fps
BatteryOptions subsetOptions() {
  BatteryOptions o;
  o.seed = 1;
  o.maxShotSeconds = 7.5;
  o.maxFps = 120.0;
  return o;
}

const ParamSpec* specOf(const Law& law, const std::string& name) {
  for (const ParamSpec& s : law.params)
    if (name == s.name) return &s;
  return nullptr;
}
}  // namespace

TEST_CASE("diagnose battery: every effect's range lies in its parameter's bounds and off the presets' defaults",
          "[diagnose][battery]") {
  for (const BatteryEffect& e : batteryEffects()) {
    INFO(e.name);
    CHECK(e.lo < e.hi);
    std::vector<std::pair<double, double>> bounds;  // (lo, hi) of each drawn parameter
    if (*e.law) {
      const Law* law = findLaw(e.law);
      REQUIRE(law != nullptr);
      CHECK(std::string(e.name) == e.law);
      for (const char* p : std::string(e.param) == "slope" ? std::vector<const char*>{"slope_x", "slope_y"}
                                                           : std::vector<const char*>{e.param}) {
        const ParamSpec* s = specOf(*law, p);
        REQUIRE(s != nullptr);
        bounds.push_back({s->lo, s->hi});
        if (std::string(e.param) == "slope") CHECK(-e.hi >= s->lo);
      }
    } else {
      CHECK(std::string(e.name) == e.param);
      const ParamSpec* s = nullptr;
      for (const ParamSpec& b : baselineParamSpecs())
        if (std::string(b.name) == e.param) s = &b;
      REQUIRE(s != nullptr);
      bounds.push_back({s->lo, s->hi});
      // the range keeps room outside the window the margin cuts around each preset's default
      for (const std::string& preset : presetNames()) {
        const double def = paramByName(physicsPreset(preset), e.param);
        if (!std::isfinite(def)) continue;  // e_rail, mu_rail: Han's laws, checked per shot
        const double cut = std::max(0.0, std::min(e.hi, def + e.margin) - std::max(e.lo, def - e.margin));
        CHECK(e.hi - e.lo - cut > 0.25 * (e.hi - e.lo));
      }
    }
    for (const auto& [lo, hi] : bounds) {
      CHECK(e.lo >= lo);
      CHECK(e.hi <= hi);
    }
  }
}

TEST_CASE("diagnose battery: the mix has the kinds a run needs", "[diagnose][battery]") {
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 60; ++i) ++counts[int(batteryKind(i))];
  CHECK(counts[int(BatteryKind::Control)] >= 15);
  CHECK(counts[int(BatteryKind::Pair)] >= 8);
  CHECK(counts[0] + counts[1] + counts[2] == 60);
  // the first ten: 3 controls, 6 singles, 1 pair
  int first[3] = {0, 0, 0};
  for (int i = 0; i < 10; ++i) ++first[int(batteryKind(i))];
  CHECK(first[0] == 3);
  CHECK(first[1] == 6);
  CHECK(first[2] == 1);
}

TEST_CASE("diagnose battery: cases are reproducible from seed and index, non-trivial and in range",
          "[diagnose][battery]") {
  const BatteryOptions o = subsetOptions();
  std::set<std::string> singles;
  for (int i : {0, 1, 2, 3}) {
    INFO("case " << i);
    const BatteryCase a = makeBatteryCase(i, o), b = makeBatteryCase(i, o);
    CHECK(a.sceneJson == b.sceneJson);
    CHECK(a.hiddenSpec() == b.hiddenSpec());
    CHECK(a.sampling.seed == b.sampling.seed);
    REQUIRE(a.measured.tracks.size() == b.measured.tracks.size());
    for (size_t k = 0; k < a.measured.tracks.size(); ++k) {
      REQUIRE(a.measured.tracks[k].samples.size() == b.measured.tracks[k].samples.size());
      CHECK(a.measured.tracks[k].samples.back().p == b.measured.tracks[k].samples.back().p);
    }
    CHECK(a.kind == batteryKind(i));
    CHECK(a.expected.size() == a.hidden.size());
    CHECK(a.shotSeconds <= o.maxShotSeconds);
    CHECK(a.sampling.fps >= 50.0);
    CHECK(a.sampling.fps <= o.maxFps);
    CHECK(a.sampling.noise >= 0.5e-3);
    CHECK(a.sampling.noise <= 2e-3);
    REQUIRE(a.scene.strike.has_value());
    const Strike& st = *a.scene.strike;
    CHECK(*st.speed >= 1.5);
    CHECK(*st.speed <= 4.0);
    CHECK(st.side * st.side + st.height * st.height <= 0.25 + 1e-12);
    // every hidden value inside its effect's range
    for (size_t k = 0; k < a.hidden.size(); ++k) {
      const BatteryEffect* e = nullptr;
      for (const BatteryEffect& x : batteryEffects())
        if (a.expected[k] == x.name) e = &x;
      REQUIRE(e != nullptr);
      for (const auto& [name, value] : a.hidden[k].params) {
        CHECK(std::abs(value) >= e->lo);
        CHECK(std::abs(value) <= e->hi);
      }
      CHECK(a.visibility > 0.0);
    }
    if (a.kind == BatteryKind::Single) singles.insert(a.expected[0]);
  }
  // another seed gives another case
  BatteryOptions other = o;
  other.seed = 2;
  CHECK(makeBatteryCase(0, other).sceneJson != makeBatteryCase(0, o).sceneJson);
  CHECK(singles.size() == 2);  // cases 1 and 2 hide different effects
}

TEST_CASE("diagnose battery: the scorer classifies verdicts against the hidden set", "[diagnose][battery]") {
  BatteryCase control;
  control.kind = BatteryKind::Control;
  BatteryCase single;
  single.kind = BatteryKind::Single;
  single.hidden = {parseHiddenEffect("table_slope:slope_y=4e-4")};
  single.expected = {"table_slope"};
  BatteryCase pair;
  pair.kind = BatteryKind::Pair;
  pair.hidden = {parseHiddenEffect("M_R=6e-4"), parseHiddenEffect("e_ball=0.9")};
  pair.expected = {"M_R", "e_ball"};

  // verdicts as the ladder gives them: the kind and the set named
  auto missing = [](std::vector<std::string> set) {
    Verdict v;
    v.kind = VerdictKind::Missing;
    v.set = std::move(set);
    return v;
  };
  Verdict atFloor;  // no missing effect
  Verdict none;
  none.kind = VerdictKind::Unexplained;
  none.baselineRmse = 9.1e-3, none.floor = 9.1e-3 / 6.0;
  CHECK(verdictLine(missing({"M_R", "e_ball"})) == "most likely missing: M_R+e_ball");
  CHECK(verdictLine(atFloor) == "no missing effect");
  CHECK(verdictLine(none) == "no candidate explains the error (RMSE 9.1 mm, 6.0 noise floors)");

  CHECK(scoreVerdict(control, atFloor, {}).outcome == BatteryOutcome::Right);
  CHECK(scoreVerdict(control, missing({"eps"}), {}).outcome == BatteryOutcome::FalsePositive);
  CHECK(scoreVerdict(control, none, {}).outcome == BatteryOutcome::NoCandidate);
  CHECK(scoreVerdict(single, atFloor, {}).outcome == BatteryOutcome::Missed);
  CHECK(scoreVerdict(single, missing({"M_R"}), {}).outcome == BatteryOutcome::Wrong);
  CHECK(scoreVerdict(single, missing({"table_slope", "M_R"}), {}).outcome == BatteryOutcome::Partial);
  CHECK(scoreVerdict(pair, missing({"e_ball"}), {}).outcome == BatteryOutcome::Partial);
  CHECK(scoreVerdict(pair, missing({"e_ball", "M_R"}), {}).outcome == BatteryOutcome::Right);
  CHECK(scoreVerdict(pair, none, {}).outcome == BatteryOutcome::NoCandidate);

  // recovery from the last rung, a law's parameter found also as "law.param"
  const CaseScore s = scoreVerdict(single, missing({"table_slope"}),
                                   {{"table_slope.slope_x", 1e-5}, {"table_slope.slope_y", 4.4e-4}});
  REQUIRE(s.recovery.size() == 1);
  CHECK(s.recovery[0].name == "slope_y");
  CHECK(s.recovery[0].relError == Approx(0.1));
  const CaseScore p = scoreVerdict(pair, missing({"e_ball", "M_R"}), {{"e_ball", 0.9}, {"M_R", 3e-4}});
  REQUIRE(p.recovery.size() == 2);
  CHECK(p.recovery[0].relError == Approx(0.5));
  CHECK(p.recovery[1].relError == Approx(0.0).margin(1e-12));

  const BatterySummary sum = summarizeBattery(
      {scoreVerdict(control, atFloor, {}), scoreVerdict(control, missing({"eps"}), {}), s, p});
  CHECK(sum.controls.cases == 2);
  CHECK(sum.controls.right == 1);
  CHECK(sum.falsePositives == 1);
  CHECK(sum.falsePositiveRate() == Approx(0.5));
  CHECK(sum.singles.right == 1);
  CHECK(sum.pairs.right == 1);
  CHECK(sum.recovered == 3);
  CHECK(sum.within == 2);  // 0.1 and 0.0 within 15 %, 0.5 not
  CHECK(sum.medianRelError == Approx(0.1));
  CHECK(sum.confusion.at("none").at("eps") == 1);
  CHECK(sum.confusion.at("M_R+e_ball").at("M_R+e_ball") == 1);  // names sorted in a label
}

// The first ten cases of seed 1 with short shots: 3 controls, 6 single effects of different
// kinds, 1 pair. Each must be named right. The diagnosis decides; nothing here is tuned to it.
TEST_CASE("diagnose battery: a fixed subset is diagnosed right", "[diagnose][battery]") {
  const BatteryOptions o = subsetOptions();
  for (int i = 0; i < 10; ++i) {
    const BatteryCase c = makeBatteryCase(i, o);
    const Diagnosis d = diagnose(c.fitCase());
    const CaseScore s = scoreCase(c, d);
    INFO("case " << i << " (" << batteryKindName(c.kind) << "): hidden " << batteryLabel(c.expected) << " ["
                 << c.hiddenSpec() << "], " << c.scene.model.table.preset << ", " << c.sampling.fps << " fps, "
                 << c.sampling.noise * 1e3 << " mm; verdict \"" << verdictLine(d.verdict) << "\" (" << batteryOutcomeName(s.outcome)
                 << "), baseline " << d.baselineRmse * 1e3 << " mm -> " << s.finalRmse * 1e3 << " mm, floor "
                 << d.noiseFloor * 1e3 << " mm");
    CHECK(s.outcome == BatteryOutcome::Right);
    for (const ParamRecovery& r : s.recovery) {
      INFO(r.name << ": hidden " << r.hidden << ", fitted " << r.fitted);
      CHECK(r.relError <= 0.15);
    }
  }
}
