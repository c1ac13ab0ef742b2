// The ladder's climb (ladder_climb.h) and verdict (ladder.h) on a scorer whose fits are a table:
// the choices are checked against what the rules say for those numbers, with no simulation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "carom/diagnose/ladder.h"
#include "carom/diagnose/tuning.h"
#include "diagnose/ladder_climb.h"

using namespace carom;

namespace {

constexpr int kResiduals = 2000;  // independent (rho = 0)

// a fit of RMSE `rmse` (m) with one free number per member
FitResult fitOf(double rmse, size_t members) {
  FitResult f;
  f.rmse = rmse;
  f.residuals = kResiduals;
  f.rss = rmse * rmse * kResiduals / 2.0;
  f.dof = 5 + int(members);
  return f;
}

std::string keyOf(std::vector<std::string> set) {
  std::sort(set.begin(), set.end());
  return joinedSet(set);
}

// Fits looked up by set; what the climb asked for is recorded.
struct TableScorer final : ladder::Scorer {
  std::map<std::string, double> rmse;  // by keyOf(set), m
  std::set<std::string> inertNames, refused;
  std::vector<std::string> rest;  // candidates only forwardRest offers
  LadderRules r{0.001};
  int restCalls = 0;
  std::vector<std::string> accepted;

  FitResult fitFor(const std::vector<std::string>& set) const { return fitOf(rmse.at(keyOf(set)), set.size()); }
  const LadderRules& rules() const override { return r; }
  bool worthStep(const Rung&) const override { return true; }
  std::vector<ladder::Option> forward(Rung& cur, const std::vector<std::string>& open) override {
    std::vector<ladder::Option> out;
    for (const std::string& n : open) {
      if (std::count(rest.begin(), rest.end(), n)) continue;
      std::vector<std::string> with = cur.laws;
      with.push_back(n);
      out.push_back({n, with, fitFor(with)});
    }
    return out;
  }
  std::vector<ladder::Option> forwardRest(Rung& cur) override {
    ++restCalls;
    std::vector<ladder::Option> out;
    for (const std::string& n : rest) {
      if (std::count(cur.laws.begin(), cur.laws.end(), n)) continue;
      std::vector<std::string> with = cur.laws;
      with.push_back(n);
      out.push_back({n, with, fitFor(with)});
    }
    return out;
  }
  bool inert(const FitResult&, const std::string& m) const override { return inertNames.count(m) > 0; }
  Rung rungOf(const ladder::Option& o, const Rung&) override {
    Rung x;
    x.laws = o.set;
    x.added = o.name;
    x.fit = o.fit;
    return x;
  }
  bool accept(const Rung&, Rung&, const std::string& name) override {
    if (refused.count(name)) return false;
    accepted.push_back(name);
    return true;
  }
  FitResult without(const Rung&, const std::vector<std::string>& less) override { return fitFor(less); }
  void finish(Rung& next, const Rung& cur, bool) override {
    next.evidence = r.evidence(next.fit, cur.fit);
  }
  void progress(const std::string&) override {}
};

std::vector<Rung> baselineLadder(const TableScorer& s) {
  Rung b;
  b.fit = s.fitFor({});
  return {b};
}

const Model kScene;
const std::vector<std::string> kNames = {"mu_cloth", "M_R", "e_ball"};

}  // namespace

TEST_CASE("ladder: the strongest decisive option first, a member no longer needed dropped", "[diagnose][ladder]") {
  // mu_cloth + M_R is the truth; e_ball imitates both on its own and is taken first
  TableScorer s;
  s.rmse = {{"baseline", 0.010},         {"mu_cloth", 0.005},          {"M_R", 0.008},
            {"e_ball", 0.004},           {"e_ball+mu_cloth", 0.0039},  {"M_R+e_ball", 0.0035},
            {"M_R+mu_cloth", 0.0010},    {"M_R+e_ball+mu_cloth", 0.000999}};
  std::vector<Rung> ladder = baselineLadder(s);
  ladder::climb(s, ladder, kNames, 3);
  REQUIRE(ladder.size() == 4);
  CHECK(ladder[1].laws == std::vector<std::string>{"e_ball"});
  CHECK(ladder[2].added == "M_R");  // 3.5 mm with M_R against 3.9 with mu_cloth
  // the third step: mu_cloth in, and e_ball no longer decisive beside the pair (0.999 vs 1.0 mm
  // with one more number): dropped
  CHECK(ladder[3].added == "mu_cloth");
  CHECK(ladder[3].dropped == std::vector<std::string>{"e_ball"});
  CHECK(keyOf(ladder[3].laws) == "M_R+mu_cloth");
  CHECK(ladder[3].fit.rmse == Approx(0.0010));

  const Verdict v = verdictOf(ladder, s.r, kScene, 1, [](const Rung& r) { return r.fit.rmse; });
  CHECK(v.kind == VerdictKind::Missing);
  CHECK(keyOf(v.set) == "M_R+mu_cloth");
  CHECK_FALSE(v.partial);
  CHECK(verdictLine(v) == "most likely missing: " + joinedSet(ladder[3].laws));
}

TEST_CASE("ladder: inert and refused options are passed over, the rest asked for above the floor",
          "[diagnose][ladder]") {
  TableScorer s;
  s.rmse = {{"baseline", 0.010}, {"mu_cloth", 0.004}, {"M_R", 0.006}, {"e_ball", 0.002}};
  SECTION("an inert best option is not taken") {
    s.inertNames = {"mu_cloth"};
    std::vector<Rung> ladder = baselineLadder(s);
    ladder::climb(s, ladder, kNames, 1);
    REQUIRE(ladder.size() == 2);
    CHECK(ladder[1].laws == std::vector<std::string>{"e_ball"});
  }
  SECTION("a refused option: the next decisive one") {
    s.refused = {"e_ball"};
    std::vector<Rung> ladder = baselineLadder(s);
    ladder::climb(s, ladder, kNames, 1);
    REQUIRE(ladder.size() == 2);
    CHECK(ladder[1].laws == std::vector<std::string>{"mu_cloth"});
  }
  SECTION("nothing decisive in the first options: the rest are fitted before the climb stops") {
    s.rmse = {{"baseline", 0.010}, {"mu_cloth", 0.010}, {"M_R", 0.010}, {"e_ball", 0.002}};
    s.rest = {"e_ball"};
    std::vector<Rung> ladder = baselineLadder(s);
    ladder::climb(s, ladder, kNames, 1);
    CHECK(s.restCalls == 1);
    REQUIRE(ladder.size() == 2);
    CHECK(ladder[1].laws == std::vector<std::string>{"e_ball"});
  }
  SECTION("at the floor nothing more is asked for") {
    s.rmse = {{"baseline", 0.0012}, {"mu_cloth", 0.0012}, {"M_R", 0.0012}, {"e_ball", 0.0012}};
    std::vector<Rung> ladder = baselineLadder(s);
    ladder::climb(s, ladder, kNames, 3);
    CHECK(s.restCalls == 0);
    CHECK(ladder.size() == 1);
    const Verdict v = verdictOf(ladder, s.r, kScene, 1, [](const Rung& r) { return r.fit.rmse; });
    CHECK(v.kind == VerdictKind::NoMissingEffect);
    CHECK(verdictLine(v) == "no missing effect");
  }
}

TEST_CASE("ladder verdict: a set that leaves more than a few floors is named only as a partial one",
          "[diagnose][ladder]") {
  const double floor = 0.001;
  const LadderRules rules{floor};
  Rung base, one;
  base.fit = fitOf(0.010, 0);
  one.laws = {"mu_cloth"};
  one.fit = fitOf(0.005, 1);
  auto rmseOf = [](const Rung& r) { return r.fit.rmse; };
  const Verdict v = verdictOf({base, one}, rules, kScene, 1, rmseOf);
  CHECK(v.kind == VerdictKind::Unexplained);
  CHECK(v.set.empty());
  CHECK(v.partialSet == std::vector<std::string>{"mu_cloth"});
  // the share of the error above the noise: (10^2 - 5^2) / (10^2 - 1^2)
  CHECK(v.explainedShare == Approx(75.0 / 99.0));
  CHECK(verdictLine(v) ==
        "no candidate explains the error (RMSE 10.0 mm, 10.0 noise floors); best partial set mu_cloth explains 76 % "
        "of it");
  // within the limit: named, and "explains part" above the floor
  const double within = 0.9 * kDiagnoseTuning.partialFloors * floor;
  one.fit = fitOf(within, 1);
  const Verdict w = verdictOf({base, one}, rules, kScene, 1, rmseOf);
  CHECK(w.kind == VerdictKind::Missing);
  CHECK(w.partial == (within > kDiagnoseTuning.floorFactor * floor));
  // a dataset reads its median shot error: a few shots in a wrong basin do not hide the set
  base.all.median = 0.010, one.all.median = 0.0011;
  one.fit = fitOf(0.008, 1);  // pooled, raised by those shots
  const Verdict d = verdictOf({base, one}, rules, kScene, 40, [](const Rung& r) { return r.all.median; });
  CHECK(d.kind == VerdictKind::Missing);
  CHECK(d.finalError == Approx(0.0011));
}
