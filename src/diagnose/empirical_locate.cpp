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
}  // namespace

std::vector<Event> locateCushionContacts(const Measurement& m, const std::vector<std::string>& ids,
                                         const std::vector<Event>& events, const Model& model, double sigma,
                                         const EmpiricalTuning& tu) {
  std::vector<Event> out = events;
  if (!(tu.locateSpan > 0.0)) return out;
  const double R = model.ball.R;
  for (size_t i = 0; i < out.size(); ++i) {
    Event& ev = out[i];
    if (ev.type != EventType::BallCushion) continue;
    const Track* tr = m.find(ids[size_t(ev.ball)]);
    if (!tr || tr->samples.size() < 6) continue;
    const double spacing = medianSpacing(*tr);
    // the ball's neighbouring contacts (another row of this contact, the same cushion within
    // the span, is none)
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
    std::vector<Sample1> s;
    for (const TrackSample& x : tr->samples)
      if (x.t >= lo && x.t <= hi) s.push_back({x.t, x.p.dot(n) - line, x.p.dot(tHat)});
    if (s.size() < 6) continue;
    // the prior on the accelerations: a cloth pulls with well under 2 m/s^2 (mu_cloth g = 0.68,
    // real cloth up to 2.3 times it)
    const double s2 = std::max(sigma, 1e-4) * std::max(sigma, 1e-4);
    const double wA = s2 / (tu.locateAccelPrior * tu.locateAccelPrior);
    const double step = std::min(0.25 * spacing, 5e-4);
    const double t0 = std::max(ev.t - span, lo + 2.0 * spacing), t1 = std::min(ev.t + span, hi - 2.0 * spacing);
    double bestT = NAN, bestC = INFINITY;
    std::vector<std::pair<double, double>> grid;
    for (double t = t0; t <= t1 + 1e-12; t += step) {
      const JointFit f = jointFit(s, t, wA);
      grid.push_back({t, f.cost});
      if (f.cost < bestC) bestC = f.cost, bestT = t;
    }
    if (!std::isfinite(bestT)) continue;
    // a parabola through the best point and its neighbours
    for (size_t g = 1; g + 1 < grid.size(); ++g) {
      if (grid[g].first != bestT) continue;
      const double cm = grid[g - 1].second, c0 = grid[g].second, cp = grid[g + 1].second;
      const double den = cm - 2.0 * c0 + cp;
      if (std::isfinite(cm) && std::isfinite(cp) && den > 0.0)
        bestT += std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5) * step;
    }
    const JointFit f = jointFit(s, bestT, wA);
    if (!f.ok) continue;
    ev.t = bestT;
    ev.p = n * line + tHat * f.q;
    ev.diamond = model.table.diamond(ev.cushion, ev.p);
    ev.speed = f.vnIn;
  }
  // rows of one contact (the same ball and cushion, now close in time) are one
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

}  // namespace carom::empirical
