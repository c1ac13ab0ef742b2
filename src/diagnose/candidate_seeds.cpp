// Start points of a candidate's fit read from the data (candidate_seeds.h).
#include "carom/diagnose/candidate_seeds.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Core>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/empirical.h"
#include "carom/diagnose/json_report.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/law.h"

namespace carom {
namespace {
// a localisation place's start: the width of the dips real beds show (docs/laws.md) and a depth
// in their range, as a dip and as a bump
constexpr double kPlaceSigma = 0.12;
constexpr double kPlaceDepth = 0.001;
// a place within this of a hint already held adds nothing, m
constexpr double kPlaceHeld = 0.02;
// where a ball's error "leaves the data": its mean over this many samples passes this many
// noise floors (and at least kLeaveMin, m), so that one noisy sample does not
constexpr int kLeaveSamples = 5;
constexpr double kLeaveFloors = 3.0;
constexpr double kLeaveMin = 0.003;
// at most this many localisation places (the earliest departures of the cases with the largest
// baseline error): each is two fits
constexpr size_t kMaxPlaces = 2;

const LocalBed* localOf(const std::string& name) {
  const Law* l = findLaw(name);
  return l ? l->local : nullptr;
}

// the first place where `model` from `f` leaves the measurement of `c`, and the place one dip
// width back along that ball's track; false when it never does
bool departure(const FitCase& c, const Model& model, const InitialFit& f, double floor, double& when, Vec2& at,
               Vec2& before) {
  if (!f.ok) return false;
  const SampleSet ss = flattenSamples(c.measured, c.before.ids);
  if (ss.t.empty()) return false;
  Eigen::VectorXd r;
  positionResiduals(model, simulateStruck(model, f.state, f.ball, c.measured.t1() - f.timeOffset + 0.05), ss,
                    f.timeOffset, r);
  if (!r.allFinite()) return false;
  const double limit = std::max(kLeaveFloors * floor, kLeaveMin);
  bool found = false;
  for (size_t b = 0; b + 1 < ss.begin.size(); ++b) {
    const size_t lo = ss.begin[b], hi = ss.begin[b + 1];
    for (size_t k = lo; k + kLeaveSamples <= hi; ++k) {
      double sum = 0.0;
      for (size_t j = k; j < k + kLeaveSamples; ++j) sum += std::hypot(r[Eigen::Index(2 * j)], r[Eigen::Index(2 * j + 1)]);
      if (sum / kLeaveSamples <= limit) continue;
      if (!found || ss.t[k] < when) {
        found = true;
        when = ss.t[k];
        at = ss.p[k];
        // one dip width back along the measured track
        double path = 0.0;
        size_t j = k;
        while (j > lo && path < kPlaceSigma) path += (ss.p[j] - ss.p[j - 1]).norm(), --j;
        before = ss.p[j];
      }
      break;
    }
  }
  return found;
}
}  // namespace

CandidateHints hintsFromData(const std::vector<FitCase>& cases, const std::vector<InitialFit>* baseline,
                             double floor) {
  CandidateHints h;
  if (cases.empty()) return h;
  // the hotspots of the pooled rolling runs
  EmpiricalOptions eo;
  const EmpiricalResult er = analyseEmpirics(cases, eo);
  h.rollingRuns = er.field.runs;
  for (const Hotspot& s : er.field.hotspots)
    h.local.push_back({Vec2(s.x, s.y), s.scale, s.dip ? s.depth : -s.depth, s.z, "hotspot"});
  if (!baseline || baseline->size() != cases.size()) return h;
  // where the baseline first leaves the data, in the cases it misses most
  std::vector<std::pair<double, size_t>> worst;
  for (size_t i = 0; i < cases.size(); ++i) worst.push_back({-(*baseline)[i].rmse, i});
  std::stable_sort(worst.begin(), worst.end());
  size_t places = 0;
  for (const auto& [negRmse, i] : worst) {
    if (places >= kMaxPlaces) break;
    double when = 0.0;
    Vec2 at = Vec2::Zero(), before = Vec2::Zero();
    if (!departure(cases[i], cases[i].model, (*baseline)[i], floor, when, at, before)) continue;
    for (const Vec2& p : {before, at}) {
      if (places >= kMaxPlaces) break;
      // (a place already held: the error showed within a dip width of the track's start)
      if (addPlace(h, p, "localisation")) ++places;
    }
  }
  return h;
}

bool addPlace(CandidateHints& h, const Vec2& p, const std::string& from) {
  for (const LocalHint& q : h.local)
    if ((q.c - p).norm() < kPlaceHeld) return false;
  for (double sign : {1.0, -1.0}) h.local.push_back({p, kPlaceSigma, sign * kPlaceDepth, 0.0, from});
  return true;
}

bool seededCandidate(const std::string& candidate) { return localOf(candidate) != nullptr; }

std::vector<Model> candidateStarts(const Model& start, const std::string& candidate, const CandidateHints& hints) {
  std::vector<Model> out;
  const LocalBed* loc = localOf(candidate);
  const Law* law = findLaw(candidate);
  if (!loc) return out;
  for (const LocalHint& h : hints.local) {
    Model m = start;
    for (ActiveLaw& a : m.laws) {
      if (a.law != law) continue;
      auto set = [&](int k, double v) {
        if (k >= 0 && size_t(k) < a.params.size())
          a.params[size_t(k)] = std::clamp(v, a.info[size_t(k)].lo, a.info[size_t(k)].hi);
      };
      set(loc->x0, h.c.x());
      set(loc->y0, h.c.y());
      set(loc->depth, h.depth);
      set(loc->sigma, h.sigma);
    }
    out.push_back(std::move(m));
  }
  return out;
}

FitResult fitFromStarts(std::vector<FitCase>& cases, const std::vector<FreeParam>& params, const FitOptions& opt,
                        const std::vector<InitialFit>& strikes, const std::string& candidate,
                        const CandidateHints& hints, FitResult best, int& evals, size_t fits) {
  if (cases.empty() || !seededCandidate(candidate)) return best;
  // every case's model at every start
  std::vector<std::vector<Model>> at(cases.size());
  for (size_t i = 0; i < cases.size(); ++i) at[i] = candidateStarts(cases[i].model, candidate, hints);
  const size_t n = at[0].size();
  std::vector<std::pair<double, size_t>> screen;
  for (size_t k = 0; k < n; ++k) {
    double ss = 0.0;
    for (size_t i = 0; i < cases.size() && i < strikes.size(); ++i) {
      const SampleSet s = flattenSamples(cases[i].measured, cases[i].before.ids);
      const InitialFit& f = strikes[i];
      if (!f.ok || s.t.empty()) continue;
      Eigen::VectorXd r;
      positionResiduals(at[i][k], simulateStruck(at[i][k], f.state, f.ball, cases[i].measured.t1() - f.timeOffset + 0.05),
                        s, f.timeOffset, r);
      ++evals;
      ss += r.allFinite() ? r.squaredNorm() : INFINITY;
    }
    screen.push_back({ss, k});
  }
  std::stable_sort(screen.begin(), screen.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Model> bestModels;
  for (const FitCase& c : cases) bestModels.push_back(c.model);
  for (size_t q = 0; q < screen.size() && q < fits; ++q) {
    std::vector<FitCase> cs = cases;
    for (size_t i = 0; i < cs.size(); ++i) cs[i].model = at[i][screen[q].second];
    FitResult f = fitPhysics(cs, params, opt, &strikes);
    evals += f.evals;
    if (f.rss < best.rss) {
      best = std::move(f);
      for (size_t i = 0; i < cs.size(); ++i) bestModels[i] = cs[i].model;
    }
  }
  for (size_t i = 0; i < cases.size(); ++i) cases[i].model = bestModels[i];
  return best;
}

std::vector<LocalEffect> localEffects(const Model& model, const std::vector<std::string>& chosen, const FitResult* fit) {
  std::vector<LocalEffect> out;
  for (const std::string& name : chosen) {
    const LocalBed* loc = localOf(name);
    if (!loc) continue;
    const Law* law = findLaw(name);
    for (const ActiveLaw& a : model.laws) {
      if (a.law != law) continue;
      LocalEffect e;
      e.law = a.label;
      auto value = [&](int k) { return k >= 0 && size_t(k) < a.params.size() ? a.params[size_t(k)] : NAN; };
      // the fit's standard error of parameter k of this law, NaN when it has none
      auto err = [&](int k) {
        if (!fit) return double(NAN);
        for (size_t q = 0; q < fit->params.size(); ++q)
          if (fit->params[q].law == a.label && fit->params[q].index == k && q < size_t(fit->stdErr.size()))
            return fit->stdErr[Eigen::Index(q)];
        return double(NAN);
      };
      const double depth = value(loc->depth);
      e.dip = depth >= 0.0;
      e.depth = std::abs(depth);
      e.x = value(loc->x0), e.y = value(loc->y0), e.sigma = value(loc->sigma);
      e.xErr = err(loc->x0), e.yErr = err(loc->y0), e.depthErr = err(loc->depth);
      char b[160];
      std::snprintf(b, sizeof b, "a local %s near (%.2f, %.2f) m, %s %.1f mm (width %.0f cm)", e.dip ? "dip" : "bump",
                    e.x, e.y, e.dip ? "depth" : "height", e.depth * 1e3, e.sigma * 1e2);
      e.sentence = b;
      out.push_back(std::move(e));
    }
  }
  return out;
}

nlohmann::json localEffectsJson(const std::vector<LocalEffect>& effects) {
  nlohmann::json out = nlohmann::json::array();
  for (const LocalEffect& e : effects)
    out.push_back({{"law", e.law},
                   {"kind", e.dip ? "dip" : "bump"},
                   {"x_m", e.x},
                   {"y_m", e.y},
                   {"depth_m", e.depth},
                   {"sigma_m", e.sigma},
                   {"x_stderr_m", jsonNumber(e.xErr)},
                   {"y_stderr_m", jsonNumber(e.yErr)},
                   {"depth_stderr_m", jsonNumber(e.depthErr)},
                   {"sentence", e.sentence}});
  return out;
}

std::string localEffectsMarkdown(const std::vector<LocalEffect>& effects) {
  // " +- 0.004" where the fit gives an error, else nothing
  auto pm = [](double v, double scale, const char* spec) {
    char t[40] = "";
    if (std::isfinite(v)) std::snprintf(t, sizeof t, spec, v * scale);
    return std::string(t);
  };
  std::string out;
  for (const LocalEffect& e : effects) {
    char b[400];
    std::snprintf(b, sizeof b, "Local effect (`%s`): %s; fitted centre x0 = %.3f%s m, y0 = %.3f%s m, %s = %.2f%s mm.\n",
                  e.law.c_str(), e.sentence.c_str(), e.x, pm(e.xErr, 1.0, " +- %.3f").c_str(), e.y,
                  pm(e.yErr, 1.0, " +- %.3f").c_str(), e.dip ? "depth" : "height", e.depth * 1e3,
                  pm(e.depthErr, 1e3, " +- %.2f").c_str());
    out += b;
  }
  return out;
}

}  // namespace carom
