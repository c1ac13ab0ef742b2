#include "carom/diagnose/detect_events.h"

#include <algorithm>
#include <cmath>

#include "diagnose/empirical_common.h"

namespace carom {
namespace {
using empirical::contactDistance;

// line fit over the samples with t in [t0, t1]; at least `minN` samples, widened to the nearest
// samples on the far side when the window holds too few
bool lineFit(const Track& tr, double t0, double t1, Vec2& v, Vec2& pRef, double tRef, bool widenLeft) {
  const auto& s = tr.samples;
  auto lo = std::lower_bound(s.begin(), s.end(), t0, [](const TrackSample& a, double x) { return a.t < x; });
  auto hi = std::upper_bound(s.begin(), s.end(), t1, [](double x, const TrackSample& a) { return x < a.t; });
  while (hi - lo < 2) {
    if (widenLeft && lo != s.begin()) --lo;
    else if (!widenLeft && hi != s.end()) ++hi;
    else return false;
  }
  double st = 0, stt = 0;
  Vec2 sp = Vec2::Zero(), stp = Vec2::Zero();
  const double n = double(hi - lo);
  for (auto it = lo; it != hi; ++it) {
    const double tau = it->t - tRef;
    st += tau, stt += tau * tau, sp += it->p, stp += tau * it->p;
  }
  const double den = n * stt - st * st;
  if (!(std::abs(den) > 1e-18)) return false;
  v = (n * stp - st * sp) / den;
  pRef = (sp - v * st) / n;  // position on the line at tRef
  return true;
}

// the centre at t, reading a long gap as rest: trackers that keep a point only when the ball has
// moved leave a ball at rest without samples, so across a gap longer than two spacings the ball
// stays where it was until one spacing before the next sample
Vec2 heldPosition(const Track& tr, double t, double spacing) {
  const auto& s = tr.samples;
  if (t <= s.front().t) return s.front().p;
  if (t >= s.back().t) return s.back().p;
  auto it = std::upper_bound(s.begin(), s.end(), t, [](double x, const TrackSample& a) { return x < a.t; });
  const TrackSample& b = *it;
  const TrackSample& a = *(it - 1);
  double ta = a.t;
  if (b.t - a.t > 2.0 * spacing) {
    ta = b.t - spacing;
    if (t <= ta) return a.p;
  }
  return a.p + (t - ta) / (b.t - ta) * (b.p - a.p);
}

// the line fit before a contact, or rest at the last sample when the ball had none for a while
bool incomingLine(const Track& tr, double t, double W, double spacing, Vec2& v, Vec2& p) {
  const auto& s = tr.samples;
  auto it = std::lower_bound(s.begin(), s.end(), t, [](const TrackSample& a, double x) { return a.t < x; });
  if (it != s.begin() && t - (it - 1)->t > 2.0 * spacing) {
    v = Vec2::Zero();
    p = (it - 1)->p;
    return true;
  }
  return lineFit(tr, t - W, t - 1e-9, v, p, t, true);
}

double sampleSpacing(const Track& tr, size_t i) {
  const auto& s = tr.samples;
  double dt = 1e9;
  if (i > 0) dt = std::min(dt, s[i].t - s[i - 1].t);
  if (i + 1 < s.size()) dt = std::min(dt, s[i + 1].t - s[i].t);
  return dt < 1e8 ? dt : 0.02;
}
}  // namespace

bool trackVelocity(const Track& tr, double t0, double t1, Vec2& v, Vec2* pAtT0) {
  Vec2 p;
  const auto& s = tr.samples;
  auto lo = std::lower_bound(s.begin(), s.end(), t0, [](const TrackSample& a, double x) { return a.t < x; });
  auto hi = std::upper_bound(s.begin(), s.end(), t1, [](double x, const TrackSample& a) { return x < a.t; });
  if (hi - lo < 2) return false;
  if (!lineFit(tr, t0, t1, v, p, t0, false)) return false;
  if (pAtT0) *pAtT0 = p;
  return true;
}

std::vector<Event> detectEvents(const Measurement& m, const Model& model, const std::vector<std::string>& ids,
                                double sigma, const DetectOptions& opt) {
  std::vector<Event> out;
  const double R = model.ball.R, W = opt.window;
  auto ballIndex = [&](const std::string& id) {
    for (size_t i = 0; i < ids.size(); ++i)
      if (ids[i] == id) return int(i);
    return -1;
  };

  // cushion contacts
  for (const Track& tr : m.tracks) {
    const int b = ballIndex(tr.ball);
    if (b < 0 || tr.samples.size() < 3) continue;
    const auto& s = tr.samples;
    for (Cushion c : kCushions) {
      const Vec2 n = cushionNormal(c);
      double lastT = -1e9;
      for (size_t i = 0; i < s.size(); ++i) {
        const double d = contactDistance(model, c, s[i].p);
        const double dPrev = i > 0 ? contactDistance(model, c, s[i - 1].p) : 1e9;
        const double dNext = i + 1 < s.size() ? contactDistance(model, c, s[i + 1].p) : 1e9;
        if (!(d <= dPrev && d < dNext)) continue;  // local minimum (first of a plateau)
        const double dt = sampleSpacing(tr, i);
        // incoming and outgoing lines; the minimum sample may lie on either side of the contact
        Vec2 vin, pin, vout, pout;
        // a slow ball gets a longer window (up to 0.3 s): it covers a few centimetres either way
        double Wc = W;
        if (i > 0 && i + 1 < s.size()) {
          const double vEst = (s[i + 1].p - s[i - 1].p).norm() / std::max(s[i + 1].t - s[i - 1].t, 1e-6);
          Wc = std::clamp(0.03 / std::max(vEst, 0.01), W, 0.3);
        }
        if (!lineFit(tr, s[i].t - Wc, s[i].t - 1e-9, vin, pin, s[i].t, true)) continue;
        if (!lineFit(tr, s[i].t + 1e-9, s[i].t + Wc, vout, pout, s[i].t, false)) continue;
        // speeds must stand out of the noise of those fits: sigma_v ~ sigma sqrt(12 / (n Wc^2))
        const double nFit = std::max(2.0, Wc / std::max(dt, 1e-4));
        const double vmin = opt.minSpeed + 4.0 * sigma * std::sqrt(12.0 / nFit) / Wc;
        const double vnIn = vin.dot(n), vnOut = vout.dot(n);
        const double margin = opt.margin + 3.0 * sigma + 0.5 * std::max(vin.norm(), vout.norm()) * dt;
        if (d > margin || vnIn < vmin || vnOut > -vmin) continue;
        // contact time: incoming line reaches the contact line; outgoing line left it
        const double dIn = contactDistance(model, c, pin), dOut = contactDistance(model, c, pout);
        const double tIn = s[i].t + dIn / vnIn;     // d falls at rate vnIn
        const double tOut = s[i].t + dOut / vnOut;  // vnOut < 0: back-extrapolated
        double tc = 0.5 * (tIn + tOut);
        tc = std::clamp(tc, i > 0 ? s[i - 1].t : s[i].t - dt, i + 1 < s.size() ? s[i + 1].t : s[i].t + dt);
        if (tc - lastT < Wc) continue;  // the same contact seen twice
        lastT = tc;
        Event e;
        e.t = tc;
        e.type = EventType::BallCushion;
        e.ball = b;
        e.cushion = c;
        e.p = pin + vin * (tc - s[i].t);
        e.p -= n * contactDistance(model, c, e.p);  // onto the contact line
        e.diamond = model.table.diamond(c, e.p);
        e.speed = vnIn;
        out.push_back(e);
      }
    }
  }

  // ball-ball contacts
  for (size_t ia = 0; ia < m.tracks.size(); ++ia) {
    for (size_t ib = ia + 1; ib < m.tracks.size(); ++ib) {
      const Track& A = m.tracks[ia];
      const Track& B = m.tracks[ib];
      const int a = ballIndex(A.ball), b = ballIndex(B.ball);
      if (a < 0 || b < 0 || A.samples.size() < 2 || B.samples.size() < 2) continue;
      // distances at the union of both sample times inside the common span
      std::vector<double> ts;
      const double lo = std::max(A.t0(), B.t0()), hi = std::min(A.t1(), B.t1());
      for (const auto& x : A.samples)
        if (x.t >= lo && x.t <= hi) ts.push_back(x.t);
      for (const auto& x : B.samples)
        if (x.t >= lo && x.t <= hi) ts.push_back(x.t);
      std::sort(ts.begin(), ts.end());
      ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
      std::vector<double> D(ts.size());
      const double hA = medianSpacing(A), hB = medianSpacing(B);
      for (size_t k = 0; k < ts.size(); ++k) D[k] = (heldPosition(A, ts[k], hA) - heldPosition(B, ts[k], hB)).norm();
      double lastT = -1e9;
      for (size_t k = 0; k < ts.size(); ++k) {
        const double dPrev = k > 0 ? D[k - 1] : 1e9, dNext = k + 1 < ts.size() ? D[k + 1] : 1e9;
        if (!(D[k] <= dPrev && D[k] < dNext)) continue;
        const double t = ts[k];
        Vec2 vaIn, paIn, vaOut, paOut, vbIn, pbIn, vbOut, pbOut;
        if (!incomingLine(A, t, W, hA, vaIn, paIn) || !lineFit(A, t + 1e-9, t + W, vaOut, paOut, t, false) ||
            !incomingLine(B, t, W, hB, vbIn, pbIn) || !lineFit(B, t + 1e-9, t + W, vbOut, pbOut, t, false))
          continue;
        const double dt = std::max(k > 0 ? t - ts[k - 1] : 0.0, k + 1 < ts.size() ? ts[k + 1] - t : 0.0);
        const double vrel = (vaIn - vbIn).norm();
        const double margin = opt.margin + 3.0 * sigma + 0.5 * vrel * std::min(dt, 0.05);
        if (D[k] > 2.0 * R + margin) continue;
        const double change = std::max((vaOut - vaIn).norm(), (vbOut - vbIn).norm());
        if (change < opt.minChange + 3.0 * sigma / W) continue;
        // approaching before?
        const Vec2 r0 = pbIn - paIn, vr = vbIn - vaIn;
        if (r0.dot(vr) >= 0.0 && vrel > 1e-9 && r0.norm() > 2.0 * R + margin) continue;
        // contact time: |r0 + vr tau| = 2R, the earlier root; else the closest approach
        double tau = 0.0;
        const double qa = vr.squaredNorm(), qb = 2.0 * r0.dot(vr), qc = r0.squaredNorm() - 4.0 * R * R;
        const double disc = qb * qb - 4.0 * qa * qc;
        if (qa > 1e-12) tau = disc >= 0.0 ? (-qb - std::sqrt(disc)) / (2.0 * qa) : -qb / (2.0 * qa);
        tau = std::clamp(tau, -W, W);
        const double tc = t + tau;
        if (tc - lastT < W) continue;
        lastT = tc;
        const Vec2 pa = paIn + vaIn * tau, pb = pbIn + vbIn * tau;
        const Vec2 line = (pb - pa).norm() > 1e-9 ? Vec2((pb - pa).normalized()) : Vec2(1.0, 0.0);
        const double appA = vaIn.dot(line), appB = -vbIn.dot(line);
        Event e;
        e.t = tc;
        e.type = EventType::BallBall;
        const bool aStrikes = appA >= appB;
        e.ball = aStrikes ? a : b;
        e.other = aStrikes ? b : a;
        e.p = aStrikes ? pa : pb;
        e.speed = appA + appB;
        out.push_back(e);
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Event& x, const Event& y) { return x.t < y.t; });
  return out;
}

}  // namespace carom
