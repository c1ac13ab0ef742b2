// Where and when a cushion contact happened, from both sides at once (empirical.h, stage 0).
//
// detectEvents() takes the first sample that is a local minimum of the distance to the contact
// line within a margin of it. At 600 fps with 1 mm noise a slow ball moves under a millimetre a
// frame, so noise makes local minima everywhere inside the margin (15 mm and more): the first
// one was up to 50 ms before the contact, the second sometimes a second row of the same contact.
// Here the contact time is searched over a wide span around the detected one with a joint model
// of both sides: for a trial time tc, the samples before it follow p = P + v_in tau + a_in tau^2/2,
// those after it p = P + v_out tau + a_out tau^2/2 (tau = t - tc), with P on the contact line
// (its normal coordinate known, the tangential one shared): the centre touches the contact line
// at the contact and does not jump. Between contacts the cloth gives constant accelerations
// (Han Eq. 6-8), so the quadratics are the true shape near a contact (the slide after a rebound
// lasts 0.1 s and more); a weak prior keeps a short side from taking an acceleration no cloth
// gives. The set of samples is fixed for the whole search, so the costs of different tc compare;
// the least one on a grid of a quarter spacing (at most 0.5 ms), refined by a parabola, wins.
// Contacts of the same ball and cushion that land within `mergeGap` of each other are one.
// Failure modes: a contact closer than the guard to another of the ball (a corner) keeps its
// detected time when either side has too few samples.
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "carom/diagnose/empirical.h"
#include "carom/physics/cushion_geometry.h"
#include "diagnose/empirical_common.h"

namespace carom::empirical {
namespace {
struct Sample1 {
  double t, dn, s;  // time, normal coordinate from the contact line (> 0 beyond it), tangential
};

struct JointFit {
  bool ok = false;
  double cost = INFINITY;
  double q = 0.0;  // tangential coordinate of the contact point
  double vnIn = 0.0, vnOut = 0.0;
};

// the joint fit at one trial time (see the file comment); wA: the prior's weight on each
// acceleration, in units of the noise variance
JointFit jointFit(const std::vector<Sample1>& s, double tc, double wA) {
  JointFit f;
  // normal axis: per side a regression through the origin on (tau, tau^2/2)
  Eigen::Matrix2d Nn[2] = {Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()};
  Eigen::Vector2d bn[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  // tangential axis: [q, vt_in, at_in, vt_out, at_out]
  Eigen::Matrix<double, 5, 5> Nt = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> bt = Eigen::Matrix<double, 5, 1>::Zero();
  int count[2] = {0, 0};
  double yy = 0.0;
  for (const Sample1& x : s) {
    const double tau = x.t - tc;
    const int side = tau > 0.0 ? 1 : 0;
    ++count[side];
    const Eigen::Vector2d c(tau, 0.5 * tau * tau);
    Nn[side] += c * c.transpose();
    bn[side] += c * x.dn;
    Eigen::Matrix<double, 5, 1> ct = Eigen::Matrix<double, 5, 1>::Zero();
    ct(0) = 1.0, ct(1 + 2 * side) = tau, ct(2 + 2 * side) = 0.5 * tau * tau;
    Nt += ct * ct.transpose();
    bt += ct * x.s;
    yy += x.dn * x.dn + x.s * x.s;
  }
  if (count[0] < 3 || count[1] < 3) return f;
  double cost = yy;
  double vn[2];
  for (int side = 0; side < 2; ++side) {
    Nn[side](1, 1) += wA;
    const Eigen::Vector2d c = Nn[side].ldlt().solve(bn[side]);
    cost -= c.dot(bn[side]);
    vn[side] = c(0);
  }
  Nt(2, 2) += wA, Nt(4, 4) += wA;
  const Eigen::Matrix<double, 5, 1> ct = Nt.ldlt().solve(bt);
  cost -= ct.dot(bt);
  // the ball reaches the contact line moving into the cushion and leaves it moving away
  if (!(vn[0] > 0.0) || !(vn[1] < 0.0) || !std::isfinite(cost)) return f;
  f.ok = true;
  f.cost = cost;
  f.q = ct(0);
  f.vnIn = vn[0], f.vnOut = vn[1];
  return f;
}

// the least-cost contact time on a grid over [t0, t1] (a parabola through the best point and
// its neighbours refines it); false when none fits or the best lies on the grid's edge (the
// contact is outside the span the samples allow, e.g. a corner's neighbour too close)
bool bestTime(const std::vector<Sample1>& s, double t0, double t1, double step, double wA, double& bestT,
              JointFit& fit) {
  bestT = NAN;
  double bestC = INFINITY;
  std::vector<std::pair<double, double>> grid;
  for (double t = t0; t <= t1 + 1e-12; t += step) {
    const JointFit f = jointFit(s, t, wA);
    grid.push_back({t, f.cost});
    if (f.cost < bestC) bestC = f.cost, bestT = t;
  }
  if (!std::isfinite(bestT) || grid.size() < 3 || bestT == grid.front().first || bestT == grid.back().first)
    return false;
  for (size_t g = 1; g + 1 < grid.size(); ++g) {
    if (grid[g].first != bestT) continue;
    const double cm = grid[g - 1].second, c0 = grid[g].second, cp = grid[g + 1].second;
    const double den = cm - 2.0 * c0 + cp;
    if (std::isfinite(cm) && std::isfinite(cp) && den > 0.0)
      bestT += std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5) * step;
    break;
  }
  fit = jointFit(s, bestT, wA);
  return fit.ok;
}

// the least squares cost of one quadratic per axis over the samples (no contact), with the
// same prior on the acceleration
double noContactCost(const std::vector<Sample1>& s, double wA) {
  if (s.size() < 4) return INFINITY;
  const double tRef = s[s.size() / 2].t;
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d bn = Eigen::Vector3d::Zero(), bs = Eigen::Vector3d::Zero();
  double yy = 0.0;
  for (const Sample1& x : s) {
    const double tau = x.t - tRef;
    const Eigen::Vector3d c(1.0, tau, 0.5 * tau * tau);
    N += c * c.transpose();
    bn += c * x.dn, bs += c * x.s;
    yy += x.dn * x.dn + x.s * x.s;
  }
  N(2, 2) += wA;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
  return yy - ldlt.solve(bn).dot(bn) - ldlt.solve(bs).dot(bs);
}

// the samples of a track in [lo, hi] in the frame of cushion c
std::vector<Sample1> cushionFrame(const Track& tr, const Model& model, Cushion c, double lo, double hi) {
  const Vec2& n = noseNormal(c);
  const Vec2 tHat(-n.y(), n.x());
  const double line = noseDistance(model.table, model.ball.R, c);
  std::vector<Sample1> s;
  for (const TrackSample& x : tr.samples)
    if (x.t >= lo && x.t <= hi) s.push_back({x.t, x.p.dot(n) - line, x.p.dot(tHat)});
  return s;
}

// A corner: two cushion contacts of one ball too close for each to have its own sides. The
// joint model runs through both: the incoming side (quadratic) to P1 on the first contact line
// at t1, the middle from P1 to P2 (on the second line at t2) with a small constant acceleration,
// the outgoing side (quadratic) from P2. For fixed t1, t2 it is linear in
// [q1, q2, v_in, a_in, a_mid, v_out, a_out] (12 numbers).
struct CornerFit {
  bool ok = false;
  double cost = INFINITY;
  Vec2 p1 = Vec2::Zero(), p2 = Vec2::Zero();
  Vec2 vMid1 = Vec2::Zero(), vMid2 = Vec2::Zero();  // middle velocity at t1 and at t2
  double sigmaQ = 0.0;                              // 1-sigma of the points along the lines, m
};

CornerFit cornerFit(const std::vector<TrackSample>& s, const Model& model, Cushion c1, Cushion c2, double t1, double t2,
                    double wA, double s2) {
  CornerFit f;
  const double dt = t2 - t1;
  if (!(dt > 1e-4)) return f;
  const Vec2 &n1 = noseNormal(c1), &n2 = noseNormal(c2);
  const Vec2 T1(-n1.y(), n1.x()), T2(-n2.y(), n2.x());
  const Vec2 A1 = n1 * noseDistance(model.table, model.ball.R, c1),
             A2 = n2 * noseDistance(model.table, model.ball.R, c2);
  using M12 = Eigen::Matrix<double, 12, 12>;
  using V12 = Eigen::Matrix<double, 12, 1>;
  M12 N = M12::Zero();
  V12 b = V12::Zero();
  double yy = 0.0;
  int nIn = 0, nOut = 0;
  for (const TrackSample& x : s) {
    Eigen::Matrix<double, 2, 12> X = Eigen::Matrix<double, 2, 12>::Zero();
    Vec2 y = x.p;
    if (x.t <= t1) {
      const double tau = x.t - t1;
      y -= A1;
      X.col(0) = T1;
      X.block<2, 2>(0, 2) = tau * Eigen::Matrix2d::Identity();
      X.block<2, 2>(0, 4) = 0.5 * tau * tau * Eigen::Matrix2d::Identity();
      ++nIn;
    } else if (x.t < t2) {
      const double tau = x.t - t1, lam = tau / dt;
      y -= (1.0 - lam) * A1 + lam * A2;
      X.col(0) = (1.0 - lam) * T1;
      X.col(1) = lam * T2;
      X.block<2, 2>(0, 6) = 0.5 * (tau * tau - dt * tau) * Eigen::Matrix2d::Identity();
    } else {
      const double tau = x.t - t2;
      y -= A2;
      X.col(1) = T2;
      X.block<2, 2>(0, 8) = tau * Eigen::Matrix2d::Identity();
      X.block<2, 2>(0, 10) = 0.5 * tau * tau * Eigen::Matrix2d::Identity();
      ++nOut;
    }
    N += X.transpose() * X;
    b += X.transpose() * y;
    yy += y.squaredNorm();
  }
  if (nIn < 3 || nOut < 3) return f;
  for (int k : {4, 5, 6, 7, 10, 11}) N(k, k) += wA;
  const Eigen::LDLT<M12> ldlt(N);
  if (ldlt.info() != Eigen::Success) return f;
  const V12 th = ldlt.solve(b);
  const Vec2 vin(th(2), th(3)), aMid(th(6), th(7)), vout(th(8), th(9));
  f.p1 = A1 + T1 * th(0), f.p2 = A2 + T2 * th(1);
  f.vMid1 = (f.p2 - f.p1) / dt - 0.5 * aMid * dt;
  f.vMid2 = f.vMid1 + aMid * dt;
  if (!(vin.dot(n1) > 0.0) || !(f.vMid1.dot(n1) < 0.0) || !(f.vMid2.dot(n2) > 0.0) || !(vout.dot(n2) < 0.0)) return f;
  const M12 cov = s2 * ldlt.solve(M12::Identity());
  f.sigmaQ = std::sqrt(std::max({cov(0, 0), cov(1, 1), 0.0}));
  f.cost = yy - b.dot(th);
  f.ok = std::isfinite(f.cost);
  return f;
}
// the prior on the accelerations: a cloth pulls with well under 2 m/s^2 (mu_cloth g = 0.68,
// real cloth up to 2.3 times it), as a weight in units of the noise variance
double accelPriorWeight(double sigma, const EmpiricalTuning& tu) {
  return std::max(sigma, 1e-4) * std::max(sigma, 1e-4) / (tu.locateAccelPrior * tu.locateAccelPrior);
}

double noiseVariance(double sigma) { return std::max(sigma, 1e-4) * std::max(sigma, 1e-4); }

// stage 1: each detected cushion contact's time and point from the joint fit over a wide span
// around it, bounded by the ball's neighbouring contacts (another row of this contact, the same
// cushion within the span, is none)
void refineDetected(const Measurement& m, const std::vector<std::string>& ids, const std::vector<Event>& events,
                    const Model& model, double sigma, const EmpiricalTuning& tu, std::vector<Event>& out) {
  const double R = model.ball.R;
  for (size_t i = 0; i < out.size(); ++i) {
    Event& ev = out[i];
    if (ev.type != EventType::BallCushion) continue;
    const Track* tr = m.find(ids[size_t(ev.ball)]);
    if (!tr || tr->samples.size() < 6) continue;
    const double spacing = medianSpacing(*tr);
    const double span = std::max(tu.locateSpan, 3.0 * spacing), reach = std::max(tu.locateWindow, 8.0 * spacing);
    double prev = -1e300, next = 1e300;
    for (size_t j = 0; j < events.size(); ++j) {
      const Event& o = events[j];
      if (j == i || (o.ball != ev.ball && o.other != ev.ball)) continue;
      if (o.type == EventType::BallCushion && o.cushion == ev.cushion && std::abs(o.t - ev.t) < span + reach) continue;
      if (o.t < ev.t - 1e-9) prev = std::max(prev, o.t);
      if (o.t > ev.t + 1e-9) next = std::min(next, o.t);
    }
    const double lo = std::max(ev.t - span - reach, prev + tu.contactGuard);
    const double hi = std::min(ev.t + span + reach, next - tu.contactGuard);
    const Vec2& n = noseNormal(ev.cushion);
    const Vec2 tHat(-n.y(), n.x());
    const double line = noseDistance(model.table, R, ev.cushion);
    const std::vector<Sample1> s = cushionFrame(*tr, model, ev.cushion, lo, hi);
    if (s.size() < 6) continue;
    const double step = std::min(0.25 * spacing, 5e-4);
    const double t0 = std::max(ev.t - span, lo + 2.0 * spacing), t1 = std::min(ev.t + span, hi - 2.0 * spacing);
    double bestT;
    JointFit f;
    if (!bestTime(s, t0, t1, step, accelPriorWeight(sigma, tu), bestT, f)) continue;
    ev.t = bestT;
    ev.p = n * line + tHat * f.q;
    ev.diamond = model.table.diamond(ev.cushion, ev.p);
    ev.speed = f.vnIn;
  }
}

// stage 2: contacts detection missed. A slow ball whose rebound the cloth turns within a few
// millimetres of the cushion (normal speeds of 0.1 m/s and under) gives no outgoing line that
// stands out. Every approach of a ball to within `missedMargin` of a contact line that no
// located contact explains is tried with the joint fit; it is a contact when the fit beats a
// single quadratic (no contact) by more than `missedEvidence` noise variances
void addMissedContacts(const Measurement& m, const std::vector<std::string>& ids, const Model& model, double sigma,
                       const EmpiricalTuning& tu, std::vector<Event>& out) {
  const double R = model.ball.R, wA = accelPriorWeight(sigma, tu);
  for (const Track& tr : m.tracks) {
    int b = -1;
    for (size_t i = 0; i < ids.size(); ++i)
      if (ids[i] == tr.ball) b = int(i);
    if (b < 0 || tr.samples.size() < 12) continue;
    const double spacing = medianSpacing(tr), reach = std::max(tu.locateWindow, 8.0 * spacing);
    const double margin = tu.missedMargin + 3.0 * sigma;
    for (Cushion c : kCushions) {
      const auto& smp = tr.samples;
      for (size_t i = 0; i < smp.size();) {
        if (contactDistance(model, c, smp[i].p) > margin) {
          ++i;
          continue;
        }
        // the stretch within the margin, and its closest sample
        size_t j = i, closest = i;
        while (j < smp.size() && contactDistance(model, c, smp[j].p) <= margin) {
          if (contactDistance(model, c, smp[j].p) < contactDistance(model, c, smp[closest].p)) closest = j;
          ++j;
        }
        const double ta = smp[i].t, tb = smp[j - 1].t;
        i = j;
        bool known = false;
        double prev = -1e300, next = 1e300;
        for (const Event& o : out) {
          if (o.ball != b && o.other != b) continue;
          if (o.type == EventType::BallCushion && o.cushion == c && o.t > ta - reach && o.t < tb + reach) known = true;
          if (o.t < smp[closest].t) prev = std::max(prev, o.t);
          else next = std::min(next, o.t);
        }
        if (known) continue;
        const double lo = std::max(ta - reach, prev + tu.contactGuard),
                     hi = std::min(tb + reach, next - tu.contactGuard);
        const std::vector<Sample1> s = cushionFrame(tr, model, c, lo, hi);
        if (s.size() < 12) continue;
        double bestT;
        JointFit f;
        const double t0 = std::max(ta, lo + 3.0 * spacing), t1 = std::min(tb, hi - 3.0 * spacing);
        if (!(t1 > t0) || !bestTime(s, t0, t1, std::min(0.25 * spacing, 5e-4), wA, bestT, f)) continue;
        if (noContactCost(s, wA) - f.cost < tu.missedEvidence * noiseVariance(sigma)) continue;
        Event e;
        e.t = bestT;
        e.type = EventType::BallCushion;
        e.ball = b;
        e.cushion = c;
        const Vec2& n = noseNormal(c);
        e.p = n * noseDistance(model.table, R, c) + Vec2(-n.y(), n.x()) * f.q;
        e.diamond = model.table.diamond(c, e.p);
        e.speed = f.vnIn;
        out.push_back(e);
      }
    }
  }
}

// stage 3: rows of one contact (the same ball and cushion, now close in time) are one
std::vector<Event> mergeRows(std::vector<Event> out, const EmpiricalTuning& tu) {
  std::sort(out.begin(), out.end(), [](const Event& x, const Event& y) { return x.t < y.t; });
  std::vector<Event> merged;
  for (const Event& e : out) {
    bool dup = false;
    for (const Event& k : merged)
      dup |= e.type == EventType::BallCushion && k.type == EventType::BallCushion && k.ball == e.ball &&
          k.cushion == e.cushion && std::abs(k.t - e.t) < tu.mergeGap;
    if (!dup) merged.push_back(e);
  }
  return merged;
}

// stage 4: corners. Consecutive contacts of one ball on two cushions within `cornerGap`, fitted
// as one (cornerFit) on a grid of both times, then a finer one; the middle's velocity at each
// end is the outgoing side of the first and the incoming side of the second, its 1-sigma the
// larger of the points' (over the time between) and the move of the velocity over the grid
// points within one noise variance of the best
void fitCorners(const Measurement& m, const std::vector<std::string>& ids, const Model& model, double sigma,
                const EmpiricalTuning& tu, std::vector<Event>& merged, std::vector<CornerSide>& corners) {
  corners.assign(merged.size(), CornerSide{});
  const double wA = accelPriorWeight(sigma, tu), s2 = noiseVariance(sigma);
  for (size_t i = 0; i < merged.size(); ++i) {
    Event& e1 = merged[i];
    if (e1.type != EventType::BallCushion) continue;
    size_t j = i + 1;
    while (j < merged.size() && merged[j].ball != e1.ball && merged[j].other != e1.ball) ++j;
    if (j >= merged.size()) continue;
    Event& e2 = merged[j];
    const Track* tr = m.find(ids[size_t(e1.ball)]);
    if (!tr || e2.type != EventType::BallCushion || e2.cushion == e1.cushion) continue;
    const double spacing = medianSpacing(*tr), reach = std::max(tu.locateWindow, 8.0 * spacing);
    // (detected times at a low rate are a few spacings off)
    if (e2.t - e1.t > tu.cornerGap + 4.0 * spacing) continue;
    double prev = -1e300, next = 1e300;
    for (size_t k = 0; k < merged.size(); ++k) {
      if (k == i || k == j || (merged[k].ball != e1.ball && merged[k].other != e1.ball)) continue;
      if (merged[k].t < e1.t) prev = std::max(prev, merged[k].t);
      if (merged[k].t > e2.t) next = std::min(next, merged[k].t);
    }
    std::vector<TrackSample> s;
    for (const TrackSample& x : tr->samples)
      if (x.t >= std::max(e1.t - reach, prev + tu.contactGuard) &&
          x.t <= std::min(e2.t + reach, next - tu.contactGuard))
        s.push_back(x);
    const double span = std::max(tu.cornerSpan, 3.0 * spacing);
    double best = INFINITY, b1 = e1.t, b2 = e2.t;
    std::vector<std::pair<double, CornerFit>> tried;
    auto scan = [&](double c1, double c2, double half, double step) {
      for (double t1 = c1 - half; t1 <= c1 + half + 1e-12; t1 += step)
        for (double t2 = c2 - half; t2 <= c2 + half + 1e-12; t2 += step) {
          if (t2 <= t1 + 1e-4) continue;
          const CornerFit f = cornerFit(s, model, e1.cushion, e2.cushion, t1, t2, wA, s2);
          if (!f.ok) continue;
          tried.push_back({f.cost, f});
          if (f.cost < best) best = f.cost, b1 = t1, b2 = t2;
        }
    };
    const double coarse = std::max(std::min(0.25 * spacing, 2e-3), 5e-4);
    scan(e1.t, e2.t, span, coarse);
    if (!std::isfinite(best)) continue;
    scan(b1, b2, coarse, 0.2 * coarse);
    const CornerFit f = cornerFit(s, model, e1.cushion, e2.cushion, b1, b2, wA, s2);
    if (!f.ok) continue;
    double sv1 = std::hypot(f.sigmaQ, tu.contactLineSigma) * std::sqrt(2.0) / (b2 - b1), sv2 = sv1;
    for (const auto& [c, g] : tried)
      if (c <= best + s2) {
        sv1 = std::max(sv1, (g.vMid1 - f.vMid1).cwiseAbs().maxCoeff());
        sv2 = std::max(sv2, (g.vMid2 - f.vMid2).cwiseAbs().maxCoeff());
      }
    e1.t = b1, e2.t = b2;
    e1.p = f.p1, e2.p = f.p2;
    e1.diamond = model.table.diamond(e1.cushion, e1.p), e2.diamond = model.table.diamond(e2.cushion, e2.p);
    corners[i].out = SideVelocity{true, f.vMid1, sv1, 0};
    corners[j].in = SideVelocity{true, f.vMid2, sv2, 0};
    corners[i].corner = corners[j].corner = true;
  }
}
}  // namespace

std::vector<Event> locateCushionContacts(const Measurement& m, const std::vector<std::string>& ids,
                                         const std::vector<Event>& events, const Model& model, double sigma,
                                         const EmpiricalTuning& tu, std::vector<CornerSide>* corners) {
  std::vector<Event> out = events;
  if (corners) corners->assign(out.size(), CornerSide{});
  if (!(tu.locateSpan > 0.0)) return out;
  refineDetected(m, ids, events, model, sigma, tu, out);
  addMissedContacts(m, ids, model, sigma, tu, out);
  std::vector<Event> merged = mergeRows(std::move(out), tu);
  if (corners) fitCorners(m, ids, model, sigma, tu, merged, *corners);
  return merged;
}

}  // namespace carom::empirical
