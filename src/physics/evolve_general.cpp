// The general evolver (docs/conventions.md §2, §4): any set of motion effects.
//
// All moving balls are integrated together with the Dormand-Prince 5(4) pair and a shared,
// error-controlled step. The equations are those of docs/conventions.md §2: while sliding the cloth adds
// -mu m g u/|u|; while rolling the cloth force is whatever keeps du/dt = 0 (for a sphere the
// 2x2 system is diagonal); spin friction M_z acts on wz, statically once wz is zero; a ball at
// rest stays at rest while the effects' horizontal force is below M_R / R.
//
// Events are located on the step's dense output (cubic Hermite through both ends, exact for the
// baseline's quadratic paths) by sampling and bisection; the step is then redone to the event
// time so the state there comes from the integrator itself. Impacts go through the same
// contact resolution as the exact evolver, so on the baseline both agree to round-off.
// Failure modes: a chattering contact (event cap) and a ball that never rests (time cap),
// both counted in the shot's warnings.
//
// Three limits keep effects that push a ball (a slope above all) from stalling the integrator:
//  - leaning on a cushion: a ball that reaches a cushion slower than kLeanSpeed while the
//    effects press it on gets a plastic contact, and from then on the cushion carries the normal
//    part of its acceleration (a frictionless support) until the push turns away; without it a
//    ball rolled onto a cushion by a slope bounces ever lower and ever faster (Zeno);
//  - coming to rest: a rolling ball that the cloth will hold stops once it is slower than
//    kStopSpeed; its direction turns towards the push ever faster as the speed vanishes, so the
//    speed never passes through zero along one direction;
//  - a resting ball is released only by a push above M_R / R by a relative margin, so a push
//    at the threshold cannot start and stop a ball at one instant for ever.
#include <algorithm>
#include <cmath>
#include <limits>

#include "carom/core/error.h"
#include "carom/physics/evolve.h"
#include "carom/physics/motion.h"
#include "physics/contact.h"

namespace carom {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLeanSpeed = 5e-4;   // m/s: slower cushion approaches under a push are plastic
constexpr double kStopSpeed = 1e-6;   // m/s: a held rolling ball this slow is at rest
constexpr double kHoldMargin = 1e-9;  // relative margin of the push over M_R / R that releases

unsigned bit(Cushion c) { return 1u << int(c); }

// what of a push, velocity or acceleration the cushions a ball leans on leave: they carry the
// part against them
Vec2 carried(Vec2 a, unsigned leanOn) {
  for (Cushion c : kCushions)
    if (leanOn & bit(c)) a -= std::max(0.0, a.dot(cushionNormal(c))) * cushionNormal(c);
  return a;
}

struct Deriv {
  Vec2 a = Vec2::Zero();
  Vec3 alpha = Vec3::Zero();
};

struct General {
  const Model& model;
  const EvolveOptions& opt;
  const GeneralOptions& gopt;
  Shot& shot;
  std::vector<BallState> balls;
  std::vector<unsigned> lean;  // per ball: the cushions it leans on (bits of Cushion)
  int n = 0;
  double now = 0.0;
  double h = 1e-3;

  // --- equations of motion (docs/conventions.md §2) ---------------------------------------------------------

  Wrench effects(const BallState& b, double t) const {
    Wrench sum;
    const BallView view{b, model.ball.m, model.ball.R, model.params.g, t};
    for (const ActiveLaw& l : model.laws)
      if (l.law->kind == LawKind::Motion) {
        Wrench w = l.law->motion(view, l.params.data(), l.data.get());
        sum.F += w.F;
        sum.T += w.T;
      }
    sum.F.z() = 0.0;  // the cloth carries any vertical force
    return sum;
  }

  // the cloth holds a resting ball while the effects push less than M_R / R (a cushion it leans
  // on carries the part of the push against it)
  bool held(const BallState& b, double t, unsigned leanOn = 0) const {
    const Vec2 F = carried(xy(effects(b, t).F), leanOn);
    return F.norm() <= (1.0 + kHoldMargin) * model.params.M_R / model.ball.R;
  }

  // Directions at the start of a step. Within a step the cloth friction, the rolling resistance
  // and the spin friction keep these once the slip, the speed or wz has passed through zero, so the right-hand side
  // stays smooth over the step and the event finder (not the error control) finds the stop.
  // Below kSlowSpeed the rolling resistance keeps one direction over the whole step, taken
  // implicitly: that of v + h a_push (a_push: the rolling acceleration the effects alone give),
  // which is where backward Euler puts the velocity at the step's end. Near zero speed the
  // resistance's direction turns at a rate of (resistance / speed), a stiffness that stalls an
  // explicit step (a ball starting from rest under a push just above M_R / R); the implicit
  // direction is stable for any step, and its error is bounded by the distance a ball rolls
  // from that speed, about 0.01 mm.
  // The same holds for the cloth friction of a sliding ball below kSlowSlip: an effect turns a
  // small slip at a rate of (its push / slip); the implicit direction costs about 0.01 mm.
  static constexpr double kSlowSpeed = 0.05;  // m/s
  static constexpr double kSlowSlip = 0.5;    // m/s
  struct StepRef {
    Vec2 dir = Vec2::Zero();  // direction of motion of a rolling ball
    bool frozen = false;      // the rolling resistance keeps `dir` over the step
    double wzSign = 0.0;      // sign of wz
    Vec2 slipDir = Vec2::Zero();  // direction of the slip of a sliding ball
    bool slipFrozen = false;      // the cloth friction keeps `slipDir` over the step
  };
  StepRef stepRef(const BallState& b, double t, double hh, unsigned leanOn) const {
    StepRef r;
    const double s = b.v.norm();
    if (s > 0.0) r.dir = b.v / s;
    if (b.phase == Phase::Rolling && s < kSlowSpeed) {
      const Vec2 ahead = carried(b.v + hh * rolling(effects(b, t), Vec2::Zero()).a, leanOn);
      if (ahead.norm() > 0.0) r.dir = ahead / ahead.norm(), r.frozen = true;
    }
    r.wzSign = b.w.z() > 0.0 ? 1.0 : b.w.z() < 0.0 ? -1.0 : 0.0;
    if (b.phase == Phase::Sliding) {
      const double R = model.ball.R, I = model.ball.inertia();
      const Vec2 u = slip(b, R);
      if (u.norm() > 0.0) r.slipDir = u / u.norm();
      if (u.norm() < kSlowSlip) {  // implicit direction, as for slow rolling
        const Wrench e = effects(b, t);
        const Vec2 a = carried(xy(e.F) / model.ball.m, leanOn);
        const Vec2 ahead = u + hh * (a + R * Vec2(-e.T.y() / I, e.T.x() / I));
        if (ahead.norm() > 0.0) r.slipDir = ahead / ahead.norm(), r.slipFrozen = true;
      }
    }
    return r;
  }

  // rolling under the effects `e` and the rolling resistance against `dir` (zero: none): the
  // cloth force is whatever keeps du/dt = 0, (1/m + R^2/I) f = ..., diagonal for a sphere
  Deriv rolling(const Wrench& e, const Vec2& dir) const {
    const double R = model.ball.R, m = model.ball.m, I = model.ball.inertia();
    const Vec3 rc(0.0, 0.0, -R);  // centre -> cloth contact
    const Vec3 T = e.T - model.params.M_R * Vec3(-dir.y(), dir.x(), 0.0);  // Han Eq. 7/8
    const double k = 1.0 / m + R * R / I;
    const Vec3 f((R * T.y() / I - e.F.x() / m) / k, -(e.F.y() / m + R * T.x() / I) / k, 0.0);
    Deriv d;
    d.a = xy(e.F + f) / m;
    d.alpha = (T + rc.cross(f)) / I;
    return d;
  }

  Deriv deriv(const BallState& b, double t, const StepRef* ref = nullptr, unsigned leanOn = 0) const {
    const double R = model.ball.R, m = model.ball.m, I = model.ball.inertia();
    const double fmax = model.params.mu_cloth * m * model.params.g;
    const Vec3 rc(0.0, 0.0, -R);  // centre -> cloth contact
    Wrench e = effects(b, t);
    Deriv d;
    switch (b.phase) {
      case Phase::Sliding: {
        Vec2 u = slip(b, R);
        double un = u.norm();
        Vec3 f = un > 0.0 ? lift(-fmax * u / un) : Vec3::Zero();
        // past zero slip along the start direction: the friction continues (the event stops it)
        if (ref && ref->slipDir.squaredNorm() > 0.0 && (ref->slipFrozen || !(u.dot(ref->slipDir) > 0.0)))
          f = lift(-fmax * ref->slipDir);
        d.a = xy(e.F + f) / m;
        d.alpha = (e.T + rc.cross(f)) / I;
        break;
      }
      case Phase::Rolling: {
        double s = b.v.norm();
        Vec2 dir = s > 0.0 ? Vec2(b.v / s) : xy(e.F).normalized();
        if (ref && ref->dir.squaredNorm() > 0.0 && (ref->frozen || !(b.v.dot(ref->dir) > 0.0))) dir = ref->dir;
        if (!dir.allFinite()) dir.setZero();
        d = rolling(e, dir);
        break;
      }
      case Phase::Spinning:
      case Phase::Stationary:
        d.alpha.z() = e.T.z() / I;
        break;
    }
    // spin friction M_z (Han Eq. 1, 5); static once wz is zero
    const double Tz = e.T.z();
    d.alpha.z() = (b.phase == Phase::Sliding || b.phase == Phase::Rolling) ? d.alpha.z() : Tz / I;
    if (ref && ref->wzSign != 0.0 && (b.phase == Phase::Sliding || b.phase == Phase::Rolling || b.phase == Phase::Spinning))
      d.alpha.z() -= ref->wzSign * model.params.M_z / I;  // past zero: continued, the event stops it
    else if (b.w.z() != 0.0) d.alpha.z() -= std::copysign(model.params.M_z, b.w.z()) / I;
    else d.alpha.z() = std::abs(Tz) <= model.params.M_z ? 0.0 : (Tz - std::copysign(model.params.M_z, Tz)) / I;
    // a cushion the ball leans on takes the acceleration against it; a rolling ball's spin
    // follows its acceleration
    if (leanOn) {
      const Vec2 a = carried(d.a, leanOn);
      if (a != d.a && b.phase == Phase::Rolling) d.alpha.x() = -a.y() / R, d.alpha.y() = a.x() / R;
      d.a = a;
    }
    return d;
  }

  static bool moving(const BallState& b) { return b.phase != Phase::Stationary; }

  // --- one Dormand-Prince step of every moving ball ------------------------------------------

  struct Stage {
    Vec2 dp, dv;
    Vec3 dw;
  };

  Stage f(const BallState& b, double t, const StepRef* ref, unsigned leanOn) const {
    Deriv d = deriv(b, t, ref, leanOn);
    Stage s{b.v, d.a, d.alpha};
    if (b.phase == Phase::Spinning || b.phase == Phase::Stationary) s.dp.setZero(), s.dv.setZero();
    return s;
  }

  static BallState add(const BallState& b, double h, std::initializer_list<std::pair<double, const Stage*>> ks) {
    BallState o = b;
    for (auto [c, k] : ks) {
      o.p += h * c * k->dp;
      o.v += h * c * k->dv;
      o.w += h * c * k->dw;
    }
    return o;
  }

  // advances ball b by step h from time t; returns the error estimate
  double rkStep(const BallState& b, double t, double hh, BallState& out, unsigned leanOn) const {
    const StepRef ref = stepRef(b, t, hh, leanOn);
    auto f = [&](const BallState& x, double tt) { return this->f(x, tt, &ref, leanOn); };
    const Stage k1 = f(b, t);
    const Stage k2 = f(add(b, hh, {{1.0 / 5, &k1}}), t + hh / 5);
    const Stage k3 = f(add(b, hh, {{3.0 / 40, &k1}, {9.0 / 40, &k2}}), t + 3 * hh / 10);
    const Stage k4 = f(add(b, hh, {{44.0 / 45, &k1}, {-56.0 / 15, &k2}, {32.0 / 9, &k3}}), t + 4 * hh / 5);
    const Stage k5 = f(add(b, hh, {{19372.0 / 6561, &k1}, {-25360.0 / 2187, &k2}, {64448.0 / 6561, &k3},
                                   {-212.0 / 729, &k4}}), t + 8 * hh / 9);
    const Stage k6 = f(add(b, hh, {{9017.0 / 3168, &k1}, {-355.0 / 33, &k2}, {46732.0 / 5247, &k3},
                                   {49.0 / 176, &k4}, {-5103.0 / 18656, &k5}}), t + hh);
    out = add(b, hh, {{35.0 / 384, &k1}, {500.0 / 1113, &k3}, {125.0 / 192, &k4}, {-2187.0 / 6784, &k5},
                      {11.0 / 84, &k6}});
    const Stage k7 = f(out, t + hh);
    // difference of the 5th- and 4th-order solutions
    const double e[7] = {71.0 / 57600, 0.0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
    const Stage* ks[7] = {&k1, &k2, &k3, &k4, &k5, &k6, &k7};
    Vec2 ep = Vec2::Zero(), ev = Vec2::Zero();
    Vec3 ew = Vec3::Zero();
    for (int i = 0; i < 7; ++i) ep += e[i] * ks[i]->dp, ev += e[i] * ks[i]->dv, ew += e[i] * ks[i]->dw;
    return hh * std::max({ep.cwiseAbs().maxCoeff(), ev.cwiseAbs().maxCoeff(),
                          model.ball.R * ew.cwiseAbs().maxCoeff()});
  }

  // after a step: keep a leaning ball on its cushion and a rolling ball exactly on the no-slip
  // manifold
  void project(BallState& b, unsigned leanOn) const {
    b.v = carried(b.v, leanOn);
    for (Cushion c : kCushions)
      if (leanOn & bit(c)) onNose(b, c);
    if (b.phase == Phase::Rolling) {
      b.w.x() = -b.v.y() / model.ball.R;
      b.w.y() = b.v.x() / model.ball.R;
    }
  }

  // --- events on the dense output ------------------------------------------------------------

  // distance of the centre's nose line from the origin along the cushion's outward normal
  double noseDistance(Cushion c) const {
    const double R = model.ball.R;
    return (c == Cushion::Right) ? model.table.length - R : (c == Cushion::Top) ? model.table.width - R : -R;
  }
  // on the nose line of c, not past it
  void onNose(BallState& b, Cushion c) const {
    const Vec2 nrm = cushionNormal(c);
    const double over = b.p.dot(nrm) - noseDistance(c);
    if (over > 0.0) b.p -= over * nrm;
  }

  enum class Kind { None, PhaseEnd, SpinZero, CushionHit, PairHit };
  struct Found {
    double t = kInf;
    Kind kind = Kind::None;
    int i = -1, j = -1;
    Cushion c = Cushion::Bottom;
  };


  // first t in (t0, t1] where g goes from > 0 to <= 0, sampled at `samples` points, bisected
  template <class G>
  double firstCrossing(G&& g, double t0, double t1, int samples) const {
    double prevT = t0, prevG = g(t0);
    for (int k = 1; k <= samples; ++k) {
      double t = t0 + (t1 - t0) * k / samples;
      double gv = g(t);
      if (prevG > 0.0 && gv <= 0.0) {
        double lo = prevT, hi = t;
        for (int it = 0; it < 200 && hi - lo > 1e-14 * std::max(1.0, hi); ++it) {
          double mid = 0.5 * (lo + hi);
          (g(mid) > 0.0 ? lo : hi) = mid;
        }
        return hi;
      }
      prevT = t, prevG = gv;
    }
    return kInf;
  }

  Found findEvent(const std::vector<Knot>& k0, const std::vector<Knot>& k1) const {
    Found best;
    const double t0 = k0[0].t, t1 = k1[0].t;
    const double R = model.ball.R;
    auto consider = [&](double t, Kind kind, int i, int j, Cushion c = Cushion::Bottom) {
      if (t < best.t) best = {t, kind, i, j, c};
    };
    for (int i = 0; i < n; ++i) {
      const BallState& b0 = k0[size_t(i)].s;
      if (!moving(b0)) continue;
      auto at = [&](double t) { return hermite(k0[size_t(i)], k1[size_t(i)], t); };
      // phase ends: slip, speed or spin through zero along their direction at the step start
      if (b0.phase == Phase::Sliding) {
        // a slip below 1e-7 m/s is rolling: effects can keep it from crossing zero along its
        // start direction, and friction's direction would then flip from stage to stage
        if (slip(b0, R).norm() < 1e-7) { consider(t0, Kind::PhaseEnd, i, -1); continue; }
        Vec2 u0 = slip(b0, R).normalized();
        consider(firstCrossing([&](double t) { return slip(at(t), R).dot(u0); }, t0, t1, 4), Kind::PhaseEnd, i, -1);
      } else if (b0.phase == Phase::Rolling && b0.v.norm() > 0.0) {
        Vec2 v0 = b0.v.normalized();
        consider(firstCrossing([&](double t) { return at(t).v.dot(v0); }, t0, t1, 4), Kind::PhaseEnd, i, -1);
        if (held(b0, t0, lean[size_t(i)])) {  // the cloth will hold it: at rest once this slow
          if (b0.v.norm() < kStopSpeed) consider(t0, Kind::PhaseEnd, i, -1);
          else consider(firstCrossing([&](double t) { return at(t).v.norm() - kStopSpeed; }, t0, t1, 4),
                        Kind::PhaseEnd, i, -1);
        }
      }
      if (b0.w.z() != 0.0) {
        const double sg = b0.w.z() > 0 ? 1.0 : -1.0;
        consider(firstCrossing([&](double t) { return sg * at(t).w.z(); }, t0, t1, 2),
                 b0.phase == Phase::Spinning ? Kind::PhaseEnd : Kind::SpinZero, i, -1);
      }
      if (b0.phase == Phase::Spinning) continue;
      // cushions: the gap to each nose line
      for (Cushion c : kCushions) {
        if (lean[size_t(i)] & bit(c)) continue;  // carried, not hit
        const Vec2 nrm = cushionNormal(c);
        const double D = noseDistance(c);
        auto gap = [&](double t) { return D - at(t).p.dot(nrm); };
        if (gap(t0) <= 0.0 && b0.v.dot(nrm) > 0.0) { consider(t0, Kind::CushionHit, i, -1, c); continue; }
        if (std::min(gap(t0), gap(t1)) > 0.05 && gap(0.5 * (t0 + t1)) > 0.05) continue;
        // a crossing counts only while the ball approaches the cushion: a ball that slides
        // along the nose after a plastic contact (normal speed exactly zero) has no new hit
        // A ball leaving the nose that a push brings back within the step: its gap starts at
        // zero or a rounding below it (the contact is located to the first instant the gap is
        // not positive), so it is measured from its start, and the search starts just after t0,
        // where the ball has moved out.
        const double g0 = gap(t0);
        auto rel = [&](double t) { return gap(t) - std::min(g0, 0.0); };
        const double tc = firstCrossing(rel, g0 > 0.0 ? t0 : t0 + 1e-9 * (t1 - t0), t1, 8);
        if (tc < kInf && at(tc).v.dot(nrm) > 0.0) consider(tc, Kind::CushionHit, i, -1, c);
      }
    }
    // pairs
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const BallState &a0 = k0[size_t(i)].s, &b0 = k0[size_t(j)].s;
        if (!moving(a0) && !moving(b0)) continue;
        const double twoR = 2.0 * R;
        auto dist2 = [&](double t) {
          Vec2 d = hermite(k0[size_t(j)], k1[size_t(j)], t).p - hermite(k0[size_t(i)], k1[size_t(i)], t).p;
          return d.squaredNorm() - twoR * twoR;
        };
        Vec2 d0 = b0.p - a0.p;
        const double reach = (k1[size_t(i)].s.p - a0.p).norm() + (k1[size_t(j)].s.p - b0.p).norm() + 1e-3;
        if (d0.norm() - twoR > 2.0 * reach) continue;
        if (dist2(t0) <= 0.0 && (a0.v - b0.v).dot(d0) > 0.0) { consider(t0, Kind::PairHit, i, j); continue; }
        // samples at most R/4 of relative travel apart: a graze deeper than about R/256
        // (0.1 mm) cannot fall between two of them
        const double rel = ((k1[size_t(j)].s.p - b0.p) - (k1[size_t(i)].s.p - a0.p)).norm() +
                           (b0.v - a0.v).norm() * (t1 - t0);
        const int samples = std::clamp(int(std::ceil(rel / (0.25 * R))), 16, 4096);
        const double q0 = dist2(t0);
        auto relDist2 = [&](double t) { return dist2(t) - std::min(q0, 0.0); };  // as at a cushion
        const double tc = firstCrossing(relDist2, q0 > 0.0 ? t0 : t0 + 1e-9 * (t1 - t0), t1, samples);
        if (tc < kInf) {  // only an approach is a contact (as at a cushion)
          const BallState a = hermite(k0[size_t(i)], k1[size_t(i)], tc), b = hermite(k0[size_t(j)], k1[size_t(j)], tc);
          if ((a.v - b.v).dot(b.p - a.p) > 0.0) consider(tc, Kind::PairHit, i, j);
        }
      }
    return best;
  }

  // --- the loop ------------------------------------------------------------------------------

  void log(EventType type, int ball, int other, const Vec2& p, double speed = 0.0, Cushion c = Cushion::Bottom) {
    Event e;
    e.t = now; e.type = type; e.ball = ball; e.other = other; e.p = p; e.speed = speed; e.cushion = c;
    if (type == EventType::BallCushion) e.diamond = model.table.diamond(c, p);
    shot.events.push_back(e);
  }

  Knot knot(int i) const {
    Deriv d = deriv(balls[size_t(i)], now, nullptr, lean[size_t(i)]);
    Knot k{now, balls[size_t(i)], d.a, d.alpha};
    if (!moving(k.s) || k.s.phase == Phase::Spinning) k.a.setZero();
    return k;
  }

  void record(int i) {
    shot.knots[size_t(i)].push_back(knot(i));
    auto& path = shot.paths[size_t(i)];
    if (!path.empty() && path.back().t0 == now) path.back().s = balls[size_t(i)];
    else path.push_back({now, balls[size_t(i)]});
  }

  void release(int i) {
    // a resting ball pushed harder than the cloth holds it starts to roll
    BallState& b = balls[size_t(i)];
    if ((b.phase == Phase::Stationary || b.phase == Phase::Spinning) && !held(b, now, lean[size_t(i)]))
      b.phase = Phase::Rolling;
    if (b.phase == Phase::Stationary && b.w.z() != 0.0) b.phase = Phase::Spinning;
  }

  void run(const State& initial) {
    n = int(initial.balls.size());
    now = initial.t;
    balls = initial.balls;
    lean.assign(size_t(n), 0u);
    shot.ids = initial.ids;
    shot.paths.assign(size_t(n), {});
    shot.knots.assign(size_t(n), {});
    shot.final = initial;
    for (int i = 0; i < n; ++i) {
      classify(model, balls[size_t(i)]);
      release(i);
      record(i);
    }
    if (opt.strikeBall >= 0 && opt.strikeBall < n) log(EventType::Strike, opt.strikeBall, -1, balls[size_t(opt.strikeBall)].p);

    int events = 0;
    const double tEnd = initial.t + opt.maxTime;
    long steps = 0;
    // a step cap, like the event cap, so nothing hangs (a whole shot takes a few thousand steps)
    const long maxSteps = 100000;
    while (std::any_of(balls.begin(), balls.end(), moving)) {
      if (now >= tEnd) { ++shot.final.warnings.timeCap; break; }
      if (++steps > maxSteps) { ++shot.final.warnings.eventCap; break; }
      if (events > opt.maxEvents) { ++shot.final.warnings.eventCap; break; }
      // a ball leaves a cushion it leans on once the push turns away or it moves off
      for (int i = 0; i < n; ++i) {
        unsigned& L = lean[size_t(i)];
        if (!L || !moving(balls[size_t(i)])) continue;
        const Deriv free = deriv(balls[size_t(i)], now);
        for (Cushion c : kCushions)
          if ((L & bit(c)) && (free.a.dot(cushionNormal(c)) < 0.0 || balls[size_t(i)].v.dot(cushionNormal(c)) < 0.0))
            L &= ~bit(c);
      }
      // one error-controlled step of all balls
      double hh = std::min({h, gopt.maxStep, tEnd - now});
      std::vector<BallState> next(static_cast<size_t>(n));
      for (int tries = 0;; ++tries) {
        double err = 0.0;
        for (int i = 0; i < n; ++i) {
          if (!moving(balls[size_t(i)])) { next[size_t(i)] = balls[size_t(i)]; continue; }
          err = std::max(err, rkStep(balls[size_t(i)], now, hh, next[size_t(i)], lean[size_t(i)]));
        }
        if (err <= gopt.tol || hh < 1e-9) {
          h = hh * std::min(5.0, 0.9 * std::pow(gopt.tol / std::max(err, 1e-300), 0.2));
          break;
        }
        hh *= std::max(0.1, 0.9 * std::pow(gopt.tol / err, 0.2));
      }
      std::vector<Knot> k0(static_cast<size_t>(n)), k1(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) k0[size_t(i)] = knot(i);
      const double t1 = now + hh;
      for (int i = 0; i < n; ++i) {
        const StepRef ref = stepRef(balls[size_t(i)], now, hh, lean[size_t(i)]);  // the same continuation as the step
        Deriv d = deriv(next[size_t(i)], t1, &ref, lean[size_t(i)]);
        k1[size_t(i)] = {t1, next[size_t(i)], d.a, d.alpha};
        if (!moving(next[size_t(i)]) || next[size_t(i)].phase == Phase::Spinning) k1[size_t(i)].a.setZero();
      }
      Found ev = findEvent(k0, k1);
      if (ev.kind != Kind::None && ev.t < t1) {
        // redo the step to the event time
        const double he = ev.t - now;
        for (int i = 0; i < n; ++i)
          if (moving(balls[size_t(i)]) && he > 0.0) rkStep(balls[size_t(i)], now, he, next[size_t(i)], lean[size_t(i)]);
          else next[size_t(i)] = balls[size_t(i)];
        now = ev.t;
      } else {
        ev.kind = Kind::None;
        now = t1;
      }
      for (int i = 0; i < n; ++i) {
        if (moving(balls[size_t(i)])) project(next[size_t(i)], lean[size_t(i)]);
        balls[size_t(i)] = next[size_t(i)];
      }
      for (int i = 0; i < n; ++i)
        if (moving(balls[size_t(i)]) && ev.kind == Kind::None) shot.knots[size_t(i)].push_back(knot(i));
      if (ev.kind == Kind::None) continue;
      // resolve the event
      ++events;
      // left limits; a resting ball gets one too, so that its dense output stays at rest up to
      // the instant it is hit
      for (int i = 0; i < n; ++i)
        if (moving(balls[size_t(i)]) || shot.knots[size_t(i)].back().t < now)
          shot.knots[size_t(i)].push_back(knot(i));
      switch (ev.kind) {
        case Kind::PhaseEnd: {
          BallState& b = balls[size_t(ev.i)];
          auto type = static_cast<EventType>(endPhase(model, b));
          release(ev.i);
          record(ev.i);
          log(type, ev.i, -1, b.p);
          break;
        }
        case Kind::SpinZero:
          balls[size_t(ev.i)].w.z() = 0.0;
          record(ev.i);
          break;
        case Kind::CushionHit: {
          BallState& b = balls[size_t(ev.i)];
          const Vec2 nrm = cushionNormal(ev.c);
          double vn = b.v.dot(nrm);
          const bool slow = vn < kLeanSpeed && deriv(b, now).a.dot(nrm) > 0.0;
          if (!slow) vn = resolveCushionContact(model, b, ev.c);
          // too slow to bounce, or an impact that left (almost) no rebound, while the push goes
          // on: it leans on the cushion
          if (slow || (b.v.dot(nrm) > -1e-6 && deriv(b, now).a.dot(nrm) > 0.0)) {
            b.v -= b.v.dot(nrm) * nrm;
            lean[size_t(ev.i)] |= bit(ev.c);
            classify(model, b);
          } else {
            lean[size_t(ev.i)] &= ~bit(ev.c);
          }
          // on the nose line (the contact is found to rounding, and a ball that leaves from
          // inside would be measured from there)
          onNose(b, ev.c);
          release(ev.i);
          record(ev.i);
          log(EventType::BallCushion, ev.i, -1, b.p, vn, ev.c);
          break;
        }
        case Kind::PairHit: {
          BallState &a = balls[size_t(ev.i)], &b = balls[size_t(ev.j)];
          const Vec2 aa = deriv(a, now, nullptr, lean[size_t(ev.i)]).a, ab = deriv(b, now, nullptr, lean[size_t(ev.j)]).a;
          BallContactOutcome o = resolveBallContact(model, a, b, moving(a) ? aa : Vec2::Zero(),
                                                    moving(b) ? ab : Vec2::Zero());
          lean[size_t(ev.i)] = lean[size_t(ev.j)] = 0u;  // a hit may drive a ball into its cushion
          release(ev.i);
          release(ev.j);
          record(ev.i);
          record(ev.j);
          if (o.firstStrikes) log(EventType::BallBall, ev.i, ev.j, a.p, o.approach);
          else log(EventType::BallBall, ev.j, ev.i, b.p, o.approach);
          break;
        }
        case Kind::None: break;
      }
      h = std::max(h, 1e-6);
      bool finite = true;
      for (const BallState& b : balls) finite = finite && b.p.allFinite() && b.v.allFinite() && b.w.allFinite();
      if (!finite) { ++shot.final.warnings.nonFinite; break; }
    }
    shot.restTime = now;
    shot.final.t = now;
    for (int i = 0; i < n; ++i) {
      shot.final.balls[size_t(i)] = balls[size_t(i)];
      if (shot.knots[size_t(i)].back().t < now) record(i);
    }
  }
};

}  // namespace

Shot evolveGeneral(const Model& model, const State& initial, const EvolveOptions& opt,
                   const GeneralOptions& gopt) {
  validatePlacement(model, initial, "");
  Shot shot;
  General g{model, opt, gopt, shot, {}, {}, 0, 0.0, 1e-3};
  g.run(initial);
  return shot;
}

}  // namespace carom
