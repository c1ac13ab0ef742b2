// The empirical analysis of one shot and of a set of shots (empirical.h): stage calls only.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iterator>
#include <mutex>
#include <thread>

#include "carom/diagnose/align.h"
#include "carom/diagnose/detect_events.h"
#include "carom/diagnose/empirical.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/diagnose/noise.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/strike.h"
#include "diagnose/empirical_common.h"

namespace carom {
namespace {
double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// the model with its cushion law replaced by Han's with this shot's measured constants (the
// medians of the contacts' inverted e and mu), for the strike fit: a cushion law far from the
// data's would make the fit trade the strike's spin for the rebounds it cannot give
Model cushionsAsMeasured(const Model& model, const ShotEmpirics& s) {
  std::vector<double> e, mu;
  for (const MeasuredCushionContact& k : s.cushions) {
    if (std::isfinite(k.e)) e.push_back(k.e);
    if (std::isfinite(k.mu) && !k.muLower) mu.push_back(k.mu);
  }
  if (e.empty()) return model;
  Model out = model;
  std::erase_if(out.laws, [](const ActiveLaw& a) { return a.law->kind == LawKind::CushionImpact; });
  ActiveLaw rail = activate("rail_constant");
  rail.params = {median(e), mu.empty() ? rail.params[1] : std::clamp(median(mu), 0.0, 1.0)};
  out.laws.push_back(rail);
  return out;
}
// the scene's strike as the start of the spin chain: the state right after it, and the clock
// offset that aligns the struck ball's first free run with its simulation
InitialFit sceneStrike(const FitCase& c, const Strike& strike, double sigma, const std::vector<Event>& events) {
  InitialFit f;
  f.state = c.before;
  applyStrike(c.model, strike, f.state, "shot");
  const Simulation shot = simulateStruck(c.model, f.state, strike.ball);
  const StrikeEstimate est = estimateStrike(c.measured, c.before.ids, sigma, &c.before);
  const double guess = est.found ? est.t : 0.0;
  const double end = firstRunEnd(events, strike.ball, guess, 0.5);
  f.timeOffset = alignTime(c.model, shot, c.measured, strike.ball, guess, std::max(end - guess, 0.1));
  f.ok = true;
  f.ball = strike.ball;
  return f;
}
}  // namespace

ShotEmpirics measureShot(const FitCase& c, const EmpiricalTuning& tu, const Strike* strike, bool fitStrike) {
  ShotEmpirics out;
  out.name = c.name;
  const Measurement& m = c.measured;
  const std::vector<std::string>& ids = c.before.ids;
  // the noise floor (at least the 1 mm rounding of a tracker: 0.29 mm per axis)
  out.sigma = std::max(estimateNoise(m).sigma, 0.001 / std::sqrt(12.0));
  std::vector<empirical::CornerSide> corners;
  const std::vector<Event> events = empirical::locateCushionContacts(m, ids, detectEvents(m, c.model, ids, out.sigma),
                                                                     c.model, out.sigma, tu, &corners);

  // the cloth the contact sides slide on: one for the shot (EmpiricalTuning::clothScale), the
  // scale whose sides' summed residual over every cushion contact read at all scales is least
  EmpiricalTuning tuc = tu;
  if (!(tu.clothScale > 0.0)) {
    const double scales[] = {1.0, 0.6, 1.6, 2.0, 2.4};
    std::vector<std::vector<double>> rss(std::size(scales));  // [scale][cushion event]
    std::vector<bool> all(events.size(), true);
    for (size_t j = 0; j < std::size(scales); ++j) {
      tuc.clothScale = scales[j];
      rss[j].assign(events.size(), 0.0);
      for (size_t i = 0; i < events.size(); ++i) {
        const Track* tr = events[i].type == EventType::BallCushion ? m.find(ids[size_t(events[i].ball)]) : nullptr;
        if (!tr) {
          all[i] = false;
          continue;
        }
        const MeasuredCushionContact k =
            empirical::measureCushionContact(*tr, events[i], events, c.model, out.sigma, tuc, corners[i], false);
        if (!k.in.ok || !k.out.ok) all[i] = false;
        rss[j][i] = (corners[i].in.ok ? 0.0 : k.in.rss) + (corners[i].out.ok ? 0.0 : k.out.rss);
      }
    }
    const double s2 = std::max(out.sigma, 1e-4) * std::max(out.sigma, 1e-4);
    double best = INFINITY;
    for (size_t j = 0; j < std::size(scales); ++j) {
      double total = scales[j] == 1.0 ? 0.0 : tu.clothScalePenalty * s2;
      for (size_t i = 0; i < events.size(); ++i)
        if (all[i]) total += rss[j][i];
      if (total < best) best = total, tuc.clothScale = scales[j];
    }
  }
  out.clothScale = tuc.clothScale;

  // contacts
  for (size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    if (e.type == EventType::BallCushion) {
      if (const Track* tr = m.find(ids[size_t(e.ball)])) {
        MeasuredCushionContact k = empirical::measureCushionContact(*tr, e, events, c.model, out.sigma, tuc, corners[i]);
        k.shot = c.name;
        out.cushions.push_back(k);
      }
    } else if (e.type == EventType::BallBall) {
      BallContact k = empirical::measureBallContact(m, e, events, ids, c.model, out.sigma, tuc);
      k.shot = c.name;
      out.balls.push_back(k);
    }
  }
  // the incoming spins (empirical_spin.cpp): the scene's strike carried along the contacts, or
  // on request the strike fitted as `carom compare --fit-initial` fits it, with the cushions held
  // to what this shot's contacts say
  // (the spins coast between contacts on the cloth the sides were read on)
  Model cloth = c.model;
  cloth.params.mu_cloth *= out.clothScale;
  if (strike) {
    empirical::carryStrikeSpin(cloth, sceneStrike(c, *strike, out.sigma, events), tu, out);
    out.spinSource = SpinSource::SceneStrike;
  } else if (fitStrike) {
    for (int pass = 0; pass < tu.strikePasses; ++pass) {
      InitialFitOptions fo = tu.strikeFit;
      fo.holdFirstRun = true;
      const InitialFit fit = fitInitialState(cushionsAsMeasured(c.model, out), c.before, m, fo);
      if (!fit.ok) break;
      empirical::carryStrikeSpin(cloth, fit, tu, out);
      out.spinSource = SpinSource::FittedStrike;
    }
  }
  // free motion of every ball
  for (size_t b = 0; b < ids.size(); ++b)
    if (const Track* tr = m.find(ids[b]))
      empirical::measureFreeMotion(*tr, int(b), events, c.model, out.sigma, tu, out);
  return out;
}

EmpiricalResult analyseEmpirics(const std::vector<FitCase>& cases, const EmpiricalOptions& opt) {
  EmpiricalResult r;
  if (cases.empty()) return r;
  r.preset = cases.front().model.physicsPreset;
  r.shots.resize(cases.size());
  // shots are independent: `threads` workers take them in turn (each result has its fixed slot,
  // so the output does not depend on which worker ran what)
  std::atomic<size_t> next{0};
  std::exception_ptr failure;
  std::mutex failureLock;
  auto work = [&] {
    for (size_t i = next++; i < cases.size(); i = next++) {
      try {
        const Strike* strike = i < opt.strikes.size() && opt.strikes[i] ? &*opt.strikes[i] : nullptr;
        r.shots[i] = measureShot(cases[i], opt.tuning, strike, opt.fitStrike);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failureLock);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::max(opt.threads, 1); ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  r.field = motionField(r.shots, cases.front().model, opt.tuning);
  if (opt.fitLaws) {
    r.laws = fitEmpiricalLaws(r.shots, cases.front().model, opt.tuning);
    r.lawsFitted = true;
    r.check = checkEmpiricalPhysics(cases, opt.strikes, r);
  }
  return r;
}

}  // namespace carom
