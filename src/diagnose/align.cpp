#include "carom/diagnose/align.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "carom/diagnose/detect_events.h"
#include "carom/diagnose/optimize.h"

namespace carom {
namespace {
// the share of the least mean speed a run from rest requires below which the rows after it show
// a ball slowed by an event: sliding cloth friction (mu g, about 2 m/s^2) takes under 0.3 m/s in
// the 0.12 s the rows span, a cushion a third and more
constexpr double kSlowedShare = 0.7;
// ... read only on a chord of at least this many move thresholds: a short chord's noise (its
// ends each within the noise) would make a slow ball look slowed and turn its aim
constexpr double kSlowedChord = 4.0;
}  // namespace

StrikeEstimate estimateStrike(const Measurement& m, const std::vector<std::string>& ids, double sigma,
                              const State* before) {
  StrikeEstimate best;
  const double threshold = std::max(5.0 * sigma, 0.003);
  // a path that turns by more than 45 degrees has met something (a cushion, a ball)
  const double cosTurn = std::cos(std::numbers::pi / 4);
  double bestMove = INFINITY;
  for (const Track& tr : m.tracks) {
    auto it = std::find(ids.begin(), ids.end(), tr.ball);
    if (it == ids.end() || tr.samples.size() < 3) continue;
    const auto& s = tr.samples;
    // first sample clearly away from the first position, and the ball keeps going: the next
    // two samples are away too and the ball moves on (the distance grows, or the second moves
    // clearly from the first: a cushion may turn it back; a single noisy sample is no start)
    auto dist = [&](size_t j) { return (s[j].p - s[0].p).norm(); };
    // a first row already away from where the scene puts the ball: it moved before the data
    // start (its rest rows dropped, or the recording started late), from the scene's position
    const size_t idx = size_t(it - ids.begin());
    const bool awayAtFirst = before && (s[0].p - before->balls[idx].p).norm() >= threshold;
    size_t k = awayAtFirst ? 0 : 1;
    while (!awayAtFirst && k + 2 < s.size() &&
           !(dist(k) >= threshold && dist(k + 1) >= threshold &&
             (dist(k + 2) > dist(k) || (s[k + 2].p - s[k].p).norm() >= threshold)))
      ++k;
    if (k + 2 >= s.size()) continue;
    if (s[k].t >= bestMove) continue;
    // rest position: mean of the samples before k (within the threshold of the first)
    Vec2 p0 = Vec2::Zero();
    for (size_t j = 0; j < k; ++j) p0 += s[j].p / double(k);
    // a ball whose second row, one spacing after the first, is already away moves from its
    // first row: it may have been struck before it, from where the scene puts it
    std::vector<double> gaps;
    for (size_t j = 1; j < std::min<size_t>(s.size(), 12); ++j) gaps.push_back(s[j].t - s[j - 1].t);
    std::nth_element(gaps.begin(), gaps.begin() + long(gaps.size() / 2), gaps.end());
    const double spacing = std::max(gaps[gaps.size() / 2], 1e-4);
    const bool fromFirst = awayAtFirst || (k == 1 && s[1].t - s[0].t <= 1.5 * spacing);
    if (fromFirst && before) p0 = before->balls[idx].p;
    double tRest = fromFirst ? s[0].t - spacing : s[k - 1].t;
    // velocity from the first moving samples (up to 0.06 s or 4 samples)
    size_t e = k;
    // ... and only while the path runs straight on: a step that turns by more than 45 degrees
    // from the chord so far is an event (a cushion right after the strike)
    auto straightOn = [&](size_t j) {
      const Vec2 chord = s[j].p - s[k].p, step = s[j + 1].p - s[j].p;
      return j == k || chord.norm() < threshold || step.dot(chord) > cosTurn * step.norm() * chord.norm();
    };
    while (e + 1 < s.size() && (e - k < 3 || s[e + 1].t - s[k].t <= 0.06) && s[e + 1].t - s[k].t <= 0.12 &&
           straightOn(e))
      ++e;
    Vec2 v, pk;
    if (!trackVelocity(tr, s[k].t, s[e].t, v, &pk) || v.norm() < 1e-6) {
      const double dt = k > 0 ? s[k].t - s[k - 1].t : spacing;
      if (dt <= 0.0) continue;
      v = (s[k].p - p0) / dt;
      pk = s[k].p;
    }
    // the run from the rest position to the first moving row is straight: where the rows after
    // it turn away from that line by more than 45 degrees, an event lies between (a cushion
    // within a frame of the strike), the line from the rest position is the direction of the
    // strike and the rows show a speed after that event. The ball ran the line since the last
    // rest row (within one spacing when it moves from its first row) at least, so that speed
    // is the guess (the strike fit's box spans half to twice it), and the strike time then
    // hangs on the speed: t = tMove - chord / speed
    // The same holds where the rows show a ball slower than the run requires: it ran the chord
    // within the time since the last rest row, so at least chord / that time on average, and
    // the cloth takes a few percent of that within a few rows; rows at under kSlowedShare of it
    // show a speed after an event (a cushion it met straight on, within the first frame)
    const Vec2 chord = s[k].p - p0;
    const double runTime = awayAtFirst ? spacing : std::max(s[k].t - tRest, 1e-4);
    // (the last row at rest: the row before the first moving one where it still sits at the
    // rest position, else the rest time allowed for)
    const double sinceRest =
        k > 0 && (s[k - 1].p - p0).norm() < threshold ? std::max(s[k].t - s[k - 1].t, 1e-4) : runTime;
    const bool slowed =
        chord.norm() >= kSlowedChord * threshold && v.norm() < kSlowedShare * chord.norm() / sinceRest;
    const bool turned =
        chord.norm() >= threshold && (v.dot(chord) < cosTurn * v.norm() * chord.norm() || slowed);
    if (turned) {
      v = chord.normalized() * std::max(v.norm(), chord.norm() / runTime);
      pk = s[k].p;
    }
    if (awayAtFirst) tRest = std::min(tRest, s[k].t - chord.norm() / v.norm() - spacing);
    // run the line back to the rest position
    const double back = (pk - p0).dot(v.normalized()) / v.norm();
    double ts = s[k].t - back;
    ts = std::clamp(ts, tRest, s[k].t);
    bestMove = s[k].t;
    best.found = true;
    best.ball = int(idx);
    best.t = ts;
    best.tRest = tRest;
    best.spacing = spacing;
    best.tMove = s[k].t;
    best.chord = turned || awayAtFirst ? chord.norm() : 0.0;
    best.p = p0;
    best.v = v;
    best.aimDeg = std::atan2(v.y(), v.x()) * 180.0 / std::numbers::pi;
  }
  return best;
}

double firstRunEnd(const std::vector<Event>& measured, int ball, double tStrike, double cap, double gap) {
  for (const Event& e : measured)
    if (e.t > tStrike + gap && (e.ball == ball || (e.type == EventType::BallBall && e.other == ball)))
      return std::min(e.t - gap, tStrike + cap);
  return tStrike + cap;
}

double alignTime(const Model& model, const Simulation& shot, const Measurement& m, int ball, double guess,
                 double window, double range) {
  const Track* tr = m.find(shot.ids[size_t(ball)]);
  if (!tr || tr->samples.size() < 2) return guess;
  std::vector<TrackSample> win;
  for (const TrackSample& s : tr->samples)
    if (s.t >= guess - range && s.t <= guess + window) win.push_back(s);
  if (win.size() < 2) return guess;
  auto f = [&](const VecX& x) {
    double e = 0.0;
    for (const TrackSample& s : win) e += (shot.stateAt(model, ball, s.t - x[0]).p - s.p).squaredNorm();
    return e;
  };
  Box box{VecX::Constant(1, guess - range), VecX::Constant(1, guess + range)};
  NelderMeadOptions o;
  o.maxEvals = 200;
  o.initialStep = 0.05;
  o.xTol = 1e-5;
  // start from a few points: the objective has flat parts when the window is short
  std::vector<VecX> starts = {VecX::Constant(1, guess), VecX::Constant(1, guess - 0.5 * range),
                              VecX::Constant(1, guess + 0.5 * range)};
  return nelderMeadMultiStart(f, starts, box, o).x[0];
}

}  // namespace carom
