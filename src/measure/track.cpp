#include "carom/measure/track.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "carom/core/error.h"
#include "carom/core/format.h"
#include "carom/core/params.h"

namespace carom {
Vec2 Track::positionAt(double t) const {
  CAROM_DEMAND(!samples.empty());
  if (t <= samples.front().t) return samples.front().p;
  if (t >= samples.back().t) return samples.back().p;
  auto it = std::upper_bound(samples.begin(), samples.end(), t, [](double x, const TrackSample& s) { return x < s.t; });
  const TrackSample& b = *it;
  const TrackSample& a = *(it - 1);
  const double f = (t - a.t) / (b.t - a.t);
  return a.p + f * (b.p - a.p);
}

double medianSpacing(const Track& tr) {
  std::vector<double> d;
  for (size_t i = 1; i < tr.samples.size(); ++i) d.push_back(tr.samples[i].t - tr.samples[i - 1].t);
  if (d.empty()) return 0.02;
  std::nth_element(d.begin(), d.begin() + long(d.size() / 2), d.end());
  return std::max(d[d.size() / 2], 1e-4);
}

const Track* Measurement::find(const std::string& ball) const {
  for (const Track& t : tracks)
    if (t.ball == ball) return &t;
  return nullptr;
}

Track* Measurement::find(const std::string& ball) {
  for (Track& t : tracks)
    if (t.ball == ball) return &t;
  return nullptr;
}

double Measurement::t0() const {
  double t = INFINITY;
  for (const Track& tr : tracks)
    if (!tr.empty()) t = std::min(t, tr.t0());
  return std::isfinite(t) ? t : 0.0;
}

double Measurement::t1() const {
  double t = -INFINITY;
  for (const Track& tr : tracks)
    if (!tr.empty()) t = std::max(t, tr.t1());
  return std::isfinite(t) ? t : 0.0;
}

size_t Measurement::sampleCount() const {
  size_t n = 0;
  for (const Track& t : tracks) n += t.samples.size();
  return n;
}

Measurement buildMeasurement(std::vector<RawSample> rows, const std::string& source, const std::string& format) {
  Measurement m;
  m.source = source;
  m.format = format;
  // one list of rows per ball, in order of first appearance
  std::vector<std::vector<RawSample>> per;
  for (RawSample& r : rows) {
    if (!std::isfinite(r.t))
      throw InputError(source + ":" + std::to_string(r.line), "time is empty or not a finite number");
    if (r.ball.empty()) throw InputError(source + ":" + std::to_string(r.line), "empty ball id");
    Track* tr = m.find(r.ball);
    if (!tr) {
      m.tracks.push_back(Track{r.ball, {}, {}});
      per.emplace_back();
      tr = &m.tracks.back();
    }
    per[size_t(tr - m.tracks.data())].push_back(r);
  }
  // a clock in ms or µs, or a stray huge time, would make every later step walk a span no shot has
  const RawSample* earliest = nullptr;
  const RawSample* latest = nullptr;
  for (const RawSample& r : rows) {
    if (!earliest || r.t < earliest->t) earliest = &r;
    if (!latest || r.t > latest->t) latest = &r;
  }
  if (earliest && latest->t - earliest->t > kMaxMeasurementSpan)
    throw InputError(source + ":" + std::to_string(latest->line),
                     "time " + fmt("%.6g", latest->t) + " s is " + fmt("%.3g", latest->t - earliest->t) +
                         " s after the first row (line " + std::to_string(earliest->line) + "), more than the " +
                         fmt("%g", kMaxMeasurementSpan) +
                         " s a measurement may span: times in ms or µs, or one measurement file per shot?");
  int unsorted = 0, duplicates = 0, gaps = 0, averaged = 0;
  double maxApart = 0.0;
  for (size_t k = 0; k < m.tracks.size(); ++k) {
    auto& rs = per[k];
    for (size_t i = 1; i < rs.size(); ++i) unsorted += rs[i].t < rs[i - 1].t;
    std::stable_sort(rs.begin(), rs.end(), [](const RawSample& a, const RawSample& b) { return a.t < b.t; });
    Track& tr = m.tracks[k];
    for (size_t i = 0; i < rs.size(); ++i) {
      const RawSample& r = rs[i];
      const bool gap = !std::isfinite(r.x) || !std::isfinite(r.y);
      // the same time twice: identical rows are dropped, different positions are an error
      if (i > 0 && r.t == rs[i - 1].t) {
        const RawSample& q = rs[i - 1];
        const bool qgap = !std::isfinite(q.x) || !std::isfinite(q.y);
        if (gap || qgap || (q.x == r.x && q.y == r.y)) {
          ++duplicates;
          if (!gap && qgap && !tr.gapTimes.empty() && tr.gapTimes.back() == r.t) {
            tr.gapTimes.pop_back();  // a gap and a position at the same time: keep the position
            --gaps;
            tr.samples.push_back({r.t, Vec2(r.x, r.y)});
          }
          continue;
        }
        // two positions of one ball at one time: a clock snapped to a coarse grid puts two
        // consecutive frames on one time; close positions are averaged (noted), positions
        // too far apart for one ball within a frame are an error (two balls under one id?)
        const double d = std::hypot(r.x - q.x, r.y - q.y);
        if (d > kMaxSameTimeDistance)
          throw InputError(source + ":" + std::to_string(r.line),
                           "ball \"" + r.ball + "\" has two different positions at t = " + fmtFixed(r.t, 6) + " s, " +
                               fmtFixed(d, 3) + " m apart (lines " + std::to_string(q.line) + " and " +
                               std::to_string(r.line) + ")");
        ++averaged;
        maxApart = std::max(maxApart, d);
        TrackSample& last = tr.samples.back();
        last.p = 0.5 * (last.p + Vec2(r.x, r.y));
        continue;
      }
      if (gap) {
        tr.gapTimes.push_back(r.t);
        ++gaps;
      } else {
        tr.samples.push_back({r.t, Vec2(r.x, r.y)});
      }
    }
  }
  if (unsorted > 0)
    m.notes.push_back("rows were not in time order (" + std::to_string(unsorted) + " out of order); sorted per ball");
  if (duplicates > 0) m.notes.push_back(std::to_string(duplicates) + " duplicated rows dropped");
  if (averaged > 0)
    m.notes.push_back(std::to_string(averaged) + " times with two different positions of one ball (up to " +
                      fmtMm(maxApart, 1) + " mm apart, a coarse clock?): averaged");
  if (gaps > 0) m.notes.push_back(std::to_string(gaps) + " rows with an empty or NaN position treated as gaps");
  for (const Track& t : m.tracks)
    if (t.samples.empty()) m.notes.push_back("ball \"" + t.ball + "\" has no usable sample");
  return m;
}

size_t thinMeasurement(Measurement& m, double minInterval) {
  if (!(minInterval > 0.0)) return 0;
  const size_t before = m.sampleCount();
  double densest = INFINITY;  // smallest interval between two samples of one ball, s
  for (Track& tr : m.tracks) {
    std::vector<TrackSample>& s = tr.samples;
    if (s.size() < 3) continue;
    size_t kept = 1;
    for (size_t i = 1; i < s.size(); ++i) {
      densest = std::min(densest, s[i].t - s[i - 1].t);
      if (i + 1 == s.size() || s[i].t - s[kept - 1].t >= minInterval - 1e-12) s[kept++] = s[i];
    }
    s.resize(kept);
    s.shrink_to_fit();
  }
  const size_t dropped = before - m.sampleCount();
  m.thinned += dropped;
  if (dropped > 0)
    m.notes.push_back("thinned to one sample per ball every " + fmt("%g", minInterval * 1e3) + " ms (" +
                      std::to_string(before) + " samples, up to " + std::to_string(long(std::lround(1.0 / densest))) +
                      " per second, became " + std::to_string(m.sampleCount()) +
                      "): a comparison needs no denser track");
  return dropped;
}

void checkAgainstScene(Measurement& m, const Model& model, const std::vector<std::string>& ids, double tolerance) {
  // unknown ids
  for (const Track& t : m.tracks) {
    if (std::find(ids.begin(), ids.end(), t.ball) != ids.end()) continue;
    std::string known;
    for (const auto& id : ids) known += (known.empty() ? "" : ", ") + id;
    throw InputError(m.source,
                     "unknown ball id \"" + t.ball + "\" (the scene has " + known + "; did you mean \"" +
                         closestName(t.ball, ids) + "\"? --rename maps names)");
  }
  // scene balls the tracker never saw are not compared: say so
  for (const auto& id : ids) {
    const Track* t = m.find(id);
    if (!t) m.notes.push_back("ball \"" + id + "\" of the scene has no track in the measurement: not compared");
  }
  // samples off the table become gaps
  const double L = model.table.length, W = model.table.width;
  for (Track& t : m.tracks) {
    std::vector<TrackSample> kept;
    int off = 0;
    double firstOff = 0.0;
    for (const TrackSample& s : t.samples) {
      const bool out =
          s.p.x() < -tolerance || s.p.x() > L + tolerance || s.p.y() < -tolerance || s.p.y() > W + tolerance;
      if (out) {
        if (off++ == 0) firstOff = s.t;
        t.gapTimes.push_back(s.t);
      } else {
        kept.push_back(s);
      }
    }
    if (off == 0) continue;
    if (2 * off > int(t.samples.size()))
      throw InputError(m.source,
                       "track of ball \"" + t.ball + "\" lies outside the " + fmtFixed(L, 3) + " x " + fmtFixed(W, 3) +
                           " m table (" + std::to_string(off) + " of " + std::to_string(t.samples.size()) +
                           " samples); wrong units, table preset or axis orientation?");
    std::sort(t.gapTimes.begin(), t.gapTimes.end());
    m.notes.push_back(std::to_string(off) + " samples of \"" + t.ball +
                      "\" lie outside the table and were treated as gaps (first at t = " + fmtFixed(firstOff, 3) +
                      " s)");
    t.samples = std::move(kept);
  }
}

void renameBalls(Measurement& m, const std::map<std::string, std::string>& map) {
  for (Track& t : m.tracks) {
    auto it = map.find(t.ball);
    if (it != map.end()) t.ball = it->second;
  }
  for (size_t i = 0; i < m.tracks.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (m.tracks[i].ball == m.tracks[j].ball)
        throw InputError(m.source, "two tracks are both called \"" + m.tracks[i].ball + "\" after renaming");
}

void mirrorY(Measurement& m, double W) {
  for (Track& t : m.tracks)
    for (TrackSample& s : t.samples) s.p.y() = W - s.p.y();
  m.notes.push_back("y mirrored (y -> W - y)");
}

}  // namespace carom
