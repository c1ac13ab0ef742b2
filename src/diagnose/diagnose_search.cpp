// Stage 4 of diagnose(): the set of candidates the data ask for, chosen by evidence.
//
// A greedy ladder (add the best single, then the best addition to it, ...) goes wrong when two
// effects are hidden together: the best single is often a third candidate that imitates both
// (a freed mu_cloth bending every path a little), and every later rung builds on it. So:
//  1. first step: every decisive single, every pair of the best few singles fitted jointly and,
//     when the best single stays above the floor, the best single with the best partners of a
//     screen (below); a pair counts only when each member is needed (the pair is decisive against
//     each single) and neither is inert (its parameters at their defaults: the fall of the error
//     is then the strike's); the option with the strongest evidence against the baseline is taken;
//  2. forward steps: the candidates not in the set are screened (a cheap joint fit with the set,
//     and probes that refit the strike with a parameter moved; every compatible candidate while
//     the set is above the floor, the decisive singles at it), the best few are fitted fully, and
//     the best of those is added when it is decisive against the set and not inert;
//  3. backward step after each addition: every earlier member is refitted out of the set (from
//     the fitted subsets and from the set's own fit with it taken out) and dropped when the set
//     without it explains the data as well (an effect that only helped
//     while its partner was missing, or one whose parameters went back to no effect).
// Every fit of a set starts from fits of its subsets (never worse than them where the new
// members' starting values change nothing) and is made once (Context::fitSet).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/diagnose/fit_initial.h"
#include "carom/diagnose/tuning.h"
#include "diagnose/diagnose_stages.h"
#include "diagnose/ladder_climb.h"

namespace carom::diagnosis {
namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// keys of the largest fitted subsets of `set` (at most two), to start its fit from
std::vector<std::string> subsetStarts(const Context& c, const std::vector<std::string>& set) {
  std::vector<std::pair<size_t, std::string>> subs;
  for (const auto& [k, f] : c.fits) {
    const std::vector<std::string> s = Context::members(k);
    bool sub = s.size() <= set.size();
    for (const std::string& n : s) sub = sub && contains(set, n);
    if (sub) subs.push_back({s.size(), k});
  }
  std::stable_sort(subs.begin(), subs.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<std::string> out;
  for (const auto& [n, k] : subs)
    if (out.size() < 2) out.push_back(k);
  return out;
}

// the progress line of a rung taken
void sayRung(const Context& c, const Rung& r, size_t index) {
  if (c.opt.progress)
    std::fprintf(stderr, "diagnose: rung %zu: %s, RMSE %.2f mm (evidence %+.1f)\n", index,
                 r.laws.empty() ? "" : joinedSet(r.laws).c_str(), r.fit.rmse * 1e3, r.evidence);
}

void addRung(Context& c, const std::vector<std::string>& set, const std::string& added,
             const std::vector<std::string>& dropped, const FitResult& f, const FitResult& before) {
  Rung r;
  r.laws = set;
  r.added = added;
  r.dropped = dropped;
  r.fit = f;
  describeRung(r, c.shot.model);
  r.evidence = c.evidence(f, before);
  c.d.ladder.push_back(r);
  sayRung(c, r, c.d.ladder.size() - 1);
}

// `without` (a set less some members) refitted from the fuller set's fit `withFit`: its strike,
// the remaining members' values, the left-out members back at their defaults; kept when better
const FitResult& refitOutOf(Context& c, const std::vector<std::string>& without, const FitResult& withFit) {
  return c.keep(without, c.fitFromModel(without, c.modelAt(without, withFit), withFit.cases[0].initial, c.opt.fit));
}

// the set refitted once more with more effort from its own result, when it stays above the floor
// (before more candidates are asked for, make sure it is not a local minimum)
const FitResult& thorough(Context& c, const std::vector<std::string>& set) {
  const FitResult& f = c.fitSet(set, {Context::key(set)});
  if (f.rmse <= kDiagnoseTuning.floorFactor * c.floor) return f;
  FitOptions more = c.opt.fit;
  more.starts = c.opt.fit.starts + 2;
  more.globalEvals = 3 * c.opt.fit.globalEvals;
  return c.fitSet(set, {Context::key(set)}, &more);
}

// Candidates that could join `set`, screened cheaply, best first. Which candidates: while the
// set stays above the floor, every compatible one — an effect hidden beside another may do
// nothing alone (its fit alone bends the strike instead: mu_cloth beside ball friction), so not
// being decisive alone says little about what it does with the set; at the floor only the
// decisive singles, nothing else can be visible there.
//
// How: a cheap joint fit with the set (one start, a short Nelder-Mead, no profile, from the
// set's fit) and, for every parameter with a nonzero start, two probes: the strike alone refitted
// (a short fit) with the parameter halfway from its start to each end of the search box, the set
// held. The joint fit moves the strike only locally, and a parameter that changes the sliding
// after the strike (mu_cloth) needs another strike before its fall of the error shows.
struct Screened {
  double rmse = INFINITY;  // the best the screen reached, m
  std::string name;
  bool probed = false;  // a probe reached it: the full fit starts from there as well
  Model model;          // the probe's model and strike
  InitialFit init;
};

std::vector<Screened> screen(Context& c, const std::vector<std::string>& set, const std::vector<std::string>& open) {
  const DiagnoseTuning& T = kDiagnoseTuning;
  FitOptions cheap = c.opt.fit;
  cheap.starts = 1;
  cheap.globalEvals = T.screenEvals;
  cheap.profile = false;
  cheap.rounds = 1;
  InitialFitOptions io = c.opt.fit.initial;
  io.ball = c.shot.ball;
  io.maxEvals = T.screenProbeEvals;
  const FitResult& from = c.fits.at(Context::key(set));
  const bool wide = from.rmse > T.floorFactor * c.floor;
  std::vector<Screened> out;
  for (const std::string& name : open) {
    bool decisive = false;
    for (const Candidate& x : c.d.ranking)
      if (x.name == name) decisive = x.decisive;
    if (!(wide || decisive)) continue;
    std::vector<std::string> with = set;
    with.push_back(name);
    Screened sc;
    sc.name = name;
    const auto known = c.fits.find(Context::key(with));
    sc.rmse = known != c.fits.end() ? known->second.rmse : c.fitOnce(with, Context::key(set), cheap).rmse;
    if (known == c.fits.end()) {
      Model base = c.modelAt(set, from);
      for (const FreeParam& p : resolveFreeParams(base, {name}, "diagnose")) {
        const double v = getParam(base, p);
        if (!std::isfinite(v) || v == 0.0) continue;
        const double w = kFitTuning.searchWidthFactor * std::abs(v);
        for (const double end : {std::max(p.lo, v - w), std::min(p.hi, v + w)}) {
          Model m = base;
          setParam(m, p, 0.5 * (v + end));
          const InitialFit g = fitInitialState(m, c.shot.before, c.shot.measured, io);
          c.d.evals += g.evals;
          if (!g.ok) continue;
          const double r = rmseUnder(m, c.shot, g);
          if (r < sc.rmse) sc.rmse = r, sc.probed = true, sc.model = m, sc.init = g;
        }
      }
    }
    out.push_back(std::move(sc));
  }
  std::stable_sort(out.begin(), out.end(), [](const Screened& x, const Screened& y) { return x.rmse < y.rmse; });
  if (c.opt.progress) {
    std::string s;
    for (const Screened& x : out) {
      char b[80];
      std::snprintf(b, sizeof b, " %s %.2f%s", x.name.c_str(), x.rmse * 1e3, x.probed ? " (probe)" : "");
      s += b;
    }
    std::fprintf(stderr, "diagnose: screened with %s (RMSE mm):%s\n", Context::key(set).c_str(), s.c_str());
  }
  return out;
}

// the set with one more member fitted fully: from the set's fit, and from the screen's probe
const FitResult& fitWith(Context& c, const std::vector<std::string>& set, const Screened& sc) {
  std::vector<std::string> with = set;
  with.push_back(sc.name);
  c.fitSet(with, {Context::key(set)});
  if (sc.probed) c.keep(with, c.fitFromModel(with, sc.model, sc.init, c.opt.fit));
  return c.fits.at(Context::key(with));
}

// One shot's scorer for the ladder (ladder_climb.h): fits of sets memoised in the Context, the
// screen above, no held-out gate (one shot has no folds to hold out).
class ShotScorer final : public ladder::Scorer {
 public:
  explicit ShotScorer(Context& c) : c_(c), rules_(c.rules()) {}
  const LadderRules& rules() const override { return rules_; }
  bool worthStep(const Rung& cur) const override { return c_.roomLeft(cur.fit); }
  // the candidates screened with the set by a cheap fit (the order of the singles alone says
  // little about what helps once the set is in), the best few fitted fully
  std::vector<ladder::Option> forward(Rung& cur, const std::vector<std::string>& open) override {
    screened_ = screen(c_, cur.laws, open);
    return fitted(cur, 0, size_t(kDiagnoseTuning.forwardCandidates));
  }
  std::vector<ladder::Option> forwardRest(Rung& cur) override {
    return fitted(cur, size_t(kDiagnoseTuning.forwardCandidates), screened_.size());
  }
  bool inert(const FitResult& f, const std::string& member) const override { return c_.inert(f, member); }
  Rung rungOf(const ladder::Option& o, const Rung&) override {
    Rung r;
    r.laws = o.set;
    r.added = o.name;
    r.fit = o.fit;
    return r;
  }
  bool accept(const Rung&, Rung&, const std::string&) override { return true; }
  // from its fitted subsets, and from the set's own fit with the member taken out (its strike,
  // the others' values): a member whose parameters went back to no effect is then dropped
  // whatever the subsets' fits reached
  FitResult without(const Rung& next, const std::vector<std::string>& less) override {
    c_.fitSet(less, subsetStarts(c_, less));
    return refitOutOf(c_, less, c_.fits.at(Context::key(next.laws)));
  }
  void finish(Rung& next, const Rung& cur, bool) override {
    next.fit = thorough(c_, next.laws);
    describeRung(next, c_.shot.model);
    next.evidence = c_.evidence(next.fit, cur.fit);
    sayRung(c_, next, c_.d.ladder.size());
  }
  void progress(const std::string&) override {}  // one shot prints its rungs only

 private:
  // the screened candidates [from, to) fitted fully with the set
  std::vector<ladder::Option> fitted(const Rung& cur, size_t from, size_t to) {
    std::vector<ladder::Option> out;
    for (size_t q = from; q < screened_.size() && q < to; ++q) {
      std::vector<std::string> with = cur.laws;
      with.push_back(screened_[q].name);
      out.push_back({screened_[q].name, with, fitWith(c_, cur.laws, screened_[q])});
    }
    return out;
  }
  Context& c_;
  LadderRules rules_;
  std::vector<Screened> screened_;  // the last forward step's screen, best first
};

}  // namespace

void search(Context& c) {
  const DiagnoseTuning& T = kDiagnoseTuning;
  Diagnosis& d = c.d;

  // 1. singles and pairs of the best few
  struct Option {
    std::vector<std::string> set;
    double evidence;
  };
  std::vector<Option> options;
  for (const Candidate& r : d.ranking)
    if (r.decisive) options.push_back({{r.name}, r.deltaBic});
  // a pair with one inert member is a better fit of the other alone (its strike): that single is
  // refitted from it and, when decisive, is an option with the evidence it then has
  auto singleFromPair = [&](const std::vector<std::string>& pair, const FitResult& f) {
    for (size_t k = 0; k < 2; ++k) {
      const std::string& one = pair[k];
      if (!c.inert(f, pair[1 - k]) || c.inert(f, one)) continue;
      const FitResult& g = c.keep({one}, c.fitFromModel({one}, c.modelAt({one}, f), f.cases[0].initial, c.opt.fit));
      if (c.opt.progress)
        std::fprintf(stderr, "diagnose: %s refitted from the pair with inert %s: RMSE %.2f mm\n", one.c_str(),
                     pair[1 - k].c_str(), g.rmse * 1e3);
      if (c.decisive(g, c.base)) options.push_back({{one}, c.evidence(g, c.base)});
    }
  };
  std::vector<std::string> top;
  for (const Candidate& r : d.ranking)
    if (r.deltaBic < 0.0 && int(top.size()) < T.pairCandidates) top.push_back(r.name);
  for (size_t a = 0; a < top.size(); ++a)
    for (size_t b = a + 1; b < top.size(); ++b) {
      if (!compatible(top[a], top[b]) || !c.roomLeft(c.fits.at(Context::key({top[a]})))) continue;
      const std::vector<std::string> pair = {top[a], top[b]};
      // from the better single (top is in the order of evidence), the other at its start: the
      // pair's fit is then never worse than that single
      const FitResult& f = c.fitSet(pair, {Context::key({top[a]})});
      if (c.opt.progress)
        std::fprintf(stderr, "diagnose: pair %s+%s RMSE %.2f mm, evidence %+.1f\n", top[a].c_str(), top[b].c_str(),
                     f.rmse * 1e3, c.evidence(f, c.base));
      if (c.decisive(f, c.fits.at(Context::key({top[a]}))) && c.decisive(f, c.fits.at(Context::key({top[b]}))) &&
          !c.inert(f, top[a]) && !c.inert(f, top[b]))
        options.push_back({pair, c.evidence(f, c.base)});
      else singleFromPair(pair, f);
    }
  // the best single's partners beyond the few best singles, when it stays above the floor: every
  // compatible candidate, fitted fully with it, before the search may stop above the floor (the
  // partner of a hidden pair may do nothing alone, and a strike refitted for the single may
  // absorb it: screen above)
  if (!d.ranking.empty() && d.ranking[0].decisive) {
    const std::vector<std::string> best = {d.ranking[0].name};
    const FitResult& single = c.fits.at(Context::key(best));
    if (single.rmse > T.floorFactor * c.floor) {
      const std::vector<Screened> partners = screen(c, best, openCandidates(c.names, best));
      for (size_t q = 0; q < partners.size(); ++q) {
        if (contains(top, partners[q].name)) continue;  // fitted as a pair of the best above
        const std::vector<std::string> pair = {best[0], partners[q].name};
        const FitResult& f = fitWith(c, best, partners[q]);
        const auto other = c.fits.find(Context::key({partners[q].name}));
        if (c.opt.progress)
          std::fprintf(stderr, "diagnose: pair %s+%s RMSE %.2f mm, evidence %+.1f\n", best[0].c_str(),
                       partners[q].name.c_str(), f.rmse * 1e3, c.evidence(f, c.base));
        if (c.decisive(f, single) && (other == c.fits.end() || c.decisive(f, other->second)) && !c.inert(f, best[0]) &&
            !c.inert(f, partners[q].name))
          options.push_back({pair, c.evidence(f, c.base)});
        else singleFromPair(pair, f);
      }
    }
  }
  if (options.empty()) return;
  std::stable_sort(options.begin(), options.end(),
                   [](const Option& x, const Option& y) { return x.evidence < y.evidence; });
  std::vector<std::string> set = options.front().set;
  {
    std::string added;
    for (const std::string& n : set) added += (added.empty() ? "" : "+") + n;
    // a pair taken is checked backward too: each member refitted out of the pair's own fit (its
    // strike, the other's value) and dropped when the other alone then explains the data as well
    // (the pair was only better than a single fit that had stopped in a worse basin)
    std::vector<std::string> dropped;
    if (set.size() == 2) {
      const FitResult pairFit = thorough(c, set);
      for (size_t k = 0; k < 2 && set.size() == 2; ++k) {
        const std::vector<std::string> one = {set[1 - k]};
        const FitResult& fw = refitOutOf(c, one, pairFit);
        if (c.opt.progress)
          std::fprintf(stderr, "diagnose: %s refitted from the pair without %s: RMSE %.2f mm\n", one[0].c_str(),
                       set[k].c_str(), fw.rmse * 1e3);
        if (!c.decisive(pairFit, fw) && c.decisive(fw, c.base)) dropped.push_back(set[k]), set = one;
      }
    }
    addRung(c, set, dropped.empty() ? added : set[0], dropped, thorough(c, set), c.base);
  }

  // 2-3. forward steps, each followed by a backward step: the ladder's climb (ladder.cpp)
  ShotScorer scorer(c);
  ladder::climb(scorer, d.ladder, c.names, c.opt.maxRungs);
}

}  // namespace carom::diagnosis
