// The figure of an impact-law sweep, as a plot::FigureGrid (law_figure.h).
#include "carom/report/law_figure.h"

#include <algorithm>
#include <cstdio>

#include "carom/core/format.h"
#include "carom/plot/ticks.h"

namespace carom {
namespace {
// a sweep value in a title or a legend: %g, with the rounding noise of a start:stop:step list
// (1e-17 for 0) shown as 0
std::string sweepValue(double x) { return fmt("%g", std::abs(x) < 1e-12 ? 0.0 : x); }
template <class T>
void addUnique(std::vector<T>& v, const T& x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
}
}  // namespace

plot::FigureGrid lawSweepFigure(LawKind kind, const std::vector<SweepRow>& rows) {
  const bool cushion = kind == LawKind::CushionImpact;
  // series: laws (dash), spin pairs (colour), speeds (panel rows)
  std::vector<std::string> laws;
  std::vector<std::pair<double, double>> spins;  // (side, top)
  std::vector<double> speeds;
  for (const SweepRow& r : rows) {
    addUnique(laws, r.law);
    addUnique(spins, std::make_pair(r.side, r.top));
    addUnique(speeds, r.speed);
  }
  const std::vector<std::vector<double>> dashes = {{}, {7, 4}, {2, 3}, {10, 3}};
  const std::string xLabel = cushion ? "incidence angle from the normal (deg)" : "cut angle (deg)";
  const std::string yLabel[2] = {cushion ? "rebound angle from the normal (deg)" : "object ball throw angle (deg)",
                                 cushion ? "rebound speed (m/s)" : "cue ball deflection (deg)"};
  auto value = [cushion](const SweepRow& r, int q) {
    return q == 0 ? r.outAngleDeg : (cushion ? r.outSpeed : r.cueDeflectionDeg);
  };

  // one scale per quantity for every speed, so the rows compare at a glance
  std::vector<double> xs, ys[2];
  for (const SweepRow& r : rows) {
    xs.push_back(r.angleDeg);
    for (int q = 0; q < 2; ++q) ys[q].push_back(value(r, q));
  }
  const plot::AxisTicks xt = plot::axisTicks({}, xs), yt[2] = {plot::axisTicks({}, ys[0]), plot::axisTicks({}, ys[1])};

  plot::FigureGrid g;
  g.title = std::string(cushion ? "cushion" : "ball-ball") + " impact: colour = spin (side, top in units of V/R), " +
      "line = law";
  g.columns = 2;
  for (size_t si = 0; si < std::max<size_t>(speeds.size(), 1); ++si)
    for (int q = 0; q < 2; ++q) {
      plot::Figure f;
      f.width = 560;
      f.height = 380;
      if (!speeds.empty()) f.title = "V = " + sweepValue(speeds[si]) + " m/s";
      f.x = {xLabel, plot::AxisScale::Linear, xt.lo, xt.hi, {}};
      // 3 % beyond the whole ticks, so a line at the edge (no throw at all) is not hidden in the frame
      const double pad = 0.03 * (yt[q].hi - yt[q].lo);
      f.y = {yLabel[q], plot::AxisScale::Linear, yt[q].lo - pad, yt[q].hi + pad, {}};
      // the legend once, in the first panel
      f.legend = si == 0 && q == 0 ? plot::LegendPlace::Auto : plot::LegendPlace::None;
      for (size_t li = 0; li < laws.size(); ++li)
        for (size_t ci = 0; ci < spins.size(); ++ci) {
          plot::Series s;
          for (const SweepRow& r : rows)
            if (r.law == laws[li] && r.speed == speeds[si] && r.side == spins[ci].first && r.top == spins[ci].second)
              s.x.push_back(r.angleDeg), s.y.push_back(value(r, q));
          if (s.x.empty()) continue;
          s.label = laws[li] + ", side " + sweepValue(spins[ci].first) + ", top " + sweepValue(spins[ci].second);
          s.colour = plot::paletteColour(ci);
          s.style = li == 0 ? plot::SeriesStyle::Line : plot::SeriesStyle::Dashed;
          s.dash = dashes[li % dashes.size()];
          f.series.push_back(std::move(s));
        }
      g.panels.push_back(std::move(f));
    }
  return g;
}

}  // namespace carom
