// The empirical analysis of one shot and of a set of shots (empirical.h): stage calls only.
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "carom/diagnose/detect_events.h"
#include "carom/diagnose/empirical.h"
#include "carom/diagnose/noise.h"
#include "diagnose/empirical_common.h"

namespace carom {

ShotEmpirics measureShot(const FitCase& c, const EmpiricalTuning& tu) {
  ShotEmpirics out;
  out.name = c.name;
  const Measurement& m = c.measured;
  const std::vector<std::string>& ids = c.before.ids;
  // the noise floor (at least the 1 mm rounding of a tracker: 0.29 mm per axis)
  out.sigma = std::max(estimateNoise(m).sigma, 0.001 / std::sqrt(12.0));
  const std::vector<Event> events = detectEvents(m, c.model, ids, out.sigma);

  // contacts
  for (const Event& e : events) {
    if (e.type == EventType::BallCushion) {
      if (const Track* tr = m.find(ids[size_t(e.ball)])) {
        CushionContact k = empirical::measureCushionContact(*tr, e, events, c.model, out.sigma, tu);
        k.shot = c.name;
        out.cushions.push_back(k);
      }
    } else if (e.type == EventType::BallBall) {
      BallContact k = empirical::measureBallContact(m, e, events, ids, c.model, out.sigma, tu);
      k.shot = c.name;
      out.balls.push_back(k);
    }
  }
  // free motion of every ball
  for (size_t b = 0; b < ids.size(); ++b)
    if (const Track* tr = m.find(ids[b])) empirical::measureFreeMotion(*tr, int(b), events, c.model, out.sigma, tu, out);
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
        r.shots[i] = measureShot(cases[i], opt.tuning);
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
    r.laws = fitEmpiricalLaws(r.shots, cases.front().model);
    r.lawsFitted = true;
  }
  return r;
}

}  // namespace carom
