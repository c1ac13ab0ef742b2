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

namespace {
// The tuning of the comparison, in one place.
struct CompareTuning {
  // outgoing motion after an event: the mean velocity from this long after it (the contact
  // itself and a frame of tracking lag are not the outgoing line), s ...
  double outStart = 0.005;
  // ... over at most this long (the slide-to-roll bend grows after it), ending this long before
  // the ball's next event, and not at all when less than outMinSpan is left, s
  double outMaxSpan = 0.15, outGap = 0.01, outMinSpan = 0.02;
  // a direction needs a moving ball: both speeds above this, m/s
  double outMinSpeed = 1e-3;
  // an event counts as the ball's next one only this long after the current one, s (the same
  // event read twice, on the measurement clock and on the simulated one shifted by the offset)
  double nextEventGap = 1e-6;
  // the last segment of a ball ends just after its last sample, so that sample is counted, s
  double endSlack = 1e-9;
  // divergence: the running RMS over this many samples stays above the threshold for as many
  // in a row (one noisy sample is not a divergence, three in a row are)
  int runSamples = 3;
  // the error is "still within the noise" up to this many noise floors, at least this share of
  // the threshold, at most the threshold (compare.h)
  double okFloors = 1.5, okThresholdShare = 0.5;
  // an event is blamed up to this many sample spacings after the error was last within the
  // noise (the error needs a sample or two to show), and a ball with one sample is taken as
  // sampled at this spacing, s
  double blameSpacings = 2.0, defaultSpacing = 0.02;
  // the sentence names a speed error when the speeds differ by at least this share
  double speedShare = 0.05;
  // a scene's own strike is aligned in time on the struck ball's first free run, at most this
  // long and at least this long, s (compareScene; alignTime)
  double alignCap = 0.5, alignMinWindow = 0.05;
};
constexpr CompareTuning kTune;

// index of ball `id` in the shot, -1 when the shot has no such ball
int indexOf(const Simulation& shot, const std::string& id) {
  for (int i = 0; i < int(shot.ids.size()); ++i)
    if (shot.ids[size_t(i)] == id) return i;
  return -1;
}

// measurement time of a matched event (the measured one's, else the simulated one's)
double eventTime(const EventMatch& e, double off) { return e.measured ? e.measured->t : e.simulated->t + off; }

// Errors per ball: every measured sample against the simulated centre at that time, each ball's
// RMSE, largest error and rest error, and the RMSE over every sample of every ball.
void ballErrors(const Model& model, const Simulation& shot, const Measurement& m, Comparison& c) {
  const double off = c.timeOffset;
  double sse = 0.0;
  for (const Track& tr : m.tracks) {
    const int b = indexOf(shot, tr.ball);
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
}

// the cue ball: the one asked for, else the scene's strike ball, else the first mover in the data
int cueBallOf(const Simulation& shot, const Measurement& m, const CompareOptions& opt, double sigma) {
  int cue = opt.cueBall;
  for (const Event& e : shot.events)
    if (cue < 0 && e.type == EventType::Strike) cue = e.ball;
  if (cue < 0) {
    StrikeEstimate st = estimateStrike(m, shot.ids, sigma);
    cue = st.found ? st.ball : 0;
  }
  return cue;
}

// The simulated impacts and their labels (segments are cut at them).
struct SimulatedImpacts {
  std::vector<Event> events;
  std::vector<std::string> labels;
};

// Event matching: the events detected in the data and the simulated impacts paired greedily by
// time difference (same type, same ball and cushion or the same pair of balls, within
// matchWindow), the unmatched of either side kept, all in time order. A matched pair takes the
// simulated event's label (its ordinals count what the model did).
SimulatedImpacts matchEvents(const Model& model, const Simulation& shot, const Measurement& m,
                             const CompareOptions& opt, Comparison& c) {
  const double off = c.timeOffset;
  c.measuredEvents = detectEvents(m, model, shot.ids, c.noiseSigma);
  SimulatedImpacts sim;
  std::vector<Event>& simEvents = sim.events;
  for (const Event& e : shot.events)
    if (isImpact(e)) simEvents.push_back(e);
  const auto mLabels = eventLabels(c.measuredEvents, shot.ids);
  sim.labels = eventLabels(simEvents, shot.ids);
  const std::vector<std::string>& sLabels = sim.labels;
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
  std::stable_sort(c.events.begin(), c.events.end(),
                   [&](const EventMatch& a, const EventMatch& b) { return eventTime(a, off) < eventTime(b, off); });
  return sim;
}

// The outgoing motion of one ball after an event, measured and simulated: mean velocities over
// the same stretch of measurement time after the event (measured from tMeas, simulated from
// tSim), short of the ball's next matched event.
struct Outgoing {
  const Model& model;
  const Simulation& shot;
  const Measurement& m;
  const Comparison& c;

  // the ball's next event after t (measurement clock), INFINITY when none
  double nextEventOf(int b, double t) const {
    double tn = INFINITY;
    for (const EventMatch& e : c.events) {
      const Event& ev = e.measured ? *e.measured : *e.simulated;
      const double te = eventTime(e, c.timeOffset);
      if (te > t + kTune.nextEventGap && involves(ev, b)) tn = std::min(tn, te);
    }
    return tn;
  }
  // false when there is too little track, or either ball hardly moves
  bool operator()(int b, double tMeas, double tSim, Vec2& vm, Vec2& vs) const {
    const Track* tr = m.find(shot.ids[size_t(b)]);
    if (!tr) return false;
    const double span = std::min(kTune.outMaxSpan, nextEventOf(b, tMeas) - tMeas - kTune.outGap);
    if (span < kTune.outMinSpan) return false;
    if (!trackVelocity(*tr, tMeas + kTune.outStart, tMeas + span, vm)) return false;
    vs = simVelocity(model, shot, b, tSim + kTune.outStart, tSim + span, c.timeOffset);
    return vm.norm() > kTune.outMinSpeed && vs.norm() > kTune.outMinSpeed;
  }
};

// Each matched event's outgoing direction and speed error (the struck ball's, or for a ball
// contact the other ball's when the struck one shows no outgoing line).
void outgoingErrors(const Outgoing& outgoing, Comparison& c) {
  const double off = c.timeOffset;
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
}

// Segment errors: each ball's samples cut at its simulated impacts (and the cue ball's strike),
// the RMSE of each piece.
void segmentErrors(const Simulation& shot, const SimulatedImpacts& sim, Comparison& c) {
  const double off = c.timeOffset;
  for (const BallErrors& be : c.balls) {
    const int b = indexOf(shot, be.ball);
    std::vector<std::pair<double, std::string>> cuts;
    cuts.push_back({be.t.front(), "start"});
    if (b == c.cueBall && off > be.t.front() && off < be.t.back()) cuts.push_back({off, "strike"});
    for (size_t j = 0; j < sim.events.size(); ++j)
      if (involves(sim.events[j], b)) {
        const double t = sim.events[j].t + off;
        if (t > cuts.back().first && t < be.t.back()) cuts.push_back({t, sim.labels[j]});
      }
    cuts.push_back({be.t.back() + kTune.endSlack, "end"});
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
}

// where the first ball left the data: the time, the last time it was still within the noise, the ball
struct DivergenceHit {
  double t, tOk;
  int ball;
};

// Divergence, the time: for each ball the first sample from which the running RMS of its error
// over runSamples samples stays above the threshold for runSamples samples; the earliest of all
// balls, with the last time before it that the ball's error was still within the noise.
std::optional<DivergenceHit> firstHit(const Simulation& shot, const Comparison& c) {
  const int w = kTune.runSamples;
  std::optional<DivergenceHit> first;
  for (const BallErrors& be : c.balls) {
    const int b = indexOf(shot, be.ball);
    const size_t n = be.err.size();
    std::vector<double> run(n);
    for (size_t i = 0; i < n; ++i) {
      double s2 = 0.0;
      int k = 0;
      for (size_t j = i >= size_t(w - 1) ? i - size_t(w - 1) : 0; j <= i; ++j) s2 += be.err[j] * be.err[j], ++k;
      run[i] = std::sqrt(s2 / k);
    }
    for (size_t i = 0; i < n; ++i) {
      bool above = true;
      for (size_t j = i; j < std::min(n, i + size_t(w)); ++j) above = above && run[j] > c.threshold;
      if (!above) continue;
      // the last time this ball was still within okFloors noise floors (or the threshold, whichever is less)
      const double ok = std::min(c.threshold, std::max(kTune.okFloors * c.noiseFloor, kTune.okThresholdShare * c.threshold));
      double tOk = be.t.front();
      for (size_t j = i + 1; j-- > 0;)
        if (be.err[j] <= ok) {
          tOk = be.t[j];
          break;
        }
      if (!first || be.t[i] < first->t) first = DivergenceHit{be.t[i], tOk, b};
      break;
    }
  }
  return first;
}

// Divergence, the event blamed: the last event of the ball (its strike, or any impact involving
// it) at or before a couple of sample spacings after the error was last within the noise, else
// the ball's first event; the sentence says how the motion right after it differs.
Divergence blame(const Simulation& shot, const Outgoing& outgoing, const DivergenceHit& hit, const Comparison& c) {
  const double off = c.timeOffset;
  Divergence d;
  d.t = hit.t;
  d.ball = hit.ball;
  const std::string& id = shot.ids[size_t(d.ball)];
  // candidate events of that ball: strike (cue ball) and every impact involving it
  double spacing = kTune.defaultSpacing;
  for (const BallErrors& be : c.balls)
    if (indexOf(shot, be.ball) == d.ball && be.t.size() > 1)
      spacing = (be.t.back() - be.t.front()) / double(be.t.size() - 1);
  const double limit = hit.tOk + kTune.blameSpacings * spacing;
  int pick = -2;  // -1: strike
  double pickT = -INFINITY;
  if (d.ball == c.cueBall) pick = -1, pickT = off;
  int firstOfBall = -2;
  for (size_t k = 0; k < c.events.size(); ++k) {
    const EventMatch& e = c.events[k];
    const Event& ev = e.measured ? *e.measured : *e.simulated;
    if (!involves(ev, d.ball) && !(e.simulated && involves(*e.simulated, d.ball))) continue;
    const double te = eventTime(e, off);
    if (firstOfBall == -2) firstOfBall = int(k);
    if (te <= limit && te >= pickT) pick = int(k), pickT = te;
  }
  if (pick == -2) pick = firstOfBall, pickT = pick >= 0 ? eventTime(c.events[size_t(pick)], off) : off;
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
    if (std::abs(ratio - 1.0) >= kTune.speedShare)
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
  return d;
}

// Summary: the three-cushion readings, measured and simulated, and the paragraph in words (the
// error, the noise floor, both cushion sequences, the divergence).
void summarize(const Model& model, const Simulation& shot, Comparison& c) {
  Simulation measuredShot;
  measuredShot.ids = shot.ids;
  measuredShot.events = c.measuredEvents;
  c.measuredReading = readThreeCushion(model, measuredShot, c.cueBall);
  c.simulatedReading = readThreeCushion(model, shot, c.cueBall);
  c.sequenceMatches = c.measuredReading.cushionSequence() == c.simulatedReading.cushionSequence();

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
}
}  // namespace

// The stages in order: the noise floor and threshold, errors per ball, the cue ball, event
// matching, the outgoing errors at each matched event, segment errors, the first divergence and
// the summary.
Comparison compareShot(const Model& model, const Simulation& shot, const Measurement& m, const CompareOptions& opt) {
  Comparison c;
  c.ids = shot.ids;
  c.timeOffset = opt.timeOffset;
  const NoiseEstimate noise = estimateNoise(m);
  c.noiseFloor = noise.rms;
  c.noiseSigma = noise.sigma;
  c.threshold = std::max(opt.divergenceFactor * c.noiseFloor, opt.minThreshold);
  ballErrors(model, shot, m, c);
  c.cueBall = cueBallOf(shot, m, opt, noise.sigma);
  const SimulatedImpacts sim = matchEvents(model, shot, m, opt, c);
  const Outgoing outgoing{model, shot, m, c};
  outgoingErrors(outgoing, c);
  segmentErrors(shot, sim, c);
  if (const std::optional<DivergenceHit> hit = firstHit(shot, c)) c.firstDivergence = blame(shot, outgoing, *hit, c);
  summarize(model, shot, c);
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
    const double window = std::max(firstRunEnd(evs, moving, off0, kTune.alignCap) - off0, kTune.alignMinWindow);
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
