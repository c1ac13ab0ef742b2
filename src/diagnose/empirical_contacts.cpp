// Cushion and ball-ball contacts measured from the tracks (empirical.h).
//
// detectEvents() finds the contacts and their times; here each side of a contact is fitted over
// at most `contactWindow` seconds, cut short at the ball's neighbouring contacts, with the
// cloth in the fit (fitContactSide, local_fit.h): before the contact the ball rolls up to it and
// may have slid earlier, after it the ball slides at mu g in a direction the data choose and
// then rolls. Samples on the nose (closer than `noseGuard` to the contact line within a frame of
// the contact) are left out. The contact time is refined once: the mean of where the incoming
// and outgoing fits cross the contact line. Then the sides are joined: the better-read side
// gives the time it reaches the contact line and its point there, and the other is refitted
// through that point (the centre does not jump at an impact; without the pin the outgoing slide's
// direction and length traded with the velocity). A ball with no sample for two spacings before a
// ball-ball contact was at rest (the tracker keeps a point only when the ball moved).
// Failure modes: two contacts closer than the guard (a corner) leave too few samples and give
// no velocity; a slow rebound (under about 0.3 m/s) slides through most of its window and its
// direction is read to several degrees only.
#include <algorithm>
#include <cmath>

#include "carom/diagnose/detect_events.h"
#include "carom/diagnose/empirical.h"
#include "carom/physics/contact.h"
#include "carom/physics/cushion_geometry.h"
#include "carom/physics/impact.h"
#include "carom/physics/motion.h"
#include "diagnose/empirical_common.h"
#include "diagnose/local_fit.h"

namespace carom::empirical {
namespace {
struct NoseCtx {
  const Model* model;
  Cushion c;
  double tc, spacing, guard;
};

bool offTheNose(const TrackSample& s, const void* ctx) {
  const auto& k = *static_cast<const NoseCtx*>(ctx);
  return !(std::abs(s.t - k.tc) < k.spacing && contactDistance(*k.model, k.c, s.p) < k.guard);
}

// the measured velocity on one side of time tc over [lo, hi]
SideVelocity sideVelocity(const Track& tr, double lo, double hi, double tc, double sigma, const Model& model,
                          const EmpiricalTuning& tu, const NoseCtx* nose, LocalFit* fitOut = nullptr,
                          const Vec2* anchor = nullptr, const Vec2& anchorSigma = Vec2::Zero()) {
  SideVelocity sv;
  std::vector<TrackSample> sel;
  const auto& s = tr.samples;
  for (auto it = std::lower_bound(s.begin(), s.end(), lo, [](const TrackSample&a, double x) { return a.t < x; });
       it != s.end() && it->t <= hi; ++it)
    if (!nose || offTheNose(*it, nose)) sel.push_back(*it);
  const LocalFit f = fitContactSide(sel, tc, sigma, model.slideDecel(), model.rollDecel(), lo >= tc - 1e-6,
                                    tu.clothScalePenalty, anchor, anchorSigma, tu.clothScale);
  if (fitOut) *fitOut = f;
  if (!f.ok || f.n < tu.minContactSamples) return sv;
  sv.ok = true;
  sv.v = f.v;
  sv.sigma = f.sigmaV;
  sv.samples = f.n;
  sv.rss = f.rms * f.rms * 2.0 * f.n;
  return sv;
}

// the model's post-impact state with rolling spin, and Han's law with constants e and mu
BallState rollingBall(const Vec2& p, const Vec2& v, double R) {
  BallState b;
  b.p = p;
  b.v = v;
  setRollingSpin(b.w, v, R);
  b.phase = v.norm() > 0 ? Phase::Rolling : Phase::Stationary;
  return b;
}

Vec2 hanOut(const Model& model, const Vec2& vin, const Vec3& win, double e, double mu, const Vec2& n,
            bool* sticking = nullptr) {
  Vec2 v = vin;
  Vec3 w = win;
  const CushionImpactInfo info = hanCushionImpact(model.ball, model.params.eps, e, mu, v, w, n);
  if (sticking) *sticking = info.sticking;
  return v;
}

// Han's sticking threshold for this incoming state and restitution: the least mu whose friction
// stops the slip during the impact (Eq. 20 with mu, docs/conventions.md §3),
// mu* = |s0| / (A P_n) = (2/7) |s0| / ((1 + e) c0); infinite when the contact point does not approach
double stickingThreshold(const Model& model, const Vec2& vin, const Vec3& win, double e, const Vec2& n) {
  const CushionContactPoint cp = cushionContactPoint(model.ball.R, model.params.eps, n);
  const Vec3 va = Vec3(vin.x(), vin.y(), 0.0) + win.cross(cp.r);
  const double c0 = va.dot(cp.nc);
  if (!(c0 > 0.0)) return INFINITY;
  return (2.0 / 7.0) * (va - c0 * cp.nc).norm() / ((1.0 + e) * c0);
}

// The constant e and mu of Han's law that reproduce vout from vin (spin wIn), as a profile over
// mu: for each mu on a grid the best e (a grid, then golden section), then the least cost refined
// around the best mu. Han's law sticks for every mu above the threshold mu*(e) and gives the same
// rebound there, so the profile is flat above it and a contact only tells mu when sliding fits
// the data significantly better than sticking does: by more than `muSlideEvidence` variances of
// the velocity difference (noise of in and out). Otherwise the contact sticks, its e is the
// sticking fit's and mu only has a lower bound, the threshold mu* of that fit (a point at the edge
// of the flat part read as a value was what pulled the fitted mu(theta) down to half the truth).
// The mu's 1-sigma (of the value or of the bound) is the half-width of the profile within one
// variance of its least cost.
void invertCushion(const Model& model, MeasuredCushionContact& k, const Vec2& n, const EmpiricalTuning& tu) {
  auto cost = [&](double e, double mu) { return (hanOut(model, k.in.v, k.wIn, e, mu, n) - k.out.v).squaredNorm(); };
  // the best e for a given mu, and its cost
  auto bestE = [&](double mu, double& eOut) {
    double be = 0.5, bc = 1e300;
    for (int i = 0; i <= 20; ++i)
      if (const double c = cost(i / 20.0, mu); c < bc) bc = c, be = i / 20.0;
    double a = std::max(be - 0.05, 0.0), b = std::min(be + 0.05, 1.0);
    for (int it = 0; it < 30; ++it) {
      const double m1 = a + 0.382 * (b - a), m2 = a + 0.618 * (b - a);
      if (cost(m1, mu) < cost(m2, mu)) b = m2;
      else a = m1;
    }
    eOut = 0.5 * (a + b);
    return cost(eOut, mu);
  };
  // the profile over mu, and the sticking fit (a friction no slip outlasts)
  constexpr int kSteps = 120;
  constexpr double kMuMax = 1.2, kStick = 1e6;
  double prof[kSteps + 1], es[kSteps + 1];
  int bi = 0;
  for (int j = 0; j <= kSteps; ++j) {
    prof[j] = bestE(kMuMax * j / kSteps, es[j]);
    if (prof[j] < prof[bi]) bi = j;
  }
  double eStick;
  const double cStick = bestE(kStick, eStick);
  double bm = kMuMax * bi / kSteps, be = es[bi], bc = prof[bi];
  {
    double a = std::max(bm - kMuMax / kSteps, 0.0), b = std::min(bm + kMuMax / kSteps, kMuMax);
    for (int it = 0; it < 30; ++it) {
      double e1, e2;
      const double m1 = a + 0.382 * (b - a), m2 = a + 0.618 * (b - a);
      if (bestE(m1, e1) < bestE(m2, e2)) b = m2;
      else a = m1;
    }
    double e;
    const double c = bestE(0.5 * (a + b), e);
    if (c < bc) bc = c, bm = 0.5 * (a + b), be = e;
  }
  // the variance of the velocity difference, per component
  const double var = std::max(k.in.sigma * k.in.sigma + k.out.sigma * k.out.sigma, 1e-10);
  double lo = bm, hi = bm;
  for (int j = 0; j <= kSteps; ++j)
    if (prof[j] <= bc + var) lo = std::min(lo, kMuMax * j / kSteps), hi = std::max(hi, kMuMax * j / kSteps);
  const bool sliding = cStick - bc > tu.muSlideEvidence * var && bm < stickingThreshold(model, k.in.v, k.wIn, be, n);
  if (sliding) {
    k.e = be, k.mu = bm, k.muLower = false;
    k.muSigma = std::max(0.5 * (hi - lo), kMuMax / kSteps);
  } else {
    k.e = eStick, k.muLower = true;
    k.mu = std::min(stickingThreshold(model, k.in.v, k.wIn, eStick, n), kMuMax);
    k.muSigma = std::max(k.mu - lo, kMuMax / kSteps);
  }
  // e's 1-sigma: the half-width of the e within one variance of the least cost at that mu
  const double muAt = sliding ? bm : kStick, cAt = cost(k.e, muAt);
  double eLo = k.e, eHi = k.e;
  for (int i = 0; i <= 200; ++i)
    if (const double e = i / 200.0; cost(e, muAt) <= cAt + var) eLo = std::min(eLo, e), eHi = std::max(eHi, e);
  k.eSigma = std::max(0.5 * (eHi - eLo), 0.005);
}

// neighbouring contact times of `ball` around t (any kind), for the windows
void neighbours(const std::vector<Event>& ev, int ball, double t, double& prev, double& next) {
  prev = -1e300, next = 1e300;
  for (const Event& e : ev) {
    if (e.ball != ball && e.other != ball) continue;
    if (e.t < t - 1e-9) prev = std::max(prev, e.t);
    if (e.t > t + 1e-9) next = std::min(next, e.t);
  }
}
}  // namespace

MeasuredCushionContact measureCushionContact(const Track& tr, const Event& ev, const std::vector<Event>& all,
                                             const Model& model, double sigma, const EmpiricalTuning& tu,
                                             const CornerSide& corner) {
  MeasuredCushionContact k;
  k.t = ev.t;
  k.ball = ev.ball;
  k.ballId = tr.ball;
  k.cushion = ev.cushion;
  const Vec2 n = cushionNormal(ev.cushion);
  double prev, next;
  neighbours(all, ev.ball, ev.t, prev, next);
  const double spacing = medianSpacing(tr);
  // both sides, each held to pass through the contact point at the contact time (both from
  // locateCushionContacts: the joint fit of the two sides on the contact line): the centre does
  // not jump at an impact, and its coordinate along the normal is the table's, so a sliding or
  // short side cannot trade its velocity for the slide's direction and length
  LocalFit fin, fout;
  const NoseCtx nose{&model, ev.cushion, k.t, 1.01 * spacing, tu.noseGuard + 2.0 * sigma};
  const double lo = std::max(k.t - tu.contactWindow, prev + tu.contactGuard);
  const double hi = std::min(k.t + tu.contactWindow, next - tu.contactGuard);
  const Vec2 anchor = ev.p - n * contactDistance(model, ev.cushion, ev.p);
  const double along = tu.contactAnchor * std::max(sigma, 1e-4);
  const Vec2 as = n.x() != 0.0 ? Vec2(tu.contactLineSigma, along) : Vec2(along, tu.contactLineSigma);
  // a corner's middle side is the corner fit's; the side away from the corner is fitted as any
  // (its guard against the partner, on the other side, does not cut it)
  k.corner = corner.corner;
  k.in = corner.in.ok ? corner.in : sideVelocity(tr, lo, k.t - 1e-9, k.t, sigma, model, tu, &nose, &fin, &anchor, as);
  k.out = corner.out.ok ? corner.out
                        : sideVelocity(tr, k.t + 1e-9, hi, k.t, sigma, model, tu, &nose, &fout, &anchor, as);
  k.p = tr.positionAt(k.t);
  k.p -= n * contactDistance(model, ev.cushion, k.p);
  k.diamond = model.table.diamond(ev.cushion, k.p);
  if (!k.in.ok || !k.out.ok) {
    flagCushionContact(k, tu);
    return k;
  }

  // the cushion frame: n towards the cushion, s along the incoming tangential motion
  const Vec2 tHat(-n.y(), n.x());
  const Vec2 s = k.in.v.dot(tHat) >= 0.0 ? tHat : Vec2(-tHat);
  k.vnIn = k.in.v.dot(n), k.vtIn = k.in.v.dot(s);
  k.vnOut = k.out.v.dot(n), k.vtOut = k.out.v.dot(s);
  k.angleIn = std::atan2(k.vtIn, k.vnIn);
  k.angleOut = std::atan2(k.vtOut, -k.vnOut);
  k.ratio = k.vnIn > 0 ? -k.vnOut / k.vnIn : NAN;

  // rolling spin in until carryStrikeSpin knows better
  k.wIn = rollingBall(k.p, k.in.v, model.ball.R).w;
  predictCushionContact(model, k, tu);
  return k;
}

void predictCushionContact(const Model& model, MeasuredCushionContact& k, const EmpiricalTuning& tu) {
  if (!k.in.ok || !k.out.ok) {
    flagCushionContact(k, tu);
    return;
  }
  const Vec2 n = cushionNormal(k.cushion);
  const Vec2 tHat(-n.y(), n.x());
  const Vec2 s = k.in.v.dot(tHat) >= 0.0 ? tHat : Vec2(-tHat);
  // the model's answer for the same incoming state
  BallState b = rollingBall(k.p, k.in.v, model.ball.R);
  b.w = k.wIn;
  classify(model, b);
  resolveCushionContact(model, b, k.cushion);
  k.vOutModel = b.v;
  k.ratioModel = k.vnIn > 0 ? -b.v.dot(n) / k.vnIn : NAN;
  k.angleOutModel = std::atan2(b.v.dot(s), -b.v.dot(n));
  k.e = k.mu = k.eSigma = k.muSigma = NAN;
  k.muLower = false;
  if (k.vnIn > 0.02 && k.vnOut < 0.0) invertCushion(model, k, n, tu);
  flagCushionContact(k, tu);
}

void flagCushionContact(MeasuredCushionContact& k, const EmpiricalTuning& tu) {
  k.flag.clear();
  if (!k.in.ok || !k.out.ok) {
    k.flag = "side";
    return;
  }
  // the normal rebound ratio and its 1-sigma from both sides' (component) sigmas
  const double sr = std::hypot(k.out.sigma, k.ratio * k.in.sigma) / std::max(k.vnIn, 1e-3);
  if (!(k.vnIn > 0.0) || !std::isfinite(k.ratio) || k.ratio < -tu.flagSigmas * sr ||
      k.ratio > 1.0 + tu.flagSigmas * sr)
    k.flag = "ratio";
  // Han's law gives no rebound above e = 1: an inversion at the top of its range with a ratio
  // beyond what e = 1 gives is a broken reading
  else if (std::isfinite(k.e) && k.e > 1.0 - 1e-3 && k.ratio > k.ratioModel + tu.flagSigmas * sr && k.ratioModel > 0.0)
    k.flag = "e";
}

namespace {
// the throw of the object ball: direction of its velocity change from the line of centres,
// positive towards the tangential part of the relative approach velocity
double throwOf(const Vec2& dv, const Vec2& line, const Vec2& tang) { return std::atan2(dv.dot(tang), dv.dot(line)); }

// the model's object-ball velocity change for the incoming state (the contact's spins) under a
// ball-ball law
Vec2 objectKick(const Model& model, const Law* law, double mu, const BallContact& k, const Vec2& line) {
  BallState b1 = rollingBall(k.pStriker, k.strikerIn.v, model.ball.R);
  BallState b2 = rollingBall(k.pStriker + 2.0 * model.ball.R * line, k.objectIn.v, model.ball.R);
  b1.w = k.strikerW, b2.w = k.objectW;
  classify(model, b1);
  classify(model, b2);
  const Vec2 before = b2.v;
  if (law) {
    law->ballBall(model.ball, model.params, &mu, b1, b2);
  } else {
    resolveBallContact(model, b1, b2, centreAcceleration(model, b1), centreAcceleration(model, b2));
  }
  return b2.v - before;
}
}  // namespace

BallContact measureBallContact(const Measurement& m, const Event& ev, const std::vector<Event>& all,
                               const std::vector<std::string>& ids, const Model& model, double sigma,
                               const EmpiricalTuning& tu) {
  BallContact k;
  k.t = ev.t;
  k.striker = ev.ball, k.object = ev.other;
  k.strikerId = ids[size_t(ev.ball)], k.objectId = ids[size_t(ev.other)];
  const Track* ts = m.find(k.strikerId);
  const Track* to = m.find(k.objectId);
  if (!ts || !to) return k;
  auto sides = [&](const Track& tr, int ball, SideVelocity& in, SideVelocity& out, Vec2& p) {
    double prev, next;
    neighbours(all, ball, ev.t, prev, next);
    const double spacing = medianSpacing(tr);
    const auto& s = tr.samples;
    auto it = std::lower_bound(s.begin(), s.end(), ev.t, [](const TrackSample& a, double x) { return a.t < x; });
    LocalFit fin;
    if (it != s.begin() && ev.t - (it - 1)->t > 2.0 * spacing) {
      // no sample for a while: the ball was at rest where it was last seen
      in.ok = true, in.v = Vec2::Zero(), in.sigma = sigma / std::max(spacing, 1e-3), in.samples = 1;
      p = (it - 1)->p;
    } else {
      in = sideVelocity(tr, std::max(ev.t - tu.contactWindow, prev + tu.contactGuard), ev.t - 1e-9, ev.t, sigma, model,
                        tu, nullptr, &fin);
      p = fin.p;
    }
    out = sideVelocity(tr, ev.t + 1e-9, std::min(ev.t + tu.contactWindow, next - tu.contactGuard), ev.t, sigma, model,
                       tu, nullptr);
  };
  sides(*ts, k.striker, k.strikerIn, k.strikerOut, k.pStriker);
  sides(*to, k.object, k.objectIn, k.objectOut, k.pObject);
  if (!k.strikerIn.ok || !k.objectIn.ok || !k.objectOut.ok) return k;

  // rolling spins in until carryStrikeSpin knows better
  k.strikerW = rollingBall(k.pStriker, k.strikerIn.v, model.ball.R).w;
  k.objectW = rollingBall(k.pObject, k.objectIn.v, model.ball.R).w;
  predictBallContact(model, k);
  return k;
}

void predictBallContact(const Model& model, BallContact& k) {
  if (!k.strikerIn.ok || !k.objectIn.ok || !k.objectOut.ok) return;
  // the line of centres at contact and the cut angle of the relative approach
  const Vec2 d = k.pObject - k.pStriker;
  if (!(d.norm() > 1e-6)) return;
  const Vec2 line = d.normalized();
  const Vec2 vrel = k.strikerIn.v - k.objectIn.v;
  if (!(vrel.dot(line) > 0.0)) return;
  Vec2 tang = vrel - vrel.dot(line) * line;
  tang = tang.norm() > 1e-9 ? Vec2(tang.normalized()) : Vec2(-line.y(), line.x());
  k.cut = std::acos(std::clamp(vrel.dot(line) / vrel.norm(), -1.0, 1.0));
  k.throwAngle = throwOf(k.objectOut.v - k.objectIn.v, line, tang);
  k.throwModel = throwOf(objectKick(model, nullptr, 0.0, k, line), line, tang);

  // the constant ball-ball friction giving the measured throw: a grid, then golden section
  const Law* law = findLaw("ball_friction_constant");
  if (law) {
    auto cost = [&](double mu) {
      const double th = throwOf(objectKick(model, law, mu, k, line), line, tang);
      return (th - k.throwAngle) * (th - k.throwAngle);
    };
    double best = 0.0, bc = 1e300;
    for (int i = 0; i <= 30; ++i)
      if (const double c = cost(0.01 * i); c < bc) bc = c, best = 0.01 * i;
    double a = std::max(best - 0.01, 0.0), b = std::min(best + 0.01, 0.3);
    for (int it = 0; it < 30; ++it) {
      const double m1 = a + 0.382 * (b - a), m2 = a + 0.618 * (b - a);
      if (cost(m1) < cost(m2)) b = m2;
      else a = m1;
    }
    k.mu = 0.5 * (a + b);
  }
}

}  // namespace carom::empirical
