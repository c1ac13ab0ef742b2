#include "carom/diagnose/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "carom/core/error.h"
#include "carom/core/format.h"
#include "carom/core/units.h"
#include "carom/diagnose/align.h"
#include "carom/diagnose/detect_events.h"
#include "carom/diagnose/noise.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/motion.h"

namespace carom {
namespace {

bool involves(const Event& e, int b) { return e.ball == b || (e.type == EventType::BallBall && e.other == b); }
bool isImpact(const Event& e) { return e.type == EventType::BallBall || e.type == EventType::BallCushion; }

// labels for a list of events, with per-ball cushion ordinals and repeated-contact counts
std::vector<std::string> eventLabels(const std::vector<Event>& evs, const std::vector<std::string>& ids) {
  std::vector<std::string> out;
  std::vector<int> cushions(ids.size(), 0);
  std::vector<std::vector<int>> contacts(ids.size(), std::vector<int>(ids.size(), 0));
  for (const Event& e : evs) {
    if (e.type == EventType::BallCushion) {
      const int k = ++cushions[size_t(e.ball)];
      out.push_back(ordinal(k) + " cushion of " + ids[size_t(e.ball)] + " (" + cushionName(e.cushion) + ")");
    } else if (e.type == EventType::BallBall) {
      const int k = ++contacts[size_t(std::min(e.ball, e.other))][size_t(std::max(e.ball, e.other))];
      out.push_back(ids[size_t(e.ball)] + " hits " + ids[size_t(e.other)] +
                    (k > 1 ? " (" + ordinal(k) + " time)" : ""));
    } else if (e.type == EventType::Strike) {
      out.push_back("strike of " + ids[size_t(std::max(e.ball, 0))]);
    } else {
      out.push_back(std::string(eventTypeName(e.type)) + " of " + ids[size_t(std::max(e.ball, 0))]);
    }
  }
  return out;
}

// the simulated centre of `ball` at measurement time t
Vec2 simAt(const Model& model, const Simulation& shot, int ball, double t, double offset) {
  return shot.stateAt(model, ball, t - offset).p;
}

// mean velocity of the simulation over [t0, t1] (measurement clock)
Vec2 simVelocity(const Model& model, const Simulation& shot, int ball, double t0, double t1, double offset) {
  return (simAt(model, shot, ball, t1, offset) - simAt(model, shot, ball, t0, offset)) / (t1 - t0);
}

double signedAngle(const Vec2& from, const Vec2& to) {
  return std::atan2(from.x() * to.y() - from.y() * to.x(), from.dot(to)) * kDegPerRad;
}
}  // namespace

std::string ordinal(int n) {
  const int t = n % 100;
  const char* suf = (t >= 11 && t <= 13) ? "th" : n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
  return std::to_string(n) + suf;
}

SampleSet flattenSamples(const Measurement& m, const std::vector<std::string>& ids, double tMax) {
  SampleSet s;
  s.begin.assign(ids.size() + 1, 0);
  for (size_t b = 0; b < ids.size(); ++b) {
    s.begin[b] = s.t.size();
    const Track* tr = m.find(ids[b]);
    if (!tr) continue;
    for (const TrackSample& x : tr->samples) {
      if (x.t > tMax) break;
      s.ball.push_back(int(b));
      s.t.push_back(x.t);
      s.p.push_back(x.p);
    }
  }
  s.begin[ids.size()] = s.t.size();
  return s;
}

void positionResiduals(const Model& model, const Simulation& shot, const SampleSet& s, double timeOffset,
                       Eigen::VectorXd& r, const std::vector<double>& ballWeight) {
  r.resize(Eigen::Index(2 * s.t.size()));
  const size_t nb = s.begin.size() - 1;
  for (size_t b = 0; b < nb; ++b) {
    const auto& path = shot.paths[b];
    const double w = ballWeight.empty() ? 1.0 : ballWeight[b];
    size_t k = 0;
    for (size_t i = s.begin[b]; i < s.begin[b + 1]; ++i) {
      const double tau = s.t[i] - timeOffset;
      while (k + 1 < path.size() && path[k + 1].t0 <= tau) ++k;
      const Segment& seg = path[k];
      // the general evolver's shots carry dense output: its segments are not closed-form pieces
      const Vec2 p = !shot.knots.empty() ? shot.stateAt(model, int(b), tau).p
          : tau <= seg.t0                ? seg.s.p
                                         : advance(model, seg.s, tau - seg.t0).p;
      r[Eigen::Index(2 * i)] = w * (p.x() - s.p[i].x());
      r[Eigen::Index(2 * i + 1)] = w * (p.y() - s.p[i].y());
    }
  }
}

void infeasibleResiduals(const Model& model, Eigen::Index n, double excess, Eigen::VectorXd& r) {
  r.setConstant(n, (model.table.length + model.table.width) * (1.0 + excess));
}

Comparison compareShot(const Model& model, const Simulation& shot, const Measurement& m, const CompareOptions& opt) {
  Comparison c;
  c.ids = shot.ids;
  c.timeOffset = opt.timeOffset;
  const double off = opt.timeOffset;
  const int nb = int(shot.ids.size());
  auto indexOf = [&](const std::string& id) {
    for (int i = 0; i < nb; ++i)
      if (shot.ids[size_t(i)] == id) return i;
    return -1;
  };

  // noise floor and threshold
  const NoiseEstimate noise = estimateNoise(m);
  c.noiseFloor = noise.rms;
  c.noiseSigma = noise.sigma;
  c.threshold = std::max(opt.divergenceFactor * c.noiseFloor, opt.minThreshold);

  // errors per ball
  double sse = 0.0;
  for (const Track& tr : m.tracks) {
    const int b = indexOf(tr.ball);
    if (b < 0 || tr.empty()) continue;
    BallErrors be;
    be.ball = tr.ball;
    be.noise = estimateNoise(tr).rms;
    double s2 = 0.0;
    for (const TrackSample& s : tr.samples) {
      const Vec2 p = simAt(model, shot, b, s.t, off);
      const double e = (p - s.p).norm();
      be.t.push_back(s.t);
      be.err.push_back(e);
      be.sim.push_back(p);
      s2 += e * e;
      if (e > be.max) be.max = e, be.maxAt = s.t;
    }
    be.samples = int(tr.samples.size());
    be.rmse = std::sqrt(s2 / be.samples);
    be.restError = (shot.final.balls[size_t(b)].p - tr.samples.back().p).norm();
    sse += s2;
    c.samples += be.samples;
    c.balls.push_back(std::move(be));
  }
  c.rmse = c.samples > 0 ? std::sqrt(sse / c.samples) : 0.0;

  // cue ball: the scene's strike ball, else the first mover in the data
  c.cueBall = opt.cueBall;
  for (const Event& e : shot.events)
    if (c.cueBall < 0 && e.type == EventType::Strike) c.cueBall = e.ball;
  if (c.cueBall < 0) {
    StrikeEstimate st = estimateStrike(m, shot.ids, noise.sigma);
    c.cueBall = st.found ? st.ball : 0;
  }

  // measured events and their simulated partners
  c.measuredEvents = detectEvents(m, model, shot.ids, noise.sigma);
  std::vector<Event> simEvents;
  for (const Event& e : shot.events)
    if (isImpact(e)) simEvents.push_back(e);
  const auto mLabels = eventLabels(c.measuredEvents, shot.ids);
  const auto sLabels = eventLabels(simEvents, shot.ids);
  struct Cand {
    size_t i, j;
    double dt;
  };
  std::vector<Cand> cands;
  for (size_t i = 0; i < c.measuredEvents.size(); ++i)
    for (size_t j = 0; j < simEvents.size(); ++j) {
      const Event& a = c.measuredEvents[i];
      const Event& b = simEvents[j];
      if (a.type != b.type) continue;
      if (a.type == EventType::BallCushion && (a.ball != b.ball || a.cushion != b.cushion)) continue;
      if (a.type == EventType::BallBall &&
          !((a.ball == b.ball && a.other == b.other) || (a.ball == b.other && a.other == b.ball)))
        continue;
      const double dt = b.t + off - a.t;
      if (std::abs(dt) <= opt.matchWindow) cands.push_back({i, j, dt});
    }
  std::sort(cands.begin(), cands.end(), [](const Cand& x, const Cand& y) { return std::abs(x.dt) < std::abs(y.dt); });
  std::vector<int> mOf(simEvents.size(), -1), sOf(c.measuredEvents.size(), -1);
  for (const Cand& k : cands)
    if (sOf[k.i] < 0 && mOf[k.j] < 0) sOf[k.i] = int(k.j), mOf[k.j] = int(k.i);
  for (size_t i = 0; i < c.measuredEvents.size(); ++i) {
    EventMatch em;
    em.measured = c.measuredEvents[i];
    em.label = mLabels[i];
    if (sOf[i] >= 0) {
      const Event& s = simEvents[size_t(sOf[i])];
      em.simulated = s;
      em.label = sLabels[size_t(sOf[i])];
      em.dt = s.t + off - em.measured->t;
      em.dPos = (s.p - em.measured->p).norm();
      if (s.type == EventType::BallCushion) em.dDiamond = s.diamond - em.measured->diamond;
    }
    c.events.push_back(em);
  }
  for (size_t j = 0; j < simEvents.size(); ++j)
    if (mOf[j] < 0) {
      EventMatch em;
      em.simulated = simEvents[j];
      em.label = sLabels[j];
      c.events.push_back(em);
    }
  auto eventTime = [&](const EventMatch& e) { return e.measured ? e.measured->t : e.simulated->t + off; };
  std::stable_sort(c.events.begin(), c.events.end(),
                   [&](const EventMatch& a, const EventMatch& b) { return eventTime(a) < eventTime(b); });

  // outgoing motion after each event, measured vs simulated
  auto nextEventOf = [&](int b, double t) {
    double tn = INFINITY;
    for (const EventMatch& e : c.events) {
      const Event& ev = e.measured ? *e.measured : *e.simulated;
      const double te = eventTime(e);
      if (te > t + 1e-6 && involves(ev, b)) tn = std::min(tn, te);
    }
    return tn;
  };
  auto outgoing = [&](int b, double tMeas, double tSim, Vec2& vm, Vec2& vs) {
    const Track* tr = m.find(shot.ids[size_t(b)]);
    if (!tr) return false;
    const double span = std::min(0.15, nextEventOf(b, tMeas) - tMeas - 0.01);
    if (span < 0.02) return false;
    if (!trackVelocity(*tr, tMeas + 0.005, tMeas + span, vm)) return false;
    vs = simVelocity(model, shot, b, tSim + 0.005, tSim + span, off);
    return vm.norm() > 1e-3 && vs.norm() > 1e-3;
  };
  for (EventMatch& e : c.events) {
    if (!e.measured || !e.simulated) continue;
    Vec2 vm, vs;
    const int b = e.measured->type == EventType::BallBall ? e.simulated->other : e.simulated->ball;
    if (!outgoing(e.simulated->ball, e.measured->t, e.simulated->t + off, vm, vs)) {
      if (e.measured->type != EventType::BallBall || !outgoing(b, e.measured->t, e.simulated->t + off, vm, vs))
        continue;
    }
    if (e.measured->type == EventType::BallCushion) {
      const Vec2 in = -cushionNormal(e.measured->cushion);
      const double am = std::abs(signedAngle(in, vm)), as = std::abs(signedAngle(in, vs));
      e.angleErrorDeg = as - am;
    } else {
      e.angleErrorDeg = signedAngle(vm, vs);
    }
    e.speedRatio = vs.norm() / vm.norm();
  }

  // segments between each ball's simulated impacts
  for (const BallErrors& be : c.balls) {
    const int b = indexOf(be.ball);
    std::vector<std::pair<double, std::string>> cuts;
    cuts.push_back({be.t.front(), b == c.cueBall ? "start" : "start"});
    if (b == c.cueBall && off > be.t.front() && off < be.t.back()) cuts.push_back({off, "strike"});
    for (size_t j = 0; j < simEvents.size(); ++j)
      if (involves(simEvents[j], b)) {
        const double t = simEvents[j].t + off;
        if (t > cuts.back().first && t < be.t.back()) cuts.push_back({t, sLabels[j]});
      }
    cuts.push_back({be.t.back() + 1e-9, "end"});
    for (size_t k = 0; k + 1 < cuts.size(); ++k) {
      SegmentErrors sg;
      sg.ball = b;
      sg.t0 = cuts[k].first;
      sg.t1 = cuts[k + 1].first;
      sg.from = cuts[k].second;
      sg.to = cuts[k + 1].second;
      double s2 = 0.0;
      for (size_t i = 0; i < be.t.size(); ++i)
        if (be.t[i] >= sg.t0 && be.t[i] < sg.t1) s2 += be.err[i] * be.err[i], ++sg.samples;
      sg.rmse = sg.samples ? std::sqrt(s2 / sg.samples) : 0.0;
      c.segments.push_back(sg);
    }
  }

  // first divergence
  struct Hit {
    double t, tOk;
    int ball;
  };
  std::optional<Hit> first;
  for (const BallErrors& be : c.balls) {
    const int b = indexOf(be.ball);
    const size_t n = be.err.size();
    std::vector<double> run(n);
    for (size_t i = 0; i < n; ++i) {
      double s2 = 0.0;
      int k = 0;
      for (size_t j = i >= 2 ? i - 2 : 0; j <= i; ++j) s2 += be.err[j] * be.err[j], ++k;
      run[i] = std::sqrt(s2 / k);
    }
    for (size_t i = 0; i < n; ++i) {
      bool above = true;
      for (size_t j = i; j < std::min(n, i + 3); ++j) above = above && run[j] > c.threshold;
      if (!above) continue;
      // the last time this ball was still within 1.5 noise floors (or the threshold, whichever is less)
      const double ok = std::min(c.threshold, std::max(1.5 * c.noiseFloor, 0.5 * c.threshold));
      double tOk = be.t.front();
      for (size_t j = i + 1; j-- > 0;)
        if (be.err[j] <= ok) {
          tOk = be.t[j];
          break;
        }
      if (!first || be.t[i] < first->t) first = Hit{be.t[i], tOk, b};
      break;
    }
  }
  if (first) {
    Divergence d;
    d.t = first->t;
    d.ball = first->ball;
    const std::string& id = shot.ids[size_t(d.ball)];
    // candidate events of that ball: strike (cue ball) and every impact involving it
    double spacing = 0.02;
    for (const BallErrors& be : c.balls)
      if (indexOf(be.ball) == d.ball && be.t.size() > 1)
        spacing = (be.t.back() - be.t.front()) / double(be.t.size() - 1);
    const double limit = first->tOk + 2.0 * spacing;
    int pick = -2;  // -1: strike
    double pickT = -INFINITY;
    if (d.ball == c.cueBall) pick = -1, pickT = off;
    int firstOfBall = -2;
    for (size_t k = 0; k < c.events.size(); ++k) {
      const EventMatch& e = c.events[k];
      const Event& ev = e.measured ? *e.measured : *e.simulated;
      if (!involves(ev, d.ball) && !(e.simulated && involves(*e.simulated, d.ball))) continue;
      const double te = eventTime(e);
      if (firstOfBall == -2) firstOfBall = int(k);
      if (te <= limit && te >= pickT) pick = int(k), pickT = te;
    }
    if (pick == -2) pick = firstOfBall, pickT = pick >= 0 ? eventTime(c.events[size_t(pick)]) : off;
    d.match = pick;
    d.eventTime = pickT;
    d.event = pick == -1 ? "strike of " + id : c.events[size_t(pick)].label;
    // what differs right after that event
    std::string after;
    Vec2 vm, vs;
    const double tSim =
        pick >= 0 && c.events[size_t(pick)].simulated ? c.events[size_t(pick)].simulated->t + off : pickT;
    const bool haveMotion = outgoing(d.ball, pickT, tSim, vm, vs);
    if (pick >= 0 && !c.events[size_t(pick)].simulated) {
      after = "; the simulated shot has no such event";
    } else if (pick >= 0 && !c.events[size_t(pick)].measured) {
      after = "; the measured ball shows no such event";
    } else if (haveMotion) {
      const EventMatch* e = pick >= 0 ? &c.events[size_t(pick)] : nullptr;
      double ang;
      std::string what;
      if (e && e->measured->type == EventType::BallCushion && e->measured->ball == d.ball) {
        const Vec2 in = -cushionNormal(e->measured->cushion);
        ang = std::abs(signedAngle(in, vs)) - std::abs(signedAngle(in, vm));
        what = "the rebound is " + fmt("%.1f", std::abs(ang)) + " deg too " + (ang > 0 ? "wide" : "narrow");
      } else {
        ang = signedAngle(vm, vs);
        what = id + " leaves " + fmt("%.1f", std::abs(ang)) + " deg " + (ang > 0 ? "counter-clockwise" : "clockwise") +
            " of the measured direction";
      }
      const double ratio = vs.norm() / vm.norm();
      if (std::abs(ratio - 1.0) >= 0.05)
        what += " and " + fmt("%.0f", std::abs(ratio - 1.0) * 100.0) + " % too " + (ratio > 1.0 ? "fast" : "slow");
      after = "; from there " + what;
    }
    if (pick == -1)
      d.sentence = "the model leaves the data right after the strike of " + id + " at t = " + fmt("%.2f", pickT) +
          " s" + after + " (the error passes " + fmt("%.1f", c.threshold * 1e3) + " mm at t = " + fmt("%.2f", d.t) +
          " s)";
    else
      d.sentence = "the model follows the data until the " + d.event + " at t = " + fmt("%.2f", pickT) + " s" + after +
          " (the error of " + id + " passes " + fmt("%.1f", c.threshold * 1e3) + " mm at t = " + fmt("%.2f", d.t) +
          " s)";
    c.firstDivergence = d;
  }

  // three-cushion readings, measured and simulated
  Simulation measuredShot;
  measuredShot.ids = shot.ids;
  measuredShot.events = c.measuredEvents;
  c.measuredReading = readThreeCushion(model, measuredShot, c.cueBall);
  c.simulatedReading = readThreeCushion(model, shot, c.cueBall);
  c.sequenceMatches = c.measuredReading.cushionSequence() == c.simulatedReading.cushionSequence();

  // summary
  const std::string cue = shot.ids[size_t(c.cueBall)];
  auto seq = [](const ThreeCushionReading& r) {
    return r.cushions.empty() ? std::string("none") : r.cushionSequence();
  };
  c.summary = "Position RMSE " + fmt("%.1f", c.rmse * 1e3) + " mm over " + std::to_string(c.balls.size()) + " balls (" +
      std::to_string(c.samples) + " samples); noise floor " + fmt("%.2f", c.noiseFloor * 1e3) + " mm. Cue ball " + cue +
      ": measured cushions " + seq(c.measuredReading) + (c.measuredReading.scored ? " (point)" : " (no point)") +
      ", simulated " + seq(c.simulatedReading) + (c.simulatedReading.scored ? " (point)" : " (no point)") + ". " +
      (c.firstDivergence ? std::string(1, char(std::toupper(c.firstDivergence->sentence[0]))) +
               c.firstDivergence->sentence.substr(1) + "."
                         : "The model stays within " + fmt("%.1f", c.threshold * 1e3) +
               " mm of the data (the divergence threshold) to the end.");
  return c;
}

}  // namespace carom

namespace carom {

CompareRun compareScene(const Scene& sc, const Measurement& m, const CompareRunOptions& opt) {
  CompareRun run;
  const NoiseEstimate noise = estimateNoise(m);
  const StrikeEstimate strike = estimateStrike(m, sc.initial.ids, noise.sigma, &sc.initial);

  // the scene's own state after its strike (or as given), aligned in time
  State s0 = sc.struck();
  bool anyMotion = false;
  for (const BallState& b : s0.balls) anyMotion = anyMotion || b.v.norm() > 0.0 || b.w.norm() > 0.0;
  int struck = sc.strike ? sc.strike->ball : (anyMotion ? sc.cueBall : -1);
  Simulation shot0 = simulateStruck(sc.model, s0, struck);
  double off0 = opt.timeOffset ? *opt.timeOffset : (strike.found ? strike.t : m.t0());
  const int moving = struck >= 0 ? struck : (strike.found ? strike.ball : -1);
  if (!opt.timeOffset && anyMotion && moving >= 0) {
    // over the struck ball's first free run only: an error at its first event is the physics
    // under test and must not shift the strike
    const std::vector<Event> evs = detectEvents(m, sc.model, sc.initial.ids, noise.sigma);
    const double window = std::max(firstRunEnd(evs, moving, off0, 0.5) - off0, 0.05);
    off0 = alignTime(sc.model, shot0, m, moving, off0, window);
  }
  CompareOptions co = opt.compare;
  co.timeOffset = off0;
  if (co.cueBall < 0) co.cueBall = struck >= 0 ? struck : (strike.found ? strike.ball : -1);
  run.initial = s0;
  run.shot = std::move(shot0);
  run.comparison = compareShot(sc.model, run.shot, m, co);
  run.rmseScene = run.comparison.rmse;
  if (!opt.fitInitial) return run;

  // the strike that best explains the data
  InitialFitOptions fo = opt.fit;
  if (opt.timeOffset) fo.timeOffset = *opt.timeOffset;
  // a comparison must blame the right event: where the model explains the first free run, the
  // strike that run demands is kept (fits and diagnoses take the whole-shot optimum instead)
  fo.holdFirstRun = true;
  run.fit = fitInitialState(sc.model, sc.initial, m, fo);
  if (!run.fit->ok) return run;
  Simulation shot = simulateStruck(sc.model, run.fit->state, run.fit->ball);
  CompareOptions cf = opt.compare;
  cf.timeOffset = run.fit->timeOffset;
  if (cf.cueBall < 0) cf.cueBall = run.fit->ball;
  Comparison c = compareShot(sc.model, shot, m, cf);
  // a scene that already explains the data better keeps its own state
  if (anyMotion && run.comparison.rmse <= c.rmse) return run;
  run.initial = run.fit->state;
  run.shot = std::move(shot);
  run.comparison = std::move(c);
  run.usedFit = true;
  return run;
}

namespace {
// a scene with no strike and no moving ball simulates balls at rest
bool sceneMoves(const Scene& sc) {
  if (sc.strike) return true;
  for (const BallState& b : sc.initial.balls)
    if (b.v.norm() > 0.0 || b.w.norm() > 0.0) return true;
  return false;
}
}  // namespace

void checkSceneMoves(const Scene& scene, const Measurement& m, bool fitInitial) {
  if (fitInitial || sceneMoves(scene)) return;
  const StrikeEstimate st = estimateStrike(m, scene.initial.ids, estimateNoise(m).sigma);
  if (st.found)
    throw InputError(scene.source,
                     "no \"shot\" and no moving ball, so the simulation is balls at rest while the "
                     "measurement shows a strike: use --fit-initial to estimate the strike from the data, "
                     "or give the scene a \"shot\"");
}

}  // namespace carom
