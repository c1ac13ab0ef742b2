// Stage 4 of diagnose(): the set of candidates the data ask for, chosen by evidence.
//
// A greedy ladder (add the best single, then the best addition to it, ...) goes wrong when two
// effects are hidden together: the best single is often a third candidate that imitates both
// (a freed mu_cloth bending every path a little), and every later rung builds on it. So:
//  1. first step: every decisive single, and every pair of the best few singles fitted jointly;
//     a pair counts only when each member is needed (the pair is decisive against each single);
//     the option with the strongest evidence against the baseline is taken;
//  2. forward steps: each decisive single not in the set is screened by a cheap joint fit with
//     the set (from the set's fit), the best few are fitted fully, and the best of those is added
//     when it is decisive against the set;
//  3. backward step after each addition: every earlier member is refitted out of the set and
//     dropped when the set without it explains the data as well (an effect that only helped
//     while its partner was missing, or one whose parameters went back to no effect).
// Every fit of a set starts from fits of its subsets (never worse than them where the new
// members' starting values change nothing) and is made once (Context::fitSet).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/diagnose/tuning.h"
#include "diagnose/diagnose_stages.h"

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

void addRung(Context& c, const std::vector<std::string>& set, const std::string& added,
             const std::vector<std::string>& dropped, const FitResult& f, const FitResult& before) {
  Rung r;
  r.laws = set;
  r.added = added;
  r.dropped = dropped;
  r.rmse = f.rmse;
  r.bic = f.bic();
  r.evidence = c.evidence(f, before);
  for (size_t k = 0; k < f.params.size(); ++k) {
    r.params.push_back({f.params[k].name, f.value[Eigen::Index(k)]});
    r.stdErr.push_back(f.stdErr[Eigen::Index(k)]);
    r.status.push_back(c.statusOf(f, k));
    r.units.push_back(f.params[k].unit);
  }
  c.d.ladder.push_back(r);
  c.d.rungFits.push_back(f);
  if (c.opt.progress) {
    std::string s;
    for (const std::string& n : set) s += (s.empty() ? "" : "+") + n;
    std::fprintf(stderr, "diagnose: rung %zu: %s, RMSE %.2f mm (evidence %+.1f)\n", c.d.ladder.size() - 1,
                 s.c_str(), f.rmse * 1e3, r.evidence);
  }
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

// Whether a fit leaves anything a further effect could visibly explain: no fit goes below the
// noise, so when the RMSE is within the size floor of it (sqrt(floor^2 + (share floor)^2)) no
// addition can be decisive, and trying one only costs simulations.
bool roomLeft(const Context& c, const FitResult& f) {
  const double share = kDiagnoseTuning.minExplainedFloors;
  return f.rmse * f.rmse > c.floor * c.floor * (1.0 + share * share);
}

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
  for (const CandidateResult& r : d.ranking)
    if (r.decisive) options.push_back({{r.name}, r.deltaBic});
  std::vector<std::string> top;
  for (const CandidateResult& r : d.ranking)
    if (r.deltaBic < 0.0 && int(top.size()) < T.pairCandidates) top.push_back(r.name);
  for (size_t a = 0; a < top.size(); ++a)
    for (size_t b = a + 1; b < top.size(); ++b) {
      if (!compatible(top[a], top[b]) || !roomLeft(c, c.fits.at(Context::key({top[a]})))) continue;
      const std::vector<std::string> pair = {top[a], top[b]};
      // from the better single (top is in the order of evidence), the other at its start: the
      // pair's fit is then never worse than that single
      const FitResult& f = c.fitSet(pair, {Context::key({top[a]})});
      if (c.opt.progress)
        std::fprintf(stderr, "diagnose: pair %s+%s RMSE %.2f mm, evidence %+.1f\n", top[a].c_str(), top[b].c_str(),
                     f.rmse * 1e3, c.evidence(f, c.base));
      if (c.decisive(f, c.fits.at(Context::key({top[a]}))) && c.decisive(f, c.fits.at(Context::key({top[b]}))))
        options.push_back({pair, c.evidence(f, c.base)});
    }
  if (options.empty()) return;
  std::stable_sort(options.begin(), options.end(), [](const Option& x, const Option& y) { return x.evidence < y.evidence; });
  std::vector<std::string> set = options.front().set;
  {
    std::string added;
    for (const std::string& n : set) added += (added.empty() ? "" : "+") + n;
    addRung(c, set, added, {}, thorough(c, set), c.base);
  }

  // 2-3. forward steps, each followed by a backward step
  // each step adds one candidate and may drop others: a cap on the steps ends any cycle
  for (int step = 0; int(set.size()) < c.opt.maxRungs && step < 2 * c.opt.maxRungs; ++step) {
    const FitResult current = c.fits.at(Context::key(set));
    if (!roomLeft(c, current)) break;
    // screen every decisive single with the set by a cheap fit (the order of the singles alone
    // says little about what helps once the set is in), then fit the best few fully
    FitOptions cheap = c.opt.fit;
    cheap.starts = 1;
    cheap.globalEvals = T.screenEvals;
    cheap.profile = false;
    cheap.rounds = 1;
    std::vector<std::pair<double, std::string>> screened;
    for (const CandidateResult& r : d.ranking) {
      if (!r.decisive || contains(set, r.name)) continue;
      bool ok = true;
      for (const std::string& m : set) ok = ok && compatible(m, r.name);
      if (!ok) continue;
      std::vector<std::string> with = set;
      with.push_back(r.name);
      const auto known = c.fits.find(Context::key(with));
      const double rss = known != c.fits.end() ? known->second.rss : c.fitOnce(with, Context::key(set), cheap).rss;
      screened.push_back({rss, r.name});
    }
    std::stable_sort(screened.begin(), screened.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    std::string bestName;
    double bestEvidence = 0.0;
    for (size_t q = 0; q < screened.size() && int(q) < T.forwardCandidates; ++q) {
      std::vector<std::string> with = set;
      with.push_back(screened[q].second);
      const FitResult& f = c.fitSet(with, {Context::key(set)});
      const double e = c.evidence(f, current);
      if (c.decisive(f, current) && (bestName.empty() || e < bestEvidence)) bestName = screened[q].second, bestEvidence = e;
    }
    if (bestName.empty()) break;
    std::vector<std::string> with = set;
    with.push_back(bestName);
    // backward: drop members no longer needed
    std::vector<std::string> dropped;
    for (const std::string& m : set) {
      std::vector<std::string> without;
      for (const std::string& n : with)
        if (n != m) without.push_back(n);
      const FitResult& fw = c.fitSet(without, subsetStarts(c, without));
      if (!c.decisive(c.fits.at(Context::key(with)), fw)) {
        dropped.push_back(m);
        with = without;
      }
    }
    set = with;
    addRung(c, set, bestName, dropped, thorough(c, set), current);
  }
}

}  // namespace carom::diagnosis
