// Cushion and ball-ball contacts measured from the tracks (empirical.h).
//
// detectEvents() finds the contacts and their times; here each side of a contact is fitted over
// at most `contactWindow` seconds, cut short at the ball's neighbouring contacts, with the
// cloth in the fit (fitContactSide, local_fit.h): before the contact the ball rolls up to it and
// may have slid earlier, after it the ball slides at mu g in a direction the data choose and
// then rolls. Samples on the nose (closer than `noseGuard` to the contact line within a frame of
// the contact) are left out. Both sides of a cushion contact are read at once (jointSides):
// they meet at one point at the contact time, which the joint cost of both sides and the contact
// line places, and each side is refitted held to the point the other side gives (the centre does
// not jump at an impact; without the pin the outgoing slide's direction and length traded with
// the velocity). A ball with no sample for two spacings before a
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

// Both sides of a cushion contact read at once. The centre does not jump at an impact: the
// incoming and the outgoing path meet at one point P at the contact time tc, and P lies on the
// contact line (to `contactLineSigma`: the nose as the table gives it). For a trial tc each side
// is fitted on its own (fitContactSide, P free), which gives its velocity and where it puts the
// centre at tc with that point's marginalised 1-sigma; the joint cost is both sides' residuals
// plus the disagreement of the two points and the line (chi^2 per axis, in noise variances).
// tc is searched on a grid of a quarter spacing (at most 0.5 ms) around the located time, the
// samples fixed (their union) so the costs compare. At the best tc each side is refitted held to
// the point the other side and the line give: a slow rebound's outgoing velocity rests on where
// its slide began (an error of 1 mm in that point is 0.014 m/s at a 0.07 s slide), and the
// incoming side, a long straight roll, puts it there to a fraction of a millimetre, where the
// located point (quadratic sides, the line taken as exact) and a one-noise-sigma slack along the
// cushion did not. The contact time's own uncertainty (the weighted spread of tc over the grid)
// is carried into each side's sigma by refitting at tc -+ that spread (its point moved with the
// other side's velocity): at 50 Hz a millisecond of tc is 2 mm of a 2 m/s ball.
struct JointSides {
  bool ok = false;
  double t = 0.0;
  Vec2 p = Vec2::Zero();
  SideVelocity in, out;
};

// the product of Gaussians on one axis: (mean, sigma) of the means m with sigmas sg, and the
// chi^2 of their disagreement
struct Combined {
  double mean = 0.0, sigma = INFINITY, chi2 = 0.0;
};
Combined combine(std::initializer_list<std::pair<double, double>> parts) {
  Combined c;
  double W = 0.0, S = 0.0;
  for (const auto& [m, sg] : parts)
    if (std::isfinite(sg) && sg > 0.0) W += 1.0 / (sg * sg), S += m / (sg * sg);
  if (!(W > 0.0)) return c;
  c.mean = S / W, c.sigma = 1.0 / std::sqrt(W);
  for (const auto& [m, sg] : parts)
    if (std::isfinite(sg) && sg > 0.0) c.chi2 += (m - c.mean) * (m - c.mean) / (sg * sg);
  return c;
}

SideVelocity asSide(const LocalFit& f, const EmpiricalTuning& tu) {
  SideVelocity sv;
  if (!f.ok || f.n < tu.minContactSamples) return sv;
  sv.ok = true, sv.v = f.v, sv.sigma = f.sigmaV, sv.samples = f.n, sv.rss = f.rms * f.rms * 2.0 * f.n;
  return sv;
}

JointSides jointSides(const Track& tr, double t0, double lo, double hi, const Vec2& line, const Vec2& n, double sigma,
                      const Model& model, const EmpiricalTuning& tu, const NoseCtx& nose, double spacing) {
  JointSides js;
  std::vector<TrackSample> all;
  for (const TrackSample& x : tr.samples)
    if (x.t >= lo && x.t <= hi && offTheNose(x, &nose)) all.push_back(x);
  const int nAx = n.x() != 0.0 ? 0 : 1;  // the table axis across the cushion
  const double s2 = std::max(sigma, 1e-4) * std::max(sigma, 1e-4);
  auto fitSide = [&](double tc, bool after, const Vec2* anchor, const Vec2& anchorSigma) {
    std::vector<TrackSample> s;
    for (const TrackSample& x : all)
      if (after ? x.t > tc : x.t < tc) s.push_back(x);
    return fitContactSide(s, tc, sigma, model.slideDecel(), model.rollDecel(), after, tu.clothScalePenalty, anchor,
                          anchorSigma, tu.clothScale);
  };
  // where the line and one side put the centre at tc, per axis, for the other side's anchor
  auto anchorFrom = [&](const LocalFit& f, Vec2& m, Vec2& sg) {
    for (int a = 0; a < 2; ++a) {
      const Combined c = a == nAx ? combine({{f.p[a], f.pSigma[a]}, {line[a], tu.contactLineSigma}})
                                  : combine({{f.p[a], f.pSigma[a]}});
      m[a] = c.mean, sg[a] = c.sigma;
    }
  };
  struct Trial {
    double tc, cost;
  };
  std::vector<Trial> grid;
  auto jointCost = [&](double tc) -> double {
    const LocalFit fi = fitSide(tc, false, nullptr, Vec2::Zero()), fo = fitSide(tc, true, nullptr, Vec2::Zero());
    if (!fi.ok || !fo.ok || fi.n < tu.minContactSamples || fo.n < tu.minContactSamples) return INFINITY;
    double chi2 = 0.0;
    for (int a = 0; a < 2; ++a)
      chi2 += (a == nAx ? combine({{fi.p[a], fi.pSigma[a]}, {fo.p[a], fo.pSigma[a]}, {line[a], tu.contactLineSigma}})
                        : combine({{fi.p[a], fi.pSigma[a]}, {fo.p[a], fo.pSigma[a]}}))
                  .chi2;
    return fi.rms * fi.rms * 2.0 * fi.n + fo.rms * fo.rms * 2.0 * fo.n + s2 * chi2;
  };
  // the grid, widened while its least cost lies on an edge
  const double step = std::min(0.25 * spacing, 5e-4);
  int kLo = -4, kHi = 4;
  for (int k = kLo; k <= kHi; ++k) grid.push_back({t0 + k * step, jointCost(t0 + k * step)});
  for (int widen = 0; widen < 8; ++widen) {
    const auto best = std::min_element(grid.begin(), grid.end(), [](const Trial& a, const Trial& b) { return a.cost < b.cost; });
    if (!std::isfinite(best->cost)) return js;
    if (best == grid.begin()) {
      for (int k = 1; k <= 4; ++k) grid.insert(grid.begin(), {t0 + (kLo - k) * step, jointCost(t0 + (kLo - k) * step)});
      kLo -= 4;
    } else if (best == grid.end() - 1) {
      for (int k = 1; k <= 4; ++k) grid.push_back({t0 + (kHi + k) * step, jointCost(t0 + (kHi + k) * step)});
      kHi += 4;
    } else {
      break;
    }
  }
  size_t bi = 0;
  for (size_t g = 0; g < grid.size(); ++g)
    if (grid[g].cost < grid[bi].cost) bi = g;
  if (bi == 0 || bi + 1 == grid.size()) return js;
  // the best time refined by a parabola, and the spread of tc the costs allow
  double tc = grid[bi].tc;
  {
    const double cm = grid[bi - 1].cost, c0 = grid[bi].cost, cp = grid[bi + 1].cost, den = cm - 2.0 * c0 + cp;
    if (std::isfinite(cm) && std::isfinite(cp) && den > 0.0) tc += std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5) * step;
  }
  double W = 0.0, m1 = 0.0, m2 = 0.0;
  for (const Trial& g : grid)
    if (std::isfinite(g.cost)) {
      const double w = std::exp(-0.5 * (g.cost - grid[bi].cost) / s2);
      W += w, m1 += w * g.tc, m2 += w * g.tc * g.tc;
    }
  // (a grid of one point's width carries the step's own uniform spread)
  const double sigmaT = std::sqrt(std::max(m2 / W - (m1 / W) * (m1 / W), 0.0) + step * step / 12.0);
  // each side held to the point the other side and the line give
  const LocalFit fi = fitSide(tc, false, nullptr, Vec2::Zero()), fo = fitSide(tc, true, nullptr, Vec2::Zero());
  if (!fi.ok || !fo.ok) return js;
  Vec2 mIn, sIn, mOut, sOut;
  anchorFrom(fo, mIn, sIn);
  anchorFrom(fi, mOut, sOut);
  const LocalFit in = fitSide(tc, false, &mIn, sIn), out = fitSide(tc, true, &mOut, sOut);
  js.in = asSide(in, tu), js.out = asSide(out, tu);
  if (!js.in.ok || !js.out.ok) return js;
  // the contact time's uncertainty: both sides refitted at tc -+ sigmaT, each anchor moved with
  // the other side's velocity over that time
  Vec2 dIn = Vec2::Zero(), dOut = Vec2::Zero();
  for (int sgn : {-1, 1}) {
    const double dt = sgn * sigmaT;
    const Vec2 aIn = mIn + out.v * dt, aOut = mOut + in.v * dt;
    const LocalFit ti = fitSide(tc + dt, false, &aIn, sIn), to = fitSide(tc + dt, true, &aOut, sOut);
    if (ti.ok) dIn += 0.5 * sgn * (ti.v - in.v);
    if (to.ok) dOut += 0.5 * sgn * (to.v - out.v);
  }
  js.in.sigma = std::hypot(js.in.sigma, dIn.cwiseAbs().maxCoeff());
  js.out.sigma = std::hypot(js.out.sigma, dOut.cwiseAbs().maxCoeff());
  js.t = tc;
  Vec2 p;
  for (int a = 0; a < 2; ++a)
    p[a] = (a == nAx ? combine({{fi.p[a], fi.pSigma[a]}, {fo.p[a], fo.pSigma[a]}, {line[a], tu.contactLineSigma}})
                     : combine({{fi.p[a], fi.pSigma[a]}, {fo.p[a], fo.pSigma[a]}}))
               .mean;
  js.p = p;
  js.ok = true;
  return js;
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
                                             const CornerSide& corner, bool joint) {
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
  // (its guard against the partner, on the other side, does not cut it). Otherwise both sides
  // are read at once (jointSides), unless `joint` is off (the cloth choice compares residuals only)
  k.corner = corner.corner;
  JointSides js;
  if (joint && !corner.in.ok && !corner.out.ok)
    js = jointSides(tr, k.t, lo, hi, anchor, n, sigma, model, tu, nose, spacing);
  if (js.ok) {
    k.t = js.t, k.in = js.in, k.out = js.out;
  } else {
    k.in = corner.in.ok ? corner.in : sideVelocity(tr, lo, k.t - 1e-9, k.t, sigma, model, tu, &nose, &fin, &anchor, as);
    k.out = corner.out.ok ? corner.out
                          : sideVelocity(tr, k.t + 1e-9, hi, k.t, sigma, model, tu, &nose, &fout, &anchor, as);
  }
  k.p = js.ok ? js.p : tr.positionAt(k.t);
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
