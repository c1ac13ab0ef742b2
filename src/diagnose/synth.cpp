#include "carom/diagnose/synth.h"

#include <cmath>
#include <random>

#include "carom/core/bounds.h"
#include "carom/core/error.h"
#include "carom/core/params.h"
#include "carom/physics/law.h"

namespace carom {
namespace {
double parseNumber(const std::string& text, const std::string& what, const std::string& spec) {
  size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw InputError(what, "\"" + spec + "\": \"" + text + "\" is not a finite number");
  return v;
}
}  // namespace

HiddenEffect parseHiddenEffect(const std::string& spec, const std::string& what) {
  HiddenEffect e;
  const size_t colon = spec.find(':');
  const size_t eq = spec.find('=');
  auto pairs = [&](const std::string& list) {
    size_t start = 0;
    while (start <= list.size()) {
      size_t comma = list.find(',', start);
      if (comma == std::string::npos) comma = list.size();
      const std::string item = list.substr(start, comma - start);
      const size_t q = item.find('=');
      if (q == std::string::npos || q == 0)
        throw InputError(what, "\"" + spec + "\": expected name=value, got \"" + item + "\"");
      e.params.push_back({item.substr(0, q), parseNumber(item.substr(q + 1), what, spec)});
      start = comma + 1;
    }
  };
  if (colon != std::string::npos) {  // NAME:p=v,...
    e.law = spec.substr(0, colon);
    if (e.law.empty()) throw InputError(what, "\"" + spec + "\": no law name before ':'");
    pairs(spec.substr(colon + 1));
  } else if (eq != std::string::npos) {  // PARAM=value
    pairs(spec);
  } else {  // a law with its default parameters
    e.law = spec;
  }
  if (e.law.empty() && e.params.empty()) throw InputError(what, "empty effect");
  return e;
}

void applyHiddenEffects(Model& model, const std::vector<HiddenEffect>& effects, const std::string& what) {
  for (const HiddenEffect& e : effects) {
    if (e.law.empty()) {
      for (const auto& [name, value] : e.params) {
        double* p = paramByName(model.params, name);
        if (!p) {
          std::vector<std::string> names;
          for (const ParamSpec& s : baselineParamSpecs()) names.push_back(s.name);
          const std::string close = closestName(name, names);
          throw InputError(
              what, "unknown parameter \"" + name + "\"" + (close.empty() ? "" : " (did you mean \"" + close + "\"?)"));
        }
        // the bounds a scene's physics.params must keep
        for (const ParamSpec& s : baselineParamSpecs())
          if (name == s.name) checkBounds(value, s.lo, s.hi, s.unit, what + " " + name);
        *p = value;
      }
      continue;
    }
    ActiveLaw* law = nullptr;
    for (ActiveLaw& a : model.laws)
      if (a.label == e.law || (a.law && e.law == a.law->name)) law = &a;
    if (!law) {
      model.laws.push_back(activate(e.law, what));
      law = &model.laws.back();
    }
    for (const auto& [name, value] : e.params) {
      bool found = false;
      for (size_t k = 0; k < law->info.size(); ++k)
        if (law->info[k].name == name) {
          checkBounds(value, law->info[k].lo, law->info[k].hi, law->info[k].unit, what + " " + e.law + ":" + name);
          law->params[k] = value, found = true;
        }
      if (!found) {
        std::vector<std::string> names;
        for (const ParamInfo& pi : law->info) names.push_back(pi.name);
        const std::string close = closestName(name, names);
        throw InputError(what,
                         "law \"" + e.law + "\" has no parameter \"" + name + "\"" +
                             (close.empty() ? "" : " (did you mean \"" + close + "\"?)"));
      }
    }
  }
  // a law that replaces an impact rule replaces any other of its kind
  for (size_t i = 0; i < model.laws.size(); ++i)
    for (size_t j = i + 1; j < model.laws.size(); ++j)
      if (model.laws[i].law && model.laws[j].law && model.laws[i].law->kind == model.laws[j].law->kind &&
          (model.laws[i].law->kind == LawKind::CushionImpact || model.laws[i].law->kind == LawKind::BallImpact))
        throw InputError(what,
                         "laws \"" + model.laws[i].label + "\" and \"" + model.laws[j].label + "\" both replace the " +
                             lawKindName(model.laws[i].law->kind) + " rule");
}

Measurement synthesize(const Model& model, const Simulation& shot, const SynthOptions& opt) {
  CAROM_DEMAND(opt.fps > 0.0 && opt.noise >= 0.0 && opt.drop >= 0.0 && opt.drop < 1.0 && opt.round >= 0.0 &&
               opt.minMove >= 0.0);
  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> gauss(0.0, opt.noise / std::sqrt(2.0));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double dt = 1.0 / opt.fps;
  const double t0 = shot.startTime();
  const long first = -long(std::floor(opt.before * opt.fps));
  const long last = long(std::ceil((shot.restTime - t0 + opt.after) * opt.fps));
  auto onGrid = [&](double c) { return opt.round > 0.0 ? std::round(c / opt.round) * opt.round : c; };
  // rows[i]: ball i's rows in time order
  std::vector<std::vector<RawSample>> rows(shot.ids.size());
  for (auto& r : rows) r.reserve(size_t(last - first + 1));
  // the correlated error: its own generator, each ball's x and y starting from the stationary law
  CAROM_DEMAND(opt.arSd >= 0.0 && (opt.arSd == 0.0 || opt.arTau > 0.0));
  std::mt19937_64 arRng(opt.seed ^ 0x9e3779b97f4a7c15ULL);
  std::normal_distribution<double> arGauss(0.0, 1.0);
  const double phi = opt.arSd > 0.0 ? std::exp(-dt / opt.arTau) : 0.0;
  std::vector<Vec2> ar(shot.ids.size(), Vec2::Zero());
  if (opt.arSd > 0.0)
    for (Vec2& e : ar) e = Vec2(arGauss(arRng), arGauss(arRng)) * opt.arSd;
  for (long k = first; k <= last; ++k) {
    const double ts = t0 + double(k) * dt;  // simulation clock
    for (size_t i = 0; i < shot.ids.size(); ++i) {
      // draw both numbers every frame, so the noise of one frame does not depend on the drops
      const double nx = gauss(rng), ny = gauss(rng), u = unit(rng);
      if (opt.arSd > 0.0 && k > first) {
        const double a = std::sqrt(1.0 - phi * phi) * opt.arSd;
        ar[i] = phi * ar[i] + a * Vec2(arGauss(arRng), arGauss(arRng));
      }
      if (u < opt.drop) continue;
      const Vec2 p = shot.stateAt(model, int(i), std::max(ts, t0)).p;
      RawSample r;
      r.t = opt.strikeTime + double(k) * dt;
      r.ball = shot.ids[i];
      r.x = onGrid(p.x() + nx + ar[i].x());
      r.y = onGrid(p.y() + ny + ar[i].y());
      rows[i].push_back(r);
    }
  }
  std::vector<RawSample> kept;
  for (const std::vector<RawSample>& ball : rows) {
    for (size_t k = 0; k < ball.size(); ++k) {
      const bool ends = k == 0 || k + 1 == ball.size();
      if (!ends && opt.minMove > 0.0 && std::hypot(ball[k].x - kept.back().x, ball[k].y - kept.back().y) < opt.minMove)
        continue;
      kept.push_back(ball[k]);
    }
  }
  return buildMeasurement(std::move(kept), "<synthetic>", "carom");
}

}  // namespace carom
