// A local candidate in the one-shot diagnosis (candidate_seeds.h): fitted from the starts the
// data give as well as from its defaults, and carried into the sets the search builds at the
// values of its own fit.
//
// The starts: the data's hints (hotspots of the rolling runs, where the refitted baseline first
// leaves the data) and the centres of the earliest segments the localisation stage placed. Each
// is screened by a cheap joint fit with the strike (one Nelder-Mead start of 40 evaluations, no
// profile); the best two are fitted fully from there, as the candidate's default start is, and
// the best fit of all is kept. The evidence of the result is the ordinary one (an effective BIC
// counting all of the candidate's parameters): the starts only decide where the fit begins.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "diagnose/diagnose_stages.h"

namespace carom::diagnosis {
namespace {
// starts fitted fully, after the screen (each costs about as much as the candidate's own fit)
constexpr size_t kSeedFits = 2;
// Nelder-Mead evaluations of a start's screening fit (the search's cheap fit: one start, no profile)
constexpr int kSeedScreenEvals = 40;
// segments whose error the localisation stage placed (diagnose_localize.cpp), earliest first,
// that give starts (each a dip and a bump, each screened by a cheap fit)
constexpr size_t kSegmentPlaces = 2;

// the error-weighted centres of the earliest segments that leave the floor: a local force bends
// the path where it acts, and the error it leaves is heaviest just past it
void addSegmentPlaces(std::vector<Localized> segments, CandidateHints& hints) {
  std::stable_sort(segments.begin(), segments.end(),
                   [](const Localized& a, const Localized& b) { return a.t0 < b.t0; });
  size_t added = 0;
  for (const Localized& L : segments)
    if (added < kSegmentPlaces && addPlace(hints, L.centroid, "segment of " + L.ball + " after " + L.from)) ++added;
}
}  // namespace

FitResult seededFit(Context& c, const std::string& name, const Model& start, FitResult best) {
  if (!c.hintsRead) {
    std::vector<FitCase> cs = {c.shot};
    cs[0].model = c.d.baselineModel;
    const std::vector<InitialFit> base = {c.base.cases[0].initial};
    c.hints = hintsFromData(cs, &base, c.floor);
    addSegmentPlaces(c.d.localization, c.hints);
    c.hintsRead = true;
  }
  const std::vector<Model> starts = candidateStarts(start, name, c.hints);
  // the screen: a cheap joint fit from each start (the strike moves with the dip: the baseline's
  // strike alone scores a start near the truth worse than none on a chaotic shot)
  FitOptions cheap = c.opt.fit;
  cheap.starts = 1, cheap.globalEvals = kSeedScreenEvals, cheap.profile = false, cheap.polish = false;
  std::vector<std::pair<double, size_t>> screen;
  std::vector<FitResult> screened;
  for (size_t k = 0; k < starts.size(); ++k) {
    screened.push_back(c.fitFromModel({name}, starts[k], c.base.cases[0].initial, cheap));
    screen.push_back({screened.back().rss, k});
  }
  std::stable_sort(screen.begin(), screen.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t q = 0; q < screen.size() && q < kSeedFits; ++q) {
    const size_t k = screen[q].second;
    const FitResult& sc = screened[k];
    FitResult f = c.fitFromModel({name}, c.modelAt({name}, sc), sc.cases[0].initial, c.opt.fit);
    if (c.opt.progress)
      std::fprintf(stderr, "diagnose: %s from the %s at (%.2f, %.2f): RMSE %.2f (screen) -> %.2f mm\n", name.c_str(),
                   c.hints.local[k].from.c_str(), c.hints.local[k].c.x(), c.hints.local[k].c.y(), sc.rmse * 1e3,
                   f.rmse * 1e3);
    if (f.rss < best.rss) best = std::move(f);
  }
  return best;
}

void startSeededMembers(const Context& c, const std::vector<std::string>& set, const std::string& startKey, Model& m) {
  const std::vector<std::string> had = Context::members(startKey);
  for (const std::string& name : set) {
    if (!seededCandidate(name) || std::find(had.begin(), had.end(), name) != had.end()) continue;
    const auto own = c.fits.find(Context::key({name}));
    if (own == c.fits.end()) continue;
    const Model alone = c.modelAt({name}, own->second);
    for (const ActiveLaw& a : alone.laws) {
      if (a.law != findLaw(name)) continue;
      bool on = false;
      for (ActiveLaw& b : m.laws)
        if (b.law == a.law) b.params = a.params, on = true;
      if (!on) m.laws.push_back(a);
    }
  }
}

}  // namespace carom::diagnosis
