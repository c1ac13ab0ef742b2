// The exact event-driven evolver (docs/conventions.md §4, STYLE §1).
//
// Every ball moves in closed form between events with constant centre acceleration (motion.h),
// so each kind of next event has a closed-form or polynomial time:
//   transition   — phaseDuration (closed form);
//   ball-cushion — the first time the gap to a nose line, a quadratic, goes to zero while
//                  closing;
//   ball-ball    — the first time |d(t)|^2 - (2R)^2, a quartic, goes to zero while closing.
// Roots are isolated on the window in which both segments are valid (roots.h), so equal
// accelerations, parallel rolling and grazing passes need no special cases. The loop takes the
// earliest predicted event, advances only the balls it involves, resolves it, and re-predicts
// only for those balls; every other prediction stays valid because its segments did not change.
// Simultaneous events are resolved one after the other at the same time (a corner double hit,
// a row of touching balls): a contact found already closing at the start of a window is taken
// at once, so no ball ever passes through another or through a cushion.
//
// Failure modes, all counted in State::warnings: the event cap (a chattering contact), the
// time cap (a parameter that stops nothing from moving), non-finite numbers.
#include <algorithm>
#include <cmath>
#include <limits>

#include "carom/core/error.h"
#include "carom/physics/contact.h"
#include "carom/physics/cushion_geometry.h"
#include "carom/physics/evolve.h"
#include "carom/physics/motion.h"
#include "carom/physics/roots.h"
#include "carom/physics/shot_log.h"

namespace carom {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTouch = 1e-12;      // centres this close to 2R count as touching, m
constexpr double kZeroSpeed = 1e-12;  // a normal speed this small between touching balls is zero, m/s

// the current segment of one ball and its cached predictions
struct BallTimeline {
  double t0 = 0.0;
  BallState s;
  Vec2 a = Vec2::Zero();
  double tEnd = kInf;      // end of the phase (transition time)
  double tCushion = kInf;  // next cushion contact
  Cushion cushion = Cushion::Bottom;
};

struct Evolver {
  const Model& model;
  const EvolveOptions& opt;
  Simulation& shot;
  std::vector<BallTimeline> tracks;
  std::vector<double> pairTime;  // n x n, upper triangle used
  int n = 0;
  double now = 0.0;

  double& pair(int i, int j) { return pairTime[size_t(std::min(i, j) * n + std::max(i, j))]; }

  // state of ball i at time t within its current segment
  BallState at(int i, double t) const { return advance(model, tracks[i].s, t - tracks[i].t0); }

  // --- predictions -------------------------------------------------------------------------

  void predictCushion(int i) {
    BallTimeline& tr = tracks[i];
    tr.tCushion = kInf;
    if (tr.s.phase == Phase::Spinning || tr.s.phase == Phase::Stationary) return;
    const double R = model.ball.R;
    const double window = std::min(tr.tEnd - now, opt.maxTime);
    const BallState b = at(i, now);
    for (Cushion c : kCushions) {
      // gap to the nose line: g(t) = D - p.n - (v.n) t - (a.n) t^2 / 2
      const Vec2& nrm = noseNormal(c);
      double coef[3] = {noseGap(model.table, R, c, b.p), -b.v.dot(nrm), -0.5 * tr.a.dot(nrm)};
      if (coef[1] >= 0.0 && coef[2] >= 0.0) continue;  // never closing
      double t = firstDownCrossing(coef, 2, 0.0, std::min(window, tr.tCushion - now));
      if (now + t < tr.tCushion && t <= window) {
        if (coef[0] < -1e-9) ++shot.final.warnings.overlapFixed;
        tr.tCushion = now + t;
        tr.cushion = c;
      }
    }
  }

  void predictPair(int i, int j) {
    double& out = pair(i, j);
    out = kInf;
    const BallTimeline &ti = tracks[i], &tj = tracks[j];
    const bool iStill = ti.s.phase == Phase::Spinning || ti.s.phase == Phase::Stationary;
    const bool jStill = tj.s.phase == Phase::Spinning || tj.s.phase == Phase::Stationary;
    if (iStill && jStill) return;
    const double window = std::min(ti.tEnd, tj.tEnd) - now;
    const BallState bi = at(i, now), bj = at(j, now);
    const Vec2 d = bj.p - bi.p, dv = bj.v - bi.v, da = tj.a - ti.a;
    const double twoR = 2.0 * model.ball.R;
    // cheap rejection: the balls cannot close the gap within the window
    const double dist = d.norm();
    if (std::isfinite(window)) {
      double reach = dv.norm() * window + 0.5 * da.norm() * window * window;
      if (dist - twoR > reach * (1.0 + 1e-12) + 1e-12) return;
    }
    // |d + dv t + da t^2/2|^2 - (2R)^2, a quartic in t
    double c[5] = {d.squaredNorm() - twoR * twoR, 2.0 * d.dot(dv), dv.squaredNorm() + d.dot(da), dv.dot(da),
                   0.25 * da.squaredNorm()};
    // touching with a normal speed at rounding level (after a push the normal speeds are equal):
    // the speed is zero, so that the curvature decides whether the contact goes on (a closing
    // pair is a contact now, an opening one is not) instead of the sign of a rounding error
    if (dist <= twoR + kTouch && std::abs(c[1]) <= 2.0 * dist * kZeroSpeed) c[1] = 0.0;
    double horizon = std::isfinite(window) ? window : opt.maxTime;
    double t = firstDownCrossing(c, 4, 0.0, horizon);
    if (t <= horizon) {
      if (dist < twoR - 1e-9) ++shot.final.warnings.overlapFixed;
      out = now + t;
    }
  }

  void repredict(int i) {
    predictCushion(i);
    for (int j = 0; j < n; ++j)
      if (j != i) predictPair(i, j);
  }

  // --- segments and events -----------------------------------------------------------------

  void startSegment(int i, const BallState& b) {
    BallTimeline& tr = tracks[i];
    tr.t0 = now;
    tr.s = b;
    tr.a = centreAcceleration(model, b);
    double dur = phaseDuration(model, b);
    tr.tEnd = now + dur;
    if (opt.recordSegments) recordSegment(shot, i, now, b);
  }

  void log(EventType type, int ball, int other, const Vec2& p, double speed = 0.0, Cushion c = Cushion::Bottom) {
    logEvent(shot, model.table, now, type, ball, other, p, speed, c);
  }

  void resolveTransition(int i) {
    BallState b = at(i, now);
    const EventType type = endPhase(model, b);
    startSegment(i, b);
    log(type, i, -1, b.p);
  }

  void resolveCushion(int i) {
    const Cushion c = tracks[i].cushion;
    BallState b = at(i, now);
    const double vn = resolveCushionContact(model, b, c);
    startSegment(i, b);
    log(EventType::BallCushion, i, -1, b.p, vn, c);
  }

  void resolvePair(int i, int j) {
    BallState bi = at(i, now), bj = at(j, now);
    BallContactOutcome o = resolveBallContact(model, bi, bj, tracks[size_t(i)].a, tracks[size_t(j)].a);
    startSegment(i, bi);
    startSegment(j, bj);
    if (o.firstStrikes) log(EventType::BallBall, i, j, bi.p, o.approach);
    else log(EventType::BallBall, j, i, bj.p, o.approach);
  }

  bool allAtRest() const {
    for (const BallTimeline& tr : tracks)
      if (tr.s.phase != Phase::Stationary) return false;
    return true;
  }

  bool finiteState(const BallState& b) const { return b.p.allFinite() && b.v.allFinite() && b.w.allFinite(); }

  void run(const State& initial) {
    n = int(initial.balls.size());
    now = initial.t;
    tracks.assign(size_t(n), BallTimeline{});
    pairTime.assign(size_t(n * n), kInf);
    shot.ids = initial.ids;
    shot.paths.assign(size_t(n), {});
    shot.final = initial;
    for (int i = 0; i < n; ++i) {
      BallState b = initial.balls[size_t(i)];
      classify(model, b);
      startSegment(i, b);
    }
    if (opt.strikeBall >= 0 && opt.strikeBall < n)
      log(EventType::Strike, opt.strikeBall, -1, tracks[size_t(opt.strikeBall)].s.p);
    for (int i = 0; i < n; ++i) predictCushion(i);
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) predictPair(i, j);

    int events = 0;
    while (!allAtRest()) {
      // the earliest predicted event; transitions before impacts at equal times
      enum Kind { None, Transition, CushionHit, PairHit } kind = None;
      double tMin = kInf;
      int bi = -1, bj = -1;
      for (int i = 0; i < n; ++i) {
        if (tracks[i].tEnd < tMin) {
          tMin = tracks[i].tEnd;
          kind = Transition;
          bi = i;
        }
      }
      for (int i = 0; i < n; ++i) {
        if (tracks[i].tCushion < tMin) {
          tMin = tracks[i].tCushion;
          kind = CushionHit;
          bi = i;
        }
      }
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
          if (pair(i, j) < tMin) {
            tMin = pair(i, j);
            kind = PairHit;
            bi = i;
            bj = j;
          }

      if (kind == None || tMin > initial.t + opt.maxTime) {
        ++shot.final.warnings.timeCap;
        now = initial.t + opt.maxTime;
        break;
      }
      if (++events > opt.maxEvents) {
        ++shot.final.warnings.eventCap;
        break;
      }
      now = std::max(now, tMin);
      switch (kind) {
        case Transition:
          resolveTransition(bi);
          repredict(bi);
          break;
        case CushionHit:
          resolveCushion(bi);
          repredict(bi);
          break;
        case PairHit:
          resolvePair(bi, bj);
          repredict(bi);
          repredict(bj);
          break;
        case None: break;
      }
      if (!finiteState(tracks[size_t(bi)].s) || (bj >= 0 && !finiteState(tracks[size_t(bj)].s))) {
        ++shot.final.warnings.nonFinite;
        break;
      }
    }

    // final state: every ball at the stop time
    shot.restTime = now;
    shot.final.t = now;
    for (int i = 0; i < n; ++i) shot.final.balls[size_t(i)] = at(i, std::min(now, tracks[i].tEnd));
  }
};

}  // namespace

Simulation evolveExact(const Model& model, const State& initial, const EvolveOptions& opt) {
  validatePlacement(model, initial, "");
  Simulation shot;
  Evolver ev{model, opt, shot, {}, {}, 0, 0.0};
  ev.run(initial);
  return shot;
}

}  // namespace carom
