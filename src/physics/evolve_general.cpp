// The general evolver (docs/conventions.md §2, §4): any set of motion effects.
//
// All moving balls are integrated together with the Dormand-Prince 5(4) pair and a shared,
// error-controlled step. The equations are those of docs/conventions.md §2: while sliding the cloth adds
// -mu m g u/|u|; while rolling the cloth force is whatever keeps du/dt = 0 (for a sphere the
// 2x2 system is diagonal); spin friction M_z acts on wz, statically once wz is zero; a ball at
// rest stays at rest while the effects' horizontal force is below M_R / R.
//
// Events are located on the step's dense output (cubic Hermite through both ends, exact for the
// baseline's quadratic paths) by sampling and regula falsi; the step is then redone to the event
// time so the state there comes from the integrator itself. Impacts go through the same
// contact resolution as the exact evolver, so on the baseline both agree to round-off.
// Failure modes: a chattering contact (event cap) and a ball that never rests (time cap),
// both counted in the shot's warnings.
//
// The cloth's three limits for effects that push a ball (a slope above all) — leaning on a
// cushion, coming to rest, being held at rest — are the rules of cloth_hold.h; this loop applies
// them where they fall (a cushion hit, a phase end, a release).
//
// What a step costs. Fitting runs this loop millions of times, so a step does only what it
// must: six new right-hand sides per moving ball (the first stage is the derivative of the knot
// that ended the last step, the seventh that of the knot that ends this one), one more for the
// knot after projection, and the event search. Uniform effects (the same push for every state
// and time: the baseline, a slope) are summed once per shot, and so is a rolling ball's response
// to them. Under them a step in which a ball holds every friction direction (stepRef: a slow
// slide or roll, a spin in place) has one constant right-hand side and is its exact quadratic,
// one evaluation; in the other steps a sliding or rolling ball's stages (UniformStages) only
// find the friction's direction, all else being taken once per step, with the same numbers as
// deriv(), which formula effects and leaning balls still use. The derivative multiplies by
// constants of the shot rather than dividing.
// The dense output of each ball is expanded once per step into cubics in the step's normalised
// time, so every sample of a gap or a slip is a handful of flops; bounds on those cubics over
// the step (a box around the centre's path, a lower bound on a slip or a speed along its start
// direction) rule out most cushions, pairs and phase ends before any sampling, and a crossing
// is refined by regula falsi (Illinois) rather than bisection. Nothing is allocated per step
// (buffers live for the shot; the knot lists are reserved for a shot's usual count, since their
// growth made the allocator hand memory back to the system and fault it in again on every shot)
// and nothing is shared between shots: a law whose evaluation writes into its data (a formula)
// gets a private copy for the shot, so shots on different threads never race.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "carom/core/error.h"
#include "carom/physics/cloth_hold.h"
#include "carom/physics/contact.h"
#include "carom/physics/cushion_geometry.h"
#include "carom/physics/evolve.h"
#include "carom/physics/motion.h"
#include "carom/physics/shot_log.h"

namespace carom {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Tuning constants of the general evolver, each with the reason for its value (those of the
// cloth's hold, lean and stop rules are kClothHold's, cloth_hold.h).
struct Tuning {
  double slowSpeed = 0.05;      // m/s: below it the rolling resistance keeps an implicit direction
  double slowSlip = 0.5;        // m/s: below it the cloth friction keeps an implicit direction
  double rollingSlip = 1e-7;    // m/s: a sliding ball with less slip rolls now (effects can keep
                                // such a slip from crossing zero along its start direction)
  double bisectRel = 1e-14;     // relative width at which a root's bracket is narrow enough (a few
                                // ulps of t)
  int bisectMax = 200;          // cap on its narrowing steps (never reached: bisection alone would
                                // need about 50)
  int phaseSamples = 4;         // samples of a slip or speed over a step: one zero crossing at most
  int spinSamples = 2;          // samples of wz over a step: wz is monotone within a step
  int cushionSamples = 8;       // samples of a cushion gap: a push may bring a ball back in-step
  int pairSamplesMin = 16;      // samples of a pair's distance, at least
  int pairSamplesMax = 4096;    // and at most (R/4 of relative travel apart in between)
  double leaveOffset = 1e-9;    // fraction of the step after t0 where a search starts for a ball
                                // that starts on a contact (it has moved out by then)
  double safety = 0.9;          // step-size controller: safety factor,
  double growMax = 5.0;         //   largest growth of the step after an accepted one,
  double shrinkMin = 0.1;       //   largest cut after a rejected one,
  double minStep = 1e-9;        //   s: a step this short is taken whatever its error,
  double restartStep = 1e-6;    //  s: the step after an event is at least this long
  double freeStepFactor = 5.0;  // a step in which no ball slides or holds a direction may be this
                                // many times GeneralOptions::maxStep (0.25 s by default): its
                                // right-hand side is smooth, so its error is the controller's
                                // (which allows about that much on the sloped benchmark shot)
  long maxSteps = 100000;       // cap on steps, like the event cap, so nothing hangs (a whole shot
                                // takes a few hundred)
  size_t knotsReserved = 128;   // knots reserved per ball at the start: a three-cushion shot has
                                // about 120 per ball, so its lists rarely grow (each growth is an
                                // allocation and a copy; 128 knots are 19 kB)
};
constexpr Tuning kTune;

bool moving(const BallState& b) { return b.phase != Phase::Stationary; }

struct Deriv {
  Vec2 a = Vec2::Zero();
  Vec3 alpha = Vec3::Zero();
};

// the effects' push on a ball as accelerations: F/m (horizontal) and T/I
struct Accel {
  Vec2 a = Vec2::Zero();      // m/s^2
  Vec3 alpha = Vec3::Zero();  // rad/s^2
};

// one motion effect as the evolver calls it: the law's function, its parameter values and the
// data it reads (the shot's own copy for a law that writes into its data)
struct Effect {
  Wrench (*fn)(const BallView&, const double*, const void*) = nullptr;
  const double* p = nullptr;
  const void* data = nullptr;
};

// The dense output of one ball over a step, the cubic Hermite of hermite() expanded in
// s = (t - t0) / h: x(s) = x[0] + x[1] s + x[2] s^2 + x[3] s^3 for the centre, its velocity and
// the spin, with the box [lo, hi] that holds the centre for every s in [0, 1].
struct Cubic {
  double t0 = 0.0, h = 0.0;
  std::array<Vec2, 4> p, v;
  std::array<Vec3, 4> w;
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();

  template <class V>
  static void expand(std::array<V, 4>& c, const V& x0, const V& d0, const V& x1, const V& d1, double h) {
    c[0] = x0;
    c[1] = h * d0;
    c[2] = 3.0 * (x1 - x0) - h * (2.0 * d0 + d1);
    c[3] = 2.0 * (x0 - x1) + h * (d0 + d1);
  }
  void set(const Knot& k0, const Knot& k1) {
    t0 = k0.t, h = k1.t - k0.t;
    if (h > 0.0) {
      expand(p, k0.s.p, k0.s.v, k1.s.p, k1.s.v, h);
      expand(v, k0.s.v, k0.a, k1.s.v, k1.a, h);
      expand(w, k0.s.w, k0.alpha, k1.s.w, k1.alpha, h);
    } else {  // knots at one instant: the later one (as hermite())
      p = {k1.s.p, Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
      v = {k1.s.v, Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
      w = {k1.s.w, Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    }
    lo = hi = p[0];
    for (int k = 1; k < 4; ++k) lo += p[k].cwiseMin(0.0), hi += p[k].cwiseMax(0.0);
  }
  // a ball at rest over the step
  void rest(const BallState& b, double t, double hh) {
    t0 = t, h = hh;
    p = {b.p, Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
    v = {Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
    w = {b.w, Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    lo = hi = b.p;
  }
  double s(double t) const { return h > 0.0 ? (t - t0) / h : 1.0; }
  template <class V>
  static V eval(const std::array<V, 4>& c, double s) {
    return ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
  }
  Vec2 pos(double t) const { return eval(p, s(t)); }
  Vec2 vel(double t) const { return eval(v, s(t)); }
  Vec3 spin(double t) const { return eval(w, s(t)); }
};

struct General {
  const Model& model;
  const EvolveOptions& opt;
  const GeneralOptions& gopt;
  Simulation& shot;
  // constants of the shot
  const double R, m, I, g;
  const double kRoll;  // 1/m + R^2/I of the rolling constraint, 1/kg
  // the cloth's constant decelerations of Han Eq. 6-8 (Model::slideDecel and its kin, the same
  // numbers the exact evolver uses), held so that a derivative multiplies instead of dividing
  const double invM, invI;         // 1/kg, 1/(kg m^2)
  const double slideA;             // the cloth friction's deceleration mu g, m/s^2
  const double slideW;             // its angular acceleration per unit slip direction, 5 mu g / (2R), rad/s^2
  const double rollA;              // the rolling resistance's deceleration 5/7 M_R / (m R), m/s^2
  const double rollW;              // its angular acceleration per unit direction of motion, rollA / R, rad/s^2
  const double spinW;              // the spin friction's angular deceleration 5/2 M_z / (m R^2), rad/s^2
  std::vector<Effect> effectList;  // the model's motion effects, in scene order
  bool uniform = true;             // every effect pushes the same for any state
  Wrench uniformPush;              // their sum then, N and N m
  Accel uniformAccel;              // the same as accelerations (accelOf)
  Deriv uniformRoll;               // a rolling ball's response to it (rollingFree)
  std::vector<std::shared_ptr<void>> ownData;  // the shot's copies of the laws' data
  std::array<double, 4> noseDist;              // noseDistance of each cushion (by Cushion), m
  // state
  std::vector<BallState> balls;
  std::vector<unsigned> lean;  // per ball: the cushions it leans on (bits of Cushion)
  int n = 0;
  double now = 0.0;
  double h = 1e-3;
  // buffers of one step, sized once per shot
  std::vector<BallState> next;     // end of the step
  std::vector<Knot> k0, k1;        // dense output knots at both ends
  std::vector<Cubic> dense;        // the same as cubics
  std::vector<unsigned> knotLean;  // per ball: the leaning of its last knot

  General(const Model& mo, const EvolveOptions& o, const GeneralOptions& go, Simulation& s)
      : model(mo),
        opt(o),
        gopt(go),
        shot(s),
        R(mo.ball.R),
        m(mo.ball.m),
        I(mo.ball.inertia()),
        g(mo.params.g),
        kRoll(1.0 / m + R * R / I),
        invM(1.0 / m),
        invI(1.0 / I),
        slideA(mo.slideDecel()),
        slideW(mo.slideSpinDecel()),
        rollA(mo.rollDecel()),
        rollW(mo.rollSpinDecel()),
        spinW(mo.spinDecel()) {
    for (const ActiveLaw& l : model.laws) {
      if (l.law->kind != LawKind::Motion) continue;
      const void* data = l.data.get();
      if (l.law->shotData && data) data = ownData.emplace_back(l.law->shotData(data)).get();
      effectList.push_back({l.law->motion, l.params.data(), data});
      uniform = uniform && l.law->uniform;
    }
    for (Cushion cu : kCushions) noseDist[size_t(cu)] = noseDistance(model.table, R, cu);
    if (uniform) {
      uniformPush = sumEffects(BallState{}, 0.0);
      uniformAccel = accelOf(uniformPush);
      uniformRoll = rollingFree(uniformAccel);
    }
  }

  // --- equations of motion (docs/conventions.md §2) ---------------------------------------------------------

  // the effects' wrench on a ball (uniform effects: the same for every ball state and time)
  Wrench effects(const BallState& b, double t) const { return uniform ? uniformPush : sumEffects(b, t); }
  Wrench sumEffects(const BallState& b, double t) const {
    Wrench sum;
    const BallView view{b, m, R, g, t};
    for (const Effect& e : effectList) {
      const Wrench w = e.fn(view, e.p, e.data);
      sum.F += w.F;
      sum.T += w.T;
    }
    sum.F.z() = 0.0;  // the cloth carries any vertical force
    return sum;
  }

  Accel accelOf(const Wrench& e) const { return {xy(e.F) * invM, e.T * invI}; }
  Accel accel(const BallState& b, double t) const { return uniform ? uniformAccel : accelOf(sumEffects(b, t)); }
  // the cloth holds a resting ball while the effects push less than M_R / R (cloth_hold.h)
  bool held(const BallState& b, double t, unsigned leanOn = 0) const {
    return clothHolds(xy(effects(b, t).F), leanOn, model.params.M_R, R);
  }

  // Directions at the start of a step. Within a step the cloth friction, the rolling resistance
  // and the spin friction keep these once the slip, the speed or wz has passed through zero, so
  // the right-hand side stays smooth over the step and the event finder (not the error control)
  // finds the stop. Below slowSpeed the rolling resistance keeps one direction over the whole
  // step, taken implicitly: that of v + h a_push (a_push: the rolling acceleration the effects
  // alone give), which is where backward Euler puts the velocity at the step's end. Near zero
  // speed the resistance's direction turns at a rate of (resistance / speed), a stiffness that
  // stalls an explicit step (a ball starting from rest under a push just above M_R / R); the
  // implicit direction is stable for any step, and its error is bounded by the distance a ball
  // rolls from that speed, about 0.01 mm.
  // The same holds for the cloth friction of a sliding ball below slowSlip: an effect turns a
  // small slip at a rate of (its push / slip); the implicit direction costs about 0.01 mm.
  struct StepRef {
    Vec2 dir = Vec2::Zero();      // direction of motion of a rolling ball
    bool frozen = false;          // the rolling resistance keeps `dir` over the step
    double wzSign = 0.0;          // sign of wz
    Vec2 slipDir = Vec2::Zero();  // direction of the slip of a sliding ball
    bool slipFrozen = false;      // the cloth friction keeps `slipDir` over the step
  };
  StepRef stepRef(const BallState& b, double t, double hh, unsigned leanOn) const {
    StepRef r;
    const double s = b.v.norm();
    if (s > 0.0) r.dir = b.v / s;
    if (b.phase == Phase::Rolling && s < kTune.slowSpeed) {
      const Vec2 ahead = carried(b.v + hh * (uniform ? uniformRoll : rollingFree(accel(b, t))).a, leanOn);
      if (ahead.norm() > 0.0) r.dir = ahead / ahead.norm(), r.frozen = true;
    }
    r.wzSign = b.w.z() > 0.0 ? 1.0 : b.w.z() < 0.0 ? -1.0 : 0.0;
    if (b.phase == Phase::Sliding) {
      const Vec2 u = slip(b, R);
      if (u.norm() > 0.0) r.slipDir = u / u.norm();
      if (u.norm() < kTune.slowSlip) {  // implicit direction, as for slow rolling
        const Accel e = accel(b, t);
        const Vec2 a = carried(e.a, leanOn);
        const Vec2 ahead = u + hh * (a + R * Vec2(-e.alpha.y(), e.alpha.x()));
        if (ahead.norm() > 0.0) r.slipDir = ahead / ahead.norm(), r.slipFrozen = true;
      }
    }
    return r;
  }

  // rolling under the effects' accelerations `e` and no rolling resistance: the cloth force is
  // whatever keeps du/dt = 0, (1/m + R^2/I) f = ..., diagonal for a sphere
  Deriv rollingFree(const Accel& e) const {
    const Vec2 f = Vec2(R * e.alpha.y() - e.a.x(), -(e.a.y() + R * e.alpha.x())) / kRoll;
    Deriv d;
    d.a = e.a + f * invM;
    d.alpha = e.alpha + Vec3(R * f.y(), -R * f.x(), 0.0) * invI;  // (0, 0, -R) x f
    return d;
  }

  // dwz/dt of a ball whose wz is `wz` under the effects' az = T_z / I (rad/s^2) and the spin
  // friction M_z (Han Eq. 1, 5), static once wz is zero
  double spinRate(double wz, double az) const {
    if (wz != 0.0) return az - std::copysign(spinW, wz);
    return std::abs(az) <= spinW ? 0.0 : az - std::copysign(spinW, az);
  }

  Deriv deriv(const BallState& b, double t, const StepRef* ref = nullptr, unsigned leanOn = 0) const {
    const Accel e = accel(b, t);
    Deriv d;
    switch (b.phase) {
      case Phase::Sliding: {
        // the cloth friction mu m g against the slip; past zero slip along the start direction
        // (or with the direction held) it keeps that direction: the event stops it
        const Vec2 u = slip(b, R);
        Vec2 dir = Vec2::Zero();
        if (ref && ref->slipDir.squaredNorm() > 0.0 && (ref->slipFrozen || !(u.dot(ref->slipDir) > 0.0)))
          dir = ref->slipDir;
        else if (const double un = u.norm(); un > 0.0) dir = u / un;
        d.a = e.a - slideA * dir;
        d.alpha = e.alpha + slideW * Vec3(-dir.y(), dir.x(), 0.0);  // (0, 0, -R) x f / I
        break;
      }
      case Phase::Rolling: {
        double s = b.v.norm();
        Vec2 dir = s > 0.0 ? Vec2(b.v / s) : e.a.normalized();
        if (ref && ref->dir.squaredNorm() > 0.0 && (ref->frozen || !(b.v.dot(ref->dir) > 0.0))) dir = ref->dir;
        if (!dir.allFinite()) dir.setZero();
        // the rolling resistance M_R against `dir` (Han Eq. 7/8) adds a deceleration and the spin
        // that keeps the rolling
        d = uniform ? uniformRoll : rollingFree(e);
        d.a -= rollA * dir;
        d.alpha += rollW * Vec3(dir.y(), -dir.x(), 0.0);
        break;
      }
      case Phase::Spinning:
      case Phase::Stationary: break;
    }
    // the effects' torque on wz less the spin friction M_z (Han Eq. 1, 5); static once wz is zero
    const double az = e.alpha.z();
    d.alpha.z() = az;
    const bool onCloth = b.phase == Phase::Sliding || b.phase == Phase::Rolling;
    if (ref && ref->wzSign != 0.0 && (onCloth || b.phase == Phase::Spinning))
      d.alpha.z() -= ref->wzSign * spinW;  // past zero: continued, the event stops it
    else d.alpha.z() = spinRate(b.w.z(), az);
    // a cushion the ball leans on takes the acceleration against it; a rolling ball's spin
    // follows its acceleration
    if (leanOn) {
      const Vec2 a = carried(d.a, leanOn);
      if (a != d.a && b.phase == Phase::Rolling) setRollingSpin(d.alpha, a, R);
      d.a = a;
    }
    return d;
  }

  // --- one Dormand-Prince step of a moving ball ----------------------------------------------

  struct Stage {
    Vec2 dp, dv;
    Vec3 dw;
  };

  Stage f(const BallState& b, double t, const StepRef* ref, unsigned leanOn) const {
    const Deriv d = deriv(b, t, ref, leanOn);
    Stage s{b.v, d.a, d.alpha};
    if (b.phase == Phase::Spinning || b.phase == Phase::Stationary) s.dp.setZero(), s.dv.setZero();
    return s;
  }

  // whether the right-hand side of ball b is the same for every state of a step with the
  // directions `ref` under a uniform push: the friction's direction is held (a slow slide or
  // roll, stepRef) or there is none (spinning in place); the spin friction keeps its sign
  static bool holdsEveryDirection(const BallState& b, const StepRef& ref) {
    switch (b.phase) {
      case Phase::Sliding: return ref.slipFrozen;
      case Phase::Rolling: return ref.frozen;
      case Phase::Spinning: return true;
      case Phase::Stationary: return false;
    }
    return false;
  }

  // o = b + h sum_i c[i] k[i] in p, v and w (phase and orientation those of b)
  template <size_t N>
  static void combine(BallState& o, const BallState& b, double hh, const std::array<double, N>& c, const Stage* k) {
    o.phase = b.phase;
    o.p = b.p, o.v = b.v, o.w = b.w;
    for (size_t i = 0; i < N; ++i) {
      if (c[i] == 0.0) continue;
      const double s = hh * c[i];
      o.p += s * k[i].dp;
      o.v += s * k[i].dv;
      o.w += s * k[i].dw;
    }
  }

  // advances ball b by step hh from time t into `out` and returns the error estimate; `start`
  // is the knot at (t, b): its derivative is the first stage unless the step freezes a
  // direction; `end` receives the derivative at the step's end (the seventh stage)
  double rkStep(const BallState& b, double t, double hh, BallState& out, unsigned leanOn, const Knot& start,
                Deriv& end) const {
    const StepRef ref = stepRef(b, t, hh, leanOn);
    auto f = [&](const BallState& x, double tt) { return this->f(x, tt, &ref, leanOn); };
    // a step that holds every direction under a uniform push: the right-hand side is one
    // constant over the step, so the step is its exact quadratic, with no error to estimate
    if (uniform && holdsEveryDirection(b, ref)) {
      const Stage k = f(b, t);
      out.phase = b.phase, out.q = b.q;
      out.p = b.p + hh * k.dp + (0.5 * hh * hh) * k.dv;
      out.v = b.v + hh * k.dv;
      out.w = b.w + hh * k.dw;
      end = {k.dv, k.dw};
      return 0.0;
    }
    if (uniform && !leanOn && (b.phase == Phase::Sliding || b.phase == Phase::Rolling))
      return dormandPrince(b, t, hh, out, start, ref, end, uniformStages(b, ref));
    return dormandPrince(b, t, hh, out, start, ref, end, f);
  }

  // The stages of a sliding or rolling ball under uniform effects that leans on no cushion:
  // deriv() with `ref`, the same numbers, with all that stays the same over the step (the push,
  // the spin friction's sign) taken once, so that a stage only finds the friction's direction.
  struct UniformStages {
    const General& g;
    const StepRef& ref;
    bool sliding;
    Deriv base;         // the derivative less the friction along its direction
    double dirA, dirW;  // the friction's deceleration and spin rate per unit direction
    Stage operator()(const BallState& x, double) const {
      Vec2 dir = Vec2::Zero();
      if (sliding) {
        const Vec2 u = slip(x, g.R);
        if (ref.slipDir.squaredNorm() > 0.0 && (ref.slipFrozen || !(u.dot(ref.slipDir) > 0.0))) dir = ref.slipDir;
        else if (const double un = u.norm(); un > 0.0) dir = u / un;
      } else {
        const double s = x.v.norm();
        dir = s > 0.0 ? Vec2(x.v / s) : g.uniformAccel.a.normalized();
        if (ref.dir.squaredNorm() > 0.0 && (ref.frozen || !(x.v.dot(ref.dir) > 0.0))) dir = ref.dir;
        if (!dir.allFinite()) dir.setZero();
      }
      Stage k{x.v, base.a - dirA * dir, base.alpha + dirW * Vec3(-dir.y(), dir.x(), 0.0)};
      k.dw.z() = ref.wzSign != 0.0 ? base.alpha.z() : g.spinRate(x.w.z(), base.alpha.z());
      return k;
    }
  };
  UniformStages uniformStages(const BallState& b, const StepRef& ref) const {
    const bool sliding = b.phase == Phase::Sliding;
    UniformStages st{*this,
                     ref,
                     sliding,
                     sliding ? Deriv{uniformAccel.a, uniformAccel.alpha} : uniformRoll,
                     sliding ? slideA : rollA,
                     sliding ? slideW : -rollW};
    const double az = uniformAccel.alpha.z();
    st.base.alpha.z() = ref.wzSign != 0.0 ? az - ref.wzSign * spinW : az;
    return st;
  }

  // one Dormand-Prince step with the stage derivatives f(state, t); see rkStep
  template <class F>
  double dormandPrince(const BallState& b, double t, double hh, BallState& out, const Knot& start, const StepRef& ref,
                       Deriv& end, F&& f) const {
    std::array<Stage, 7> k;
    const bool still = b.phase == Phase::Spinning || b.phase == Phase::Stationary;
    // the start's derivative, unless a frozen direction makes the right-hand side differ there
    if (!ref.frozen && !ref.slipFrozen) k[0] = {still ? Vec2(Vec2::Zero()) : b.v, start.a, start.alpha};
    else k[0] = f(b, t);
    BallState y;
    combine<1>(y, b, hh, {1.0 / 5}, k.data());
    k[1] = f(y, t + hh / 5);
    combine<2>(y, b, hh, {3.0 / 40, 9.0 / 40}, k.data());
    k[2] = f(y, t + 3 * hh / 10);
    combine<3>(y, b, hh, {44.0 / 45, -56.0 / 15, 32.0 / 9}, k.data());
    k[3] = f(y, t + 4 * hh / 5);
    combine<4>(y, b, hh, {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729}, k.data());
    k[4] = f(y, t + 8 * hh / 9);
    combine<5>(y, b, hh, {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656}, k.data());
    k[5] = f(y, t + hh);
    combine<6>(out, b, hh, {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}, k.data());
    out.q = b.q;
    k[6] = f(out, t + hh);
    end = {k[6].dv, k[6].dw};
    // difference of the 5th- and 4th-order solutions
    constexpr double e[7] = {71.0 / 57600, 0.0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
    Vec2 ep = Vec2::Zero(), ev = Vec2::Zero();
    Vec3 ew = Vec3::Zero();
    for (int i = 0; i < 7; ++i)
      ep += e[i] * k[size_t(i)].dp, ev += e[i] * k[size_t(i)].dv, ew += e[i] * k[size_t(i)].dw;
    return hh * std::max({ep.cwiseAbs().maxCoeff(), ev.cwiseAbs().maxCoeff(), R * ew.cwiseAbs().maxCoeff()});
  }

  // after a step: keep a leaning ball on its cushion and a rolling ball exactly on the no-slip
  // manifold
  void project(BallState& b, unsigned leanOn) const {
    b.v = carried(b.v, leanOn);
    for (Cushion c : kCushions)
      if (leanOn & cushionBit(c)) keepOnNose(model.table, R, c, b.p);
    if (b.phase == Phase::Rolling) setRollingSpin(b.w, b.v, R);
  }

  // --- events on the dense output ------------------------------------------------------------

  enum class Kind { None, PhaseEnd, SpinZero, CushionHit, PairHit };
  struct Found {
    double t = kInf;
    Kind kind = Kind::None;
    int i = -1, j = -1;
    Cushion c = Cushion::Bottom;
  };

  // first t in (t0, t1] where g goes from > 0 to <= 0, sampled at `samples` points; the bracket
  // [lo, hi] (g(lo) > 0 >= g(hi)) is then narrowed by regula falsi with the Illinois rule (the
  // end that stays has its value halved, so both ends converge) and hi returned: never after the
  // crossing
  template <class G>
  static double firstCrossing(G&& g, double t0, double t1, int samples) {
    double prevT = t0, prevG = g(t0);
    for (int k = 1; k <= samples; ++k) {
      double t = t0 + (t1 - t0) * k / samples;
      double gv = g(t);
      if (prevG > 0.0 && gv <= 0.0) {
        double lo = prevT, hi = t, glo = prevG, ghi = gv;
        int side = 0;  // which end stayed last: -1 lo, +1 hi
        for (int it = 0; it < kTune.bisectMax && hi - lo > kTune.bisectRel * std::max(1.0, hi); ++it) {
          double mid = glo - ghi > 0.0 ? lo + (hi - lo) * (glo / (glo - ghi)) : 0.5 * (lo + hi);
          if (!(mid > lo && mid < hi)) mid = 0.5 * (lo + hi);
          const double gm = g(mid);
          if (gm > 0.0) {
            lo = mid, glo = gm;
            if (side == +1) ghi *= 0.5;
            side = +1;
          } else {
            hi = mid, ghi = gm;
            if (side == -1) glo *= 0.5;
            side = -1;
          }
        }
        return hi;
      }
      prevT = t, prevG = gv;
    }
    return kInf;
  }

  // whether c[0] + c[1] s + c[2] s^2 + c[3] s^3 stays positive on [0, 1], by a bound with a
  // margin far above rounding (then no sample of it can be <= 0)
  static bool staysPositive(const std::array<double, 4>& c) {
    const double spread = std::abs(c[1]) + std::abs(c[2]) + std::abs(c[3]);
    return c[0] - spread > 1e-9 * (std::abs(c[0]) + spread);
  }

  // the largest value of the centre's component along a cushion normal over the step (the
  // normals are the axes, so the box gives it exactly)
  static double reachTowards(const Cubic& c, Cushion cu) {
    switch (cu) {
      case Cushion::Bottom: return -c.lo.y();
      case Cushion::Right: return c.hi.x();
      case Cushion::Top: return c.hi.y();
      case Cushion::Left: return -c.lo.x();
    }
    return kInf;
  }

  // the earliest event of the step [t0, t1] on the dense output of every ball
  Found findEvent(double t0, double t1) const {
    Found best;
    auto consider = [&](double t, Kind kind, int i, int j, Cushion c = Cushion::Bottom) {
      if (t < best.t) best = {t, kind, i, j, c};
    };
    for (int i = 0; i < n; ++i) {
      const BallState& b0 = k0[size_t(i)].s;
      if (!moving(b0)) continue;
      const Cubic& c = dense[size_t(i)];
      // phase ends: slip, speed or spin through zero along their direction at the step start
      if (b0.phase == Phase::Sliding) {
        const Vec2 uStart = slip(b0, R);
        const double un = uStart.norm();
        if (un < kTune.rollingSlip) {
          consider(t0, Kind::PhaseEnd, i, -1);
          continue;
        }
        const Vec2 u0 = uStart / un;
        std::array<double, 4> along;
        for (size_t k = 0; k < 4; ++k)
          along[k] = Vec2(c.v[k].x() - R * c.w[k].y(), c.v[k].y() + R * c.w[k].x()).dot(u0);
        auto slipAlong = [&](double t) {
          const Vec2 v = c.vel(t);
          const Vec3 w = c.spin(t);
          return Vec2(v.x() - R * w.y(), v.y() + R * w.x()).dot(u0);
        };
        if (!staysPositive(along))
          consider(firstCrossing(slipAlong, t0, t1, kTune.phaseSamples), Kind::PhaseEnd, i, -1);
      } else if (b0.phase == Phase::Rolling && b0.v.norm() > 0.0) {
        const Vec2 v0 = b0.v.normalized();
        const std::array<double, 4> along = {c.v[0].dot(v0), c.v[1].dot(v0), c.v[2].dot(v0), c.v[3].dot(v0)};
        if (!staysPositive(along))
          consider(firstCrossing([&](double t) { return c.vel(t).dot(v0); }, t0, t1, kTune.phaseSamples),
                   Kind::PhaseEnd, i, -1);
        // the cloth will hold it: at rest once this slow (|v| >= |v[0]| - |v[1]| - ... bounds it;
        // so does the same with the largest component of v[0] and the sums of the others', which
        // needs no square root and mostly suffices)
        const double slowBox = c.v[0].cwiseAbs().maxCoeff() -
            (c.v[1].cwiseAbs().sum() + c.v[2].cwiseAbs().sum() + c.v[3].cwiseAbs().sum());
        const double slowest = slowBox > 2.0 * kClothHold.stopSpeed
            ? slowBox
            : c.v[0].norm() - c.v[1].norm() - c.v[2].norm() - c.v[3].norm();
        if (!(slowest > 2.0 * kClothHold.stopSpeed) && held(b0, t0, lean[size_t(i)])) {
          if (b0.v.norm() < kClothHold.stopSpeed) consider(t0, Kind::PhaseEnd, i, -1);
          else
            consider(firstCrossing([&](double t) { return c.vel(t).norm() - kClothHold.stopSpeed; }, t0, t1,
                                   kTune.phaseSamples),
                     Kind::PhaseEnd, i, -1);
        }
      }
      if (b0.w.z() != 0.0) {
        const double sg = b0.w.z() > 0 ? 1.0 : -1.0;
        const std::array<double, 4> wz = {sg * c.w[0].z(), sg * c.w[1].z(), sg * c.w[2].z(), sg * c.w[3].z()};
        if (!staysPositive(wz))
          consider(firstCrossing([&](double t) { return sg * c.spin(t).z(); }, t0, t1, kTune.spinSamples),
                   b0.phase == Phase::Spinning ? Kind::PhaseEnd : Kind::SpinZero, i, -1);
      }
      if (b0.phase == Phase::Spinning) continue;
      // cushions: the gap to each nose line, unless the box around the path stays inside all four
      // (the test below, for every cushion at once)
      if (c.lo.y() > -noseDist[size_t(Cushion::Bottom)] && c.hi.x() < noseDist[size_t(Cushion::Right)] &&
          c.hi.y() < noseDist[size_t(Cushion::Top)] && c.lo.x() > -noseDist[size_t(Cushion::Left)])
        continue;
      for (Cushion cu : kCushions) {
        if (lean[size_t(i)] & cushionBit(cu)) continue;  // carried, not hit
        const Vec2& nrm = noseNormal(cu);
        const double D = noseDist[size_t(cu)];
        if (D - reachTowards(c, cu) > 0.0) continue;  // the gap stays open over the whole step
        auto gap = [&](double t) { return D - c.pos(t).dot(nrm); };
        const double g0 = gap(t0);
        if (g0 <= 0.0 && b0.v.dot(nrm) > 0.0) {
          consider(t0, Kind::CushionHit, i, -1, cu);
          continue;
        }
        // a crossing counts only while the ball approaches the cushion: a ball that slides
        // along the nose after a plastic contact (normal speed exactly zero) has no new hit
        // A ball leaving the nose that a push brings back within the step: its gap starts at
        // zero or a rounding below it (the contact is located to the first instant the gap is
        // not positive), so it is measured from its start, and the search starts just after t0,
        // where the ball has moved out.
        auto rel = [&](double t) { return gap(t) - std::min(g0, 0.0); };
        // (a step longer than maxStep gets as many more samples, so they are never further apart:
        // a sliding ball's curved path can dip into a cushion and out between two of them)
        const int samples =
            std::max(kTune.cushionSamples, int(std::ceil(kTune.cushionSamples * (t1 - t0) / gopt.maxStep)));
        const double tc = firstCrossing(rel, g0 > 0.0 ? t0 : t0 + kTune.leaveOffset * (t1 - t0), t1, samples);
        if (tc < kInf && c.vel(tc).dot(nrm) > 0.0) consider(tc, Kind::CushionHit, i, -1, cu);
      }
    }
    // pairs
    const double twoR = 2.0 * R;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const BallState &a0 = k0[size_t(i)].s, &b0 = k0[size_t(j)].s;
        if (!moving(a0) && !moving(b0)) continue;
        const Cubic &ca = dense[size_t(i)], &cb = dense[size_t(j)];
        // the boxes around both paths further apart than 2R: no contact
        const Vec2 apart = (ca.lo - cb.hi).cwiseMax(cb.lo - ca.hi).cwiseMax(0.0);
        if (apart.squaredNorm() > twoR * twoR) continue;
        // the relative position as a cubic; apart by more than its reach over the whole step:
        // no contact
        std::array<Vec2, 4> d;
        for (size_t k = 0; k < 4; ++k) d[k] = cb.p[k] - ca.p[k];
        if (d[0].norm() - (d[1].norm() + d[2].norm() + d[3].norm()) > twoR) continue;
        auto dist2 = [&](double t) { return Cubic::eval(d, ca.s(t)).squaredNorm() - twoR * twoR; };
        const Vec2 d0 = b0.p - a0.p;
        const double q0 = dist2(t0);
        if (q0 <= 0.0 && (a0.v - b0.v).dot(d0) > 0.0) {
          consider(t0, Kind::PairHit, i, j);
          continue;
        }
        // samples at most R/4 of relative travel apart: a graze deeper than about R/256
        // (0.1 mm) cannot fall between two of them
        const double relTravel =
            ((k1[size_t(j)].s.p - b0.p) - (k1[size_t(i)].s.p - a0.p)).norm() + (b0.v - a0.v).norm() * (t1 - t0);
        const int samples =
            std::clamp(int(std::ceil(relTravel / (0.25 * R))), kTune.pairSamplesMin, kTune.pairSamplesMax);
        auto relDist2 = [&](double t) { return dist2(t) - std::min(q0, 0.0); };  // as at a cushion
        const double tc = firstCrossing(relDist2, q0 > 0.0 ? t0 : t0 + kTune.leaveOffset * (t1 - t0), t1, samples);
        if (tc < kInf) {  // only an approach is a contact (as at a cushion)
          if ((ca.vel(tc) - cb.vel(tc)).dot(cb.pos(tc) - ca.pos(tc)) > 0.0) consider(tc, Kind::PairHit, i, j);
        }
      }
    return best;
  }

  // --- the shot's record ---------------------------------------------------------------------

  void log(EventType type, int ball, int other, const Vec2& p, double speed = 0.0, Cushion c = Cushion::Bottom) {
    logEvent(shot, model.table, now, type, ball, other, p, speed, c);
  }

  Knot knot(int i) const {
    const Deriv d = deriv(balls[size_t(i)], now, nullptr, lean[size_t(i)]);
    Knot k{now, balls[size_t(i)], d.a, d.alpha};
    if (!moving(k.s) || k.s.phase == Phase::Spinning) k.a.setZero();
    return k;
  }
  void pushKnot(int i) {
    shot.knots[size_t(i)].push_back(knot(i));
    knotLean[size_t(i)] = lean[size_t(i)];
  }
  // the knot of ball i now into k: its last one when that was taken of this very state
  void knotNow(int i, Knot& k) const {
    const Knot& last = shot.knots[size_t(i)].back();
    const BallState& b = balls[size_t(i)];
    if (last.t == now && knotLean[size_t(i)] == lean[size_t(i)] && last.s.phase == b.phase && last.s.p == b.p &&
        last.s.v == b.v && last.s.w == b.w)
      k = last;
    else k = knot(i);
  }

  void record(int i) {
    pushKnot(i);
    recordSegment(shot, i, now, balls[size_t(i)]);
  }

  void release(int i) {
    // a resting ball pushed harder than the cloth holds it starts to roll
    BallState& b = balls[size_t(i)];
    releaseIfPushed(b, [&] { return held(b, now, lean[size_t(i)]); });
  }

  // --- the stages of the loop ----------------------------------------------------------------

  void start(const State& initial) {
    n = int(initial.balls.size());
    now = initial.t;
    balls = initial.balls;
    lean.assign(size_t(n), 0u);
    knotLean.assign(size_t(n), 0u);
    next.resize(size_t(n));
    k0.resize(size_t(n));
    k1.resize(size_t(n));
    dense.resize(size_t(n));
    shot.ids = initial.ids;
    shot.paths.assign(size_t(n), {});
    shot.knots.assign(size_t(n), {});
    for (auto& k : shot.knots) k.reserve(kTune.knotsReserved);
    shot.final = initial;
    for (int i = 0; i < n; ++i) {
      classify(model, balls[size_t(i)]);
      release(i);
      record(i);
    }
    if (opt.strikeBall >= 0 && opt.strikeBall < n)
      log(EventType::Strike, opt.strikeBall, -1, balls[size_t(opt.strikeBall)].p);
  }

  // a ball leaves a cushion it leans on once the push turns away or it moves off
  void leaveCushions() {
    for (int i = 0; i < n; ++i) {
      unsigned& L = lean[size_t(i)];
      if (!L || !moving(balls[size_t(i)])) continue;
      const Deriv free = deriv(balls[size_t(i)], now);
      for (Cushion c : kCushions)
        if ((L & cushionBit(c)) && leavesCushion(free.a, balls[size_t(i)].v, c)) L &= ~cushionBit(c);
    }
  }

  // the longest step now: GeneralOptions::maxStep while a ball rolls slower than slowSpeed (it
  // holds its direction over the step, stepRef, an error that grows with the step) or slides
  // (longer sliding steps once ended a slide with slip left, docs/physics.md: cause not found);
  // freeStepFactor times that otherwise
  double longestStep() const {
    for (const BallState& b : balls) {
      if (b.phase == Phase::Rolling && b.v.norm() < kTune.slowSpeed) return gopt.maxStep;
      if (b.phase == Phase::Sliding) return gopt.maxStep;
    }
    return kTune.freeStepFactor * gopt.maxStep;
  }

  // one error-controlled step of all moving balls from the start knots k0 into next and k1;
  // returns its length
  double step(double tEnd) {
    // a resting ball's knot needs no derivative: nothing reads it
    for (int i = 0; i < n; ++i)
      if (moving(balls[size_t(i)])) knotNow(i, k0[size_t(i)]);
      else k0[size_t(i)] = {now, balls[size_t(i)], Vec2::Zero(), Vec3::Zero()};
    double hh = std::min({h, longestStep(), tEnd - now});
    Deriv endDeriv;
    for (;;) {
      double err = 0.0;
      for (int i = 0; i < n; ++i) {
        Knot& e = k1[size_t(i)];
        e.t = now + hh;
        if (!moving(balls[size_t(i)])) {
          next[size_t(i)] = balls[size_t(i)];
          continue;
        }
        err =
            std::max(err, rkStep(balls[size_t(i)], now, hh, next[size_t(i)], lean[size_t(i)], k0[size_t(i)], endDeriv));
        e.a = endDeriv.a, e.alpha = endDeriv.alpha;
      }
      if (err <= gopt.tol || hh < kTune.minStep) {
        // (an error far below the tolerance, as a held step's zero, grows the step by growMax:
        // no power needed)
        constexpr double r = kTune.growMax / kTune.safety, kFarBelow = 2.0 * r * r * r * r * r;
        h = hh *
            (err * kFarBelow <= gopt.tol
                 ? kTune.growMax
                 : std::min(kTune.growMax, kTune.safety * std::pow(gopt.tol / std::max(err, 1e-300), 0.2)));
        break;
      }
      hh *= std::max(kTune.shrinkMin, kTune.safety * std::pow(gopt.tol / err, 0.2));
    }
    // the end knots (with the same continuation as the step) and the dense output
    for (int i = 0; i < n; ++i) {
      Knot& e = k1[size_t(i)];
      e.s = next[size_t(i)];
      if (!moving(next[size_t(i)]) || next[size_t(i)].phase == Phase::Spinning) e.a.setZero();
      if (moving(balls[size_t(i)])) dense[size_t(i)].set(k0[size_t(i)], e);
      else dense[size_t(i)].rest(balls[size_t(i)], now, hh);
    }
    return hh;
  }

  // ends the step at t: redone to t when an event cut it short, then projected and recorded
  void finishStep(double t, bool cut) {
    if (cut) {
      const double he = t - now;
      Deriv unused;
      for (int i = 0; i < n; ++i)
        if (moving(balls[size_t(i)]) && he > 0.0)
          rkStep(balls[size_t(i)], now, he, next[size_t(i)], lean[size_t(i)], k0[size_t(i)], unused);
        else next[size_t(i)] = balls[size_t(i)];
    }
    now = t;
    for (int i = 0; i < n; ++i) {
      if (moving(balls[size_t(i)])) project(next[size_t(i)], lean[size_t(i)]);
      balls[size_t(i)] = next[size_t(i)];
    }
  }

  // resolves the event found at `now` and logs it
  void resolve(const Found& ev) {
    switch (ev.kind) {
      case Kind::PhaseEnd: {
        BallState& b = balls[size_t(ev.i)];
        const EventType type = endPhase(model, b);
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
        const Vec2& nrm = noseNormal(ev.c);
        double vn = b.v.dot(nrm);
        const bool slow = leansOnArrival(vn, deriv(b, now).a.dot(nrm));
        if (!slow) vn = resolveCushionContact(model, b, ev.c);
        // too slow to bounce, or an impact that left (almost) no rebound, while the push goes
        // on: it leans on the cushion
        if (slow || leansAfterImpact(b.v.dot(nrm), deriv(b, now).a.dot(nrm))) {
          b.v -= b.v.dot(nrm) * nrm;
          lean[size_t(ev.i)] |= cushionBit(ev.c);
          classify(model, b);
        } else {
          lean[size_t(ev.i)] &= ~cushionBit(ev.c);
        }
        // on the nose line (the contact is found to rounding, and a ball that leaves from
        // inside would be measured from there)
        keepOnNose(model.table, R, ev.c, b.p);
        release(ev.i);
        record(ev.i);
        log(EventType::BallCushion, ev.i, -1, b.p, vn, ev.c);
        break;
      }
      case Kind::PairHit: {
        BallState &a = balls[size_t(ev.i)], &b = balls[size_t(ev.j)];
        const Vec2 aa = deriv(a, now, nullptr, lean[size_t(ev.i)]).a, ab = deriv(b, now, nullptr, lean[size_t(ev.j)]).a;
        BallContactOutcome o =
            resolveBallContact(model, a, b, moving(a) ? aa : Vec2::Zero(), moving(b) ? ab : Vec2::Zero());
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
  }

  // --- the loop ------------------------------------------------------------------------------

  void run(const State& initial) {
    start(initial);
    int events = 0;
    long steps = 0;
    const double tEnd = initial.t + opt.maxTime;
    while (std::any_of(balls.begin(), balls.end(), moving)) {
      if (now >= tEnd) {
        ++shot.final.warnings.timeCap;
        break;
      }
      if (++steps > kTune.maxSteps || events > opt.maxEvents) {
        ++shot.final.warnings.eventCap;
        break;
      }
      leaveCushions();
      const double t1 = now + step(tEnd);
      const Found ev = findEvent(now, t1);
      const bool cut = ev.kind != Kind::None && ev.t < t1;
      finishStep(cut ? ev.t : t1, cut);
      if (!cut) {
        for (int i = 0; i < n; ++i)
          if (moving(balls[size_t(i)])) pushKnot(i);
        continue;
      }
      ++events;
      // left limits; a resting ball gets one too, so that its dense output stays at rest up to
      // the instant it is hit
      for (int i = 0; i < n; ++i)
        if (moving(balls[size_t(i)]) || shot.knots[size_t(i)].back().t < now) pushKnot(i);
      resolve(ev);
      h = std::max(h, kTune.restartStep);
      bool finite = true;
      for (const BallState& b : balls) finite = finite && b.p.allFinite() && b.v.allFinite() && b.w.allFinite();
      if (!finite) {
        ++shot.final.warnings.nonFinite;
        break;
      }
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

Simulation evolveGeneral(const Model& model, const State& initial, const EvolveOptions& opt,
                         const GeneralOptions& gopt) {
  validatePlacement(model, initial, "");
  Simulation shot;
  General g(model, opt, gopt, shot);
  g.run(initial);
  return shot;
}

}  // namespace carom
