// The figures of `carom empirical` as plot descriptions, and their writer (empirical_figures.h).
#include "carom/report/empirical_figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "carom/core/format.h"
#include "carom/core/units.h"
#include "carom/physics/contact.h"
#include "carom/physics/impact.h"
#include "carom/physics/law.h"
#include "carom/physics/motion.h"
#include "carom/plot/ticks.h"
#include "carom/render/picture.h"
#include "carom/report/empirical_field_map.h"

namespace carom {
namespace {

// the figures' colours (Okabe-Ito): measured blue, model orange, Han green, fitted vermillion
constexpr plot::Colour kFlagged = 0xcc0000;
constexpr plot::Colour kMeasured = 0x0072b2, kMedian = 0x000000, kModel = 0xe69f00, kHan = 0x009e73, kFitted = 0xd55e00,
                       kReference = 0x777777;

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// the range of values kept on an axis: within k robust sigmas of the median (all of them when
// they do not scatter)
struct Keep {
  double lo = -INFINITY, hi = INFINITY;
  bool operator()(double x) const { return std::isfinite(x) && x >= lo && x <= hi; }
};
Keep keepRange(const std::vector<double>& v, double k, size_t minCount) {
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x)) f.push_back(x);
  Keep out;
  if (f.size() < minCount) return out;
  const double m = median(f);
  std::vector<double> dev;
  for (double x : f) dev.push_back(std::abs(x - m));
  const double s = 1.4826 * median(dev);
  if (!(s > 0)) return out;
  out.lo = m - k * s, out.hi = m + k * s;
  return out;
}

// measured dots with their 1-sigma bars (yErr may be empty)
plot::Series dots(const std::string& label, plot::Colour c, double size) {
  plot::Series s;
  s.label = label;
  s.style = plot::SeriesStyle::Points;
  s.colour = c;
  s.markerSize = size;
  s.width = 1.0;
  return s;
}

// the medians of y in bins of x of width h (from 0), bins with at least `minCount` values
plot::Series binnedMedians(const plot::Series& d, double h, int minCount, const std::string& unitOfBin) {
  plot::Series s = dots("median per " + unitOfBin + " bin (" + std::to_string(minCount) + "+ values)", kMedian, 11.0);
  s.style = plot::SeriesStyle::LinePoints;
  s.width = 1.4;
  if (d.x.empty()) return s;
  const double hi = *std::max_element(d.x.begin(), d.x.end());
  const double lo0 = std::floor(*std::min_element(d.x.begin(), d.x.end()) / h) * h;
  for (double lo = lo0; lo <= hi; lo += h) {
    std::vector<double> y;
    for (size_t i = 0; i < d.x.size(); ++i)
      if (d.x[i] >= lo && d.x[i] < lo + h) y.push_back(d.y[i]);
    if (int(y.size()) < minCount) continue;
    s.x.push_back(lo + 0.5 * h);
    s.y.push_back(median(y));
  }
  return s;
}

plot::Series curve(const std::string& label, plot::Colour c, plot::SeriesStyle style = plot::SeriesStyle::Line) {
  plot::Series s;
  s.label = label;
  s.style = style;
  s.colour = c;
  s.width = 2.4;
  return s;
}

// "1 contact", "5 contacts"
std::string count(size_t n, const std::string& noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

// series with no point leave the figure (and its legend): a median with no full bin, say
void dropEmpty(plot::Figure& f) {
  std::erase_if(f.series, [](const plot::Series& s) { return s.x.empty(); });
}

// how many values of a scatter the range left out, for the title
std::string leftOut(int n) {
  if (n == 0) return "";
  return " (" + std::to_string(n) + " outside the range not shown)";
}

// the points of (x, y) inside both ranges go to s (with their error); returns those left out
int fill(plot::Series& s, const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& err,
         const Keep& kx, const Keep& ky) {
  int out = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!kx(x[i]) || !ky(y[i])) {
      ++out;
      continue;
    }
    s.x.push_back(x[i]);
    s.y.push_back(y[i]);
    if (!err.empty()) s.yErr.push_back(std::isfinite(err[i]) ? err[i] : 0.0);
  }
  return out;
}

std::vector<double> span(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * i / std::max(n - 1, 1));
  return v;
}

// the y axis of `f` fitted to its series' values (not to their error bars, which the panel then
// clips), widened to whole ticks; `lo0`, `hi0` are kept inside it when finite
void fitY(plot::Figure& f, double lo0 = NAN, double hi0 = NAN) {
  double lo = INFINITY, hi = -INFINITY;
  for (const plot::Series& s : f.series)
    for (double y : s.y)
      if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
  if (std::isfinite(lo0)) lo = std::min(lo, lo0);
  if (std::isfinite(hi0)) hi = std::max(hi, hi0);
  if (!(lo <= hi)) return;
  // every value the same (a throw figure without contacts and a frictionless law: all 0): a
  // range of one unit either side, or the ticks collapse onto one value
  if (hi - lo < 1e-9 * std::max(1.0, std::abs(hi))) {
    const double h = std::max(0.1 * std::abs(hi), 1.0);
    lo -= h, hi += h;
  }
  const plot::AxisTicks t = plot::linearTicks(lo, hi);
  // 3 % beyond the whole ticks, so a value on a tick at the end is not hidden in the frame
  const double pad = 0.03 * (t.hi - t.lo);
  f.y.min = t.lo - (t.lo < lo ? 0.0 : pad), f.y.max = t.hi + (t.hi > hi ? 0.0 : pad);
}

// the data range of x values, for a curve drawn over it
std::pair<double, double> rangeOf(const std::vector<double>& x, double lo0, double hi0) {
  if (x.empty()) return {lo0, hi0};
  return {std::min(lo0, *std::min_element(x.begin(), x.end())), std::max(hi0, *std::max_element(x.begin(), x.end()))};
}

// the object ball's throw (rad, > 0 towards the striker's tangential motion) when a rolling
// striker at speed v hits a ball at rest at cut angle `cut` (rad), under the model's ball-ball
// law (law == nullptr) or under `law` with parameters p
double throwAt(const Model& model, double v, double cut, const Law* law, const double* p) {
  const double R = model.ball.R;
  const Vec2 c(0.5 * model.table.length, 0.5 * model.table.width);
  const Vec2 line(std::cos(cut), -std::sin(cut));  // the striker moves along +x, tangential part +y
  BallState b1, b2;
  b1.p = c, b1.v = Vec2(v, 0.0);
  setRollingSpin(b1.w, b1.v, R);
  b1.phase = Phase::Rolling;
  b2.p = c + 2.0 * R * line;
  b2.phase = Phase::Stationary;
  const Vec2 tang = Vec2(b1.v - b1.v.dot(line) * line).normalized();
  if (law) law->ballBall(model.ball, model.params, p, b1, b2);
  else resolveBallContact(model, b1, b2, centreAcceleration(model, b1), centreAcceleration(model, b2));
  return std::atan2(b2.v.dot(tang), b2.v.dot(line));
}

}  // namespace

plot::FigureGrid reboundRatioFigure(const EmpiricalResult& r, const Model& model, const EmpiricalFigureTuning& tu) {
  // the contacts with both sides read: ratio, its sigma, the model's ratio; the inverted e
  std::vector<double> vn, ratio, ratioErr, ratioModel, vnE, e, eErr, vnFlag, ratioFlag;
  for (const ShotEmpirics& s : r.shots)
    for (const MeasuredCushionContact& k : s.cushions) {
      if (!k.in.ok || !k.out.ok) continue;
      // flagged readings (outside the physical range) are drawn apart and never fitted
      if (k.flagged()) {
        vnFlag.push_back(k.vnIn), ratioFlag.push_back(k.ratio);
        continue;
      }
      vn.push_back(k.vnIn);
      ratio.push_back(k.ratio);
      ratioErr.push_back(std::hypot(k.out.sigma, k.ratio * k.in.sigma) / std::max(k.vnIn, 1e-3));
      ratioModel.push_back(k.ratioModel);
      if (std::isfinite(k.e)) vnE.push_back(k.vnIn), e.push_back(k.e), eErr.push_back(k.eSigma);
    }
  const Keep kv = keepRange(vn, tu.clipMads, size_t(tu.minClipCount));

  // left: the ratio the tracks show against the ratio the model gives for the same states
  plot::Figure a;
  a.width = 700;
  a.height = 520;
  a.x.label = "incoming normal speed v_n (m/s)";
  a.y.label = "normal rebound ratio -v_out,n / v_in,n";
  a.x.min = 0.0;
  plot::Series m = dots("", kMeasured, 6.0), mm = dots("", kModel, 3.5);
  const Keep kr = keepRange(ratio, tu.clipMads, size_t(tu.minClipCount));
  const int out = fill(m, vn, ratio, ratioErr, kv, kr);
  fill(mm, vn, ratioModel, {}, kv, kr);
  m.label = "measured, per contact (" + std::to_string(m.x.size()) + "), 1-sigma bars";
  mm.label = "model's law, each contact's incoming state";
  a.series.push_back(m);
  a.series.push_back(mm);
  if (!vnFlag.empty()) {
    // drawn at their values, clamped into the panel's range so an outlier does not squash it
    plot::Series f = dots("flagged: ratio outside [0, 1] or e > 1, not fitted (" + std::to_string(vnFlag.size()) + ")",
                          kFlagged, 7.0);
    for (size_t i = 0; i < vnFlag.size(); ++i)
      f.x.push_back(vnFlag[i]), f.y.push_back(std::clamp(ratioFlag[i], -0.2, 1.2));
    a.series.push_back(f);
  }
  a.series.push_back(binnedMedians(m, tu.ratioBin, tu.minBinCount, fmt("%g", tu.ratioBin) + " m/s"));
  // what Eq. 26 (and the fitted e) mean for the ratio: Han's law on a rolling ball hitting head-on,
  // mu from Eq. 27 at normal incidence (or the fitted mu0)
  {
    auto headOn = [&model](double v, double eRail, double mu) {
      Vec2 vel(0.0, v);
      Vec3 w;
      setRollingSpin(w, vel, model.ball.R);
      hanCushionImpact(model.ball, model.params.eps, std::clamp(eRail, 0.0, 1.0), mu, vel, w, Vec2(0.0, 1.0));
      return -vel.y() / v;
    };
    const double vmax = rangeOf(m.x, 0.0, 0.5).second;
    const std::vector<double> vs = span(0.05, vmax, tu.curvePoints);
    plot::Series h = curve("Han's law with Eq. 26, rolling ball head-on", kHan);
    for (double v : vs) h.x.push_back(v), h.y.push_back(headOn(v, hanRailRestitution(v), hanRailFriction(0.0)));
    a.series.push_back(h);
    if (r.lawsFitted && std::isfinite(r.laws.e[0])) {
      const EmpiricalLaws& L = r.laws;
      const double mu0 = L.muMeasured ? L.mu[0] : hanRailFriction(0.0);
      plot::Series fh = curve("the fitted e(v_n), rolling ball head-on", kFitted);
      for (double v : vs) fh.x.push_back(v), fh.y.push_back(headOn(v, L.e[0] + L.e[1] * v + L.e[2] * v * v, mu0));
      a.series.push_back(fh);
    }
  }
  fitY(a, 0.0);
  dropEmpty(a);
  a.title = "normal rebound ratio: " + count(vn.size(), "contact") + leftOut(out);

  // right: the restitution of Han's law that gives each contact's rebound, against the laws
  plot::Figure b = a;
  b.series.clear();
  b.y.label = "restitution e of Han's law (inverted per contact)";
  plot::Series me = dots("", kMeasured, 5.0);
  const int outE = fill(me, vnE, e, eErr, kv, keepRange(e, tu.clipMads, size_t(tu.minClipCount)));
  me.label = "inverted per contact (" + std::to_string(me.x.size()) + "), 1-sigma bars";
  b.series.push_back(me);
  b.series.push_back(binnedMedians(me, tu.ratioBin, tu.minBinCount, fmt("%g", tu.ratioBin) + " m/s"));
  const double hi = rangeOf(me.x, 0.0, 0.5).second;  // Eq. 26 from rest to the fastest contact
  plot::Series han = curve("Han Eq. 26: e = 0.39 + 0.257 v - 0.044 v^2", kHan);
  for (double v : span(0.0, hi, tu.curvePoints)) han.x.push_back(v), han.y.push_back(hanRailRestitution(v));
  // the model's own e(v_n) when its cushion law states one (Law::restitution)
  const RailRestitution modelE = model.railRestitution();
  if (modelE.form == RailRestitution::Form::Quadratic) {
    plot::Series ms = curve("model: " + modelE.text, kModel, plot::SeriesStyle::Dashed);
    for (double v : han.x) ms.x.push_back(v), ms.y.push_back(modelE.at(v));
    b.series.push_back(han);
    b.series.push_back(ms);
  } else {
    if (modelE.form == RailRestitution::Form::HanEq26) han.label += " (the model's law)";
    b.series.push_back(han);
  }
  if (r.lawsFitted && std::isfinite(r.laws.e[0])) {
    const EmpiricalLaws& L = r.laws;
    plot::Series f = curve("fitted: e = " + fmt("%.3f", L.e[0]) + fmt(" %+.3f", L.e[1]) + " v" + fmt(" %+.3f", L.e[2]) +
                               " v^2 (" + count(size_t(L.eContacts), "contact") + ")",
                           kFitted);
    for (double v : han.x) f.x.push_back(v), f.y.push_back(L.e[0] + L.e[1] * v + L.e[2] * v * v);
    b.series.push_back(f);
  }
  fitY(b, 0.0);
  dropEmpty(b);
  b.title = "restitution of Han's law: " + count(vnE.size(), "contact") + leftOut(outE);

  plot::FigureGrid g;
  g.title =
      "Cushion rebounds against the incoming normal speed (the ratio is not e: with the nose above the "
      "centre, part of the impulse goes into the cloth, Han Eq. 24)";
  g.columns = 2;
  g.panels = {a, b};
  return g;
}

plot::Figure reboundAngleFigure(const EmpiricalResult& r, const Model&, const EmpiricalFigureTuning& tu) {
  std::vector<double> in, outA, err, outModel;
  for (const ShotEmpirics& s : r.shots)
    for (const MeasuredCushionContact& k : s.cushions) {
      if (!k.in.ok || !k.out.ok) continue;
      in.push_back(k.angleIn * kDegPerRad);
      outA.push_back(k.angleOut * kDegPerRad);
      err.push_back(k.out.sigma / std::max(k.out.v.norm(), 1e-3) * kDegPerRad);
      outModel.push_back(k.angleOutModel * kDegPerRad);
    }
  plot::Figure f;
  f.width = 900;
  f.height = 620;
  f.x.label = "incidence angle from the normal (deg)";
  f.y.label = "rebound angle from the normal (deg, > 0 on the incoming side)";
  f.x.min = 0.0;
  f.x.max = 90.0;
  // a rebound beyond +-90 deg from the normal would run back into the cushion: a misread contact
  Keep ky = keepRange(outA, tu.clipMads, size_t(tu.minClipCount));
  ky.lo = std::max(ky.lo, -90.0), ky.hi = std::min(ky.hi, 90.0);
  const Keep kx{0.0, 90.0};
  plot::Series m = dots("", kMeasured, 6.0), mm = dots("", kModel, 3.5);
  const int out = fill(m, in, outA, err, kx, ky);
  fill(mm, in, outModel, {}, kx, ky);
  m.label = "measured, per contact (" + std::to_string(m.x.size()) + "), 1-sigma bars";
  mm.label = "model's law, each contact's incoming state and spin";
  plot::Series mirror = curve("mirror: rebound = incidence", kReference, plot::SeriesStyle::Dashed);
  mirror.width = 1.6;
  mirror.x = {0.0, 90.0};
  mirror.y = {0.0, 90.0};
  f.series = {mirror, m, mm, binnedMedians(m, tu.angleBin, tu.minBinCount, fmt("%g", tu.angleBin) + " deg")};
  fitY(f);
  dropEmpty(f);
  f.title = "Cushion rebound angle against incidence: " + count(in.size(), "contact") + leftOut(out);
  return f;
}

plot::Figure throwFigure(const EmpiricalResult& r, const Model& model, const EmpiricalFigureTuning& tu) {
  std::vector<double> cut, thr, err, thrModel, speeds;
  for (const ShotEmpirics& s : r.shots)
    for (const BallContact& k : s.balls) {
      if (!std::isfinite(k.throwAngle)) continue;
      cut.push_back(k.cut * kDegPerRad);
      thr.push_back(k.throwAngle * kDegPerRad);
      const double dv = (k.objectOut.v - k.objectIn.v).norm();
      err.push_back(std::hypot(k.objectOut.sigma, k.objectIn.sigma) / std::max(dv, 1e-3) * kDegPerRad);
      thrModel.push_back(k.throwModel * kDegPerRad);
      speeds.push_back(k.strikerIn.v.norm());
    }
  const double v = speeds.empty()
      ? tu.throwSpeedDefault
      : std::max(tu.throwSpeedStep, std::round(median(speeds) / tu.throwSpeedStep) * tu.throwSpeedStep);
  plot::Figure f;
  f.width = 900;
  f.height = 620;
  f.x.label = "cut angle (deg)";
  f.y.label = "object ball throw (deg, > 0 towards the striker's tangential motion)";
  f.x.min = 0.0;
  f.x.max = 90.0;
  const Keep kx{0.0, 90.0}, ky = keepRange(thr, tu.clipMads, size_t(tu.minClipCount));
  plot::Series m = dots("", kMeasured, 6.0), mm = dots("", kModel, 3.5);
  const int out = fill(m, cut, thr, err, kx, ky);
  fill(mm, cut, thrModel, {}, kx, ky);
  m.label = "measured, per contact (" + std::to_string(m.x.size()) + "), 1-sigma bars";
  mm.label = "model's law, each contact's incoming state";
  plot::Series none = curve("frictionless (Han Eq. 9-11): no throw", kReference, plot::SeriesStyle::Dashed);
  none.width = 1.6;
  none.x = {0.0, 90.0};
  none.y = {0.0, 0.0};
  f.series = {none, m, mm};
  // the laws' throw over cut angles for a rolling striker onto a ball at rest
  const std::string at = fmt("%.1f", v) + " m/s rolling striker, object at rest";
  const std::vector<double> cuts = span(0.0, 89.0, tu.curvePoints);
  plot::Series law = curve("model's ball-ball law, " + at, kModel);
  const ActiveLaw& active = model.impactLaw(LawKind::BallImpact);
  if (active.law) law.label = "model (" + std::string(active.law->name) + "), " + at;
  for (double c : cuts) law.x.push_back(c), law.y.push_back(throwAt(model, v, c / kDegPerRad, nullptr, nullptr) * kDegPerRad);
  f.series.push_back(law);
  const Law* friction = findLaw("ball_friction_constant");
  if (r.lawsFitted && std::isfinite(r.laws.muBall) && friction) {
    const double mu = r.laws.muBall;
    plot::Series fit = curve(
        "fitted mu_ball = " + fmt("%.3f", mu) + " (" + count(size_t(r.laws.muBallContacts), "contact") + "), " + at,
        kFitted);
    for (double c : cuts) fit.x.push_back(c), fit.y.push_back(throwAt(model, v, c / kDegPerRad, friction, &mu) * kDegPerRad);
    f.series.push_back(fit);
  }
  f.series.push_back(binnedMedians(m, tu.cutBin, tu.minBinCount, fmt("%g", tu.cutBin) + " deg"));
  fitY(f);
  dropEmpty(f);
  f.title = "Ball-ball throw against cut angle: " + count(cut.size(), "contact") + leftOut(out);
  return f;
}

double modelRollingDecel(const Model& model, double v) {
  const double m = model.ball.m, R = model.ball.R;
  double decel = model.rollDecel();
  if (!model.hasMotionEffects()) return decel;
  // a rolling ball at the table's centre moving along +x
  BallState b;
  b.p = Vec2(0.5 * model.table.length, 0.5 * model.table.width);
  b.v = Vec2(v, 0.0);
  setRollingSpin(b.w, b.v, R);
  b.phase = Phase::Rolling;
  const BallView view{b, m, R, model.params.g, 0.0};
  for (const ActiveLaw& l : model.laws) {
    if (l.law->kind != LawKind::Motion || !l.law->motion) continue;
    const void* data = l.data.get();
    std::shared_ptr<void> own;  // a law that writes into its data gets its own copy
    if (l.law->shotData && data) own = l.law->shotData(data), data = own.get();
    const Wrench w = l.law->motion(view, l.params.data(), data);
    // the rolling constraint: a = 5/(7 m) (F + (T_y, -T_x) / R)
    const double ax = 5.0 / (7.0 * m) * (w.F.x() + w.T.y() / R);
    decel -= ax;
  }
  return decel;
}

plot::Figure decelerationFigure(const EmpiricalResult& r, const Model& model, const EmpiricalFigureTuning& tu) {
  std::vector<double> speed, decel, err;
  for (const ShotEmpirics& s : r.shots)
    for (const RollingWindow& w : s.windows) {
      speed.push_back(w.v.norm());
      decel.push_back(w.decel());
      err.push_back(w.sigmaA);
    }
  plot::Figure f;
  f.width = 900;
  f.height = 620;
  f.x.label = "rolling speed (m/s)";
  f.y.label = "deceleration along -v (m/s^2)";
  f.x.min = 0.0;
  // a window's deceleration scatters with its own sigma (0.4 m/s^2 for a short one against
  // 1e-3 for a long one): the range is clipped from 5 windows on, so a few outliers do not
  // squash the rest
  const Keep kx = keepRange(speed, tu.clipMads, size_t(tu.minClipCount)),
             ky = keepRange(decel, tu.clipMads, std::min<size_t>(5, size_t(tu.minClipCount)));
  // thousands of windows: dots alone (their sigma is in rolling.csv), bars would hide them
  plot::Series m = dots("", kMeasured, 4.0);
  const int out = fill(m, speed, decel, {}, kx, ky);
  m.label = "measured, per rolling window (" + std::to_string(m.x.size()) + ")";
  f.series.push_back(m);
  const double hi = rangeOf(m.x, 0.0, 0.5).second;
  plot::Series mr = curve("", kModel);
  for (double v : span(0.0, hi, tu.curvePoints)) mr.x.push_back(v), mr.y.push_back(modelRollingDecel(model, v));
  mr.label = model.hasMotionEffects()
      ? "model: 5/7 M_R/(m R) and the scene's motion laws (along +x at the table's centre)"
      : "model: 5/7 M_R/(m R) = " + fmt("%.4f", model.rollDecel()) + " m/s^2 (M_R = " + fmt("%.2e", model.params.M_R) +
          " N m)";
  f.series.push_back(mr);
  f.series.push_back(binnedMedians(m, tu.speedBin, tu.minBinCount, fmt("%g", tu.speedBin) + " m/s"));
  fitY(f, 0.0);
  dropEmpty(f);
  f.title = "Rolling deceleration against speed: " + count(speed.size(), "window") + leftOut(out);
  return f;
}

std::vector<std::string> writeEmpiricalFigures(FigureSink& sink, const EmpiricalResult& r, const Model& model,
                                               const std::string& dir) {
  const std::string d = dir + "/";
  std::vector<std::string> names;
  auto add = [&](const std::vector<std::string>& written) {
    for (const std::string& path : written) names.push_back(std::filesystem::path(path).filename().string());
  };
  add(sink.chart(reboundRatioFigure(r, model), d + "rebound_ratio.svg", ChartFiles::PngOrSvg));
  if (const std::optional<render::Picture> map = fieldMapPicture(r.field, model);
      map && sink.picture(*map, d + "field.png"))
    names.push_back("field.png");
  const std::pair<const char*, plot::Figure> plots[] = {{"rebound_angle", reboundAngleFigure(r, model)},
                                                        {"throw", throwFigure(r, model)},
                                                        {"deceleration", decelerationFigure(r, model)}};
  for (const auto& [name, fig] : plots) add(sink.chart(fig, d + name + ".svg", ChartFiles::PngOrSvg));
  return names;
}

}  // namespace carom
