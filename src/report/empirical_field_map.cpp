// field.png of `carom empirical` as a draw list (empirical_field_map.h); compiled with the
// renderer only, whose font measures its text.
#include "carom/report/empirical_field_map.h"

#ifdef CAROM_HAVE_RENDER
#include <algorithm>
#include <cmath>

#include "carom/core/format.h"
#include "carom/report/empirical_figures.h"
#include "carom/render/scale_bar.h"
#include "carom/render/shot_drawing.h"
#endif

namespace carom {
#ifdef CAROM_HAVE_RENDER
using namespace render;
namespace {
const Rgba kInk = Rgba::hex(0x1a1a1a);
const Rgba kArrow = Rgba::hex(0xffffff);
const Rgba kHalo = Rgba::hex(0x0b1a2a, 0.6f);
const Rgba kUniform = Rgba::hex(0xe69f00);
const Rgba kHotspot = Rgba::hex(0xf0e442);

// figure text in the ink colour, centred on its line
Label inkLabel(const std::string& text, const Vec2& p, float size, bool bold = false) {
  return pixelLabel(text, p, size, kInk, Align::Start, Align::Centre, bold);
}

// an arrow from a to b as two polylines (shaft, head), in `space`; head: length of the barbs
void addArrow(std::vector<Polyline>& out, const Vec2& a, const Vec2& b, double head, const LineStyle& st, Space space) {
  const Vec2 d = b - a;
  const double len = d.norm();
  Polyline shaft;
  shaft.points = {a, b};
  shaft.stroke = st;
  shaft.space = space;
  out.push_back(shaft);
  if (!(len > 0)) return;
  const Vec2 u = d / len, nrm(-u.y(), u.x());
  const double c = std::cos(0.5), s = std::sin(0.5);  // barbs at about 29 degrees
  Polyline barbs = shaft;
  barbs.points = {b - head * (c * u + s * nrm), b, b - head * (c * u - s * nrm)};
  out.push_back(barbs);
}

double quantileOf(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}
}  // namespace

FieldMapFigure fieldMapFigure(const MotionField& field, const Model& model, const FieldMapTuning& tu) {
  FieldMapFigure f;
  const Table& table = model.table;
  TableStyle style;
  const double border = style.border() + 0.02;
  const int w = tu.width;
  const int th = int(std::ceil(w * (table.width + 2 * border) / (table.length + 2 * border)));
  const int titleH = 44, rowH = 30;
  const int rows = 3 + std::max<int>(1, int(field.hotspots.size()));
  f.camera = topDownCamera(table, border, w, titleH + th + rows * rowH + 24, 0, titleH, w, th);
  f.list = tableDrawList(model, style);
  f.list.clear = Rgba::hex(0xffffff);
  const double ppm = pixelsPerMetre(f.camera, Vec2(0.5 * table.length, 0.5 * table.width));

  // the scale: the well-sampled bins' quantile of |a| drawn quantileBins bins long
  const double binW = field.binW > 0 ? field.binW : table.length / 32.0;
  std::vector<double> mags, all;
  for (const FieldBin& b : field.bins) {
    if (b.samples <= 0) continue;
    all.push_back(b.a.norm());
    if (b.samples >= tu.minSamples) mags.push_back(b.a.norm());
  }
  double q = quantileOf(mags.empty() ? all : mags, tu.quantile);
  if (!(q > 0)) q = std::max(field.uniform.norm(), 1e-3);
  f.metresPerAccel = tu.quantileBins * binW / q;
  f.scaleValue = niceScaleLength(q);
  const double longest = tu.longestBins * binW;

  // one arrow per bin with a window, centred on the bin
  for (const FieldBin& b : field.bins) {
    if (b.samples <= 0) continue;
    double len = b.a.norm() * f.metresPerAccel;
    if (len > longest) len = longest, ++f.capped;
    const bool faded = b.samples < tu.minSamples;
    f.faded += faded;
    ++f.arrows;
    const Vec2 c(b.x, b.y);
    const Vec2 u = b.a.norm() > 0 ? Vec2(b.a.normalized()) : Vec2(1.0, 0.0);
    const float alpha = faded ? tu.fadedAlpha : 1.0f;
    const LineStyle st{kArrow.withAlpha(alpha), 2.0f, 0.0f, 0.0f, kHalo.withAlpha(kHalo.a * alpha), 1.0f};
    addArrow(f.list.lines, c - 0.5 * len * u, c + 0.5 * len * u, std::min(0.4 * len, 0.3 * binW), st, Space::Table);
  }

  // the uniform part at the table's centre, on the same scale
  const Vec2 mid(0.5 * table.length, 0.5 * table.width);
  {
    const double len = std::min(field.uniform.norm() * f.metresPerAccel, 4.0 * longest);
    const Vec2 u = field.uniform.norm() > 0 ? Vec2(field.uniform.normalized()) : Vec2(1.0, 0.0);
    const LineStyle st{kUniform, 4.5f, 0.0f, 0.0f, kHalo, 1.5f};
    // shorter than a few pixels it would be a blot: the dot alone marks it (the legend says so)
    f.uniformArrow = len * ppm >= tu.shortestArrowPx;
    if (f.uniformArrow) addArrow(f.list.lines, mid, mid + len * u, 0.35 * len, st, Space::Table);
    f.list.add(makeMarker(MarkerShape::Circle, mid, 9.0f, kUniform, Space::Table, kHalo, 1.5f));
  }

  // the hotspots: a circle of the kernel's width s round each centre, a cross at the centre, the rank
  for (size_t i = 0; i < field.hotspots.size(); ++i) {
    const Hotspot& h = field.hotspots[i];
    const Vec2 c(h.x, h.y);
    Polyline ring;
    for (int k = 0; k <= 72; ++k)
      ring.points.push_back(c + h.scale * Vec2(std::cos(k * M_PI / 36), std::sin(k * M_PI / 36)));
    ring.stroke = {kHotspot, 3.0f, 0.0f, 0.0f, kHalo, 1.0f};
    f.list.add(ring);
    f.list.add(makeMarker(MarkerShape::Cross, c, 14.0f, kHotspot, Space::Table));
    const double r = h.scale * ppm * std::sqrt(0.5);
    Label l;
    l.text = std::to_string(i + 1);
    l.p = c;
    l.offset = Vec2(r + 6.0, -r - 6.0);
    l.size = 22.0f;
    l.bold = true;
    l.colour = kHotspot;
    l.halo = Rgba::hex(0x000000, 0.85f);
    l.vAlign = Align::Centre;
    l.hAlign = Align::Centre;
    f.list.add(l);
    ++f.hotspots;
  }

  // the title above the table, the legend beneath it
  f.list.add(inkLabel("Residual acceleration of rolling balls over the table: " + std::to_string(field.windows) +
                          " rolling windows, " + std::to_string(field.runs) + " rolling runs",
                      Vec2(20, 0.5 * titleH), 20.0f, true));
  const double x0 = 24, xt = 120;
  double y = titleH + th + 0.5 * rowH + 8;
  {
    const double px = f.scaleValue * f.metresPerAccel * ppm;
    const LineStyle st{Rgba::hex(0x2a6cb0), 2.5f, 0.0f, 0.0f, Rgba{0, 0, 0, 0}, 0.0f};
    addArrow(f.list.overlayLines, Vec2(x0, y), Vec2(x0 + px, y), std::min(0.4 * px, 0.3 * binW * ppm), st,
             Space::Pixel);
    std::string t = "= " + fmt("%g", f.scaleValue) +
        " m/s^2: mean residual acceleration (measured minus the model's rolling deceleration) per bin of " +
        fmt("%.1f", field.binW * 100) + " x " + fmt("%.1f", field.binH * 100) + " cm, arrow centred on the bin; " +
        std::to_string(f.arrows) + " bins";
    if (f.capped)
      t += ", " + std::to_string(f.capped) + " longer than " + fmt("%g", tu.longestBins) + " bins cut to it";
    f.list.add(inkLabel(t, Vec2(std::max(xt, x0 + px + 12), y), 16.0f));
    y += rowH;
  }
  {
    const LineStyle st{Rgba::hex(0x2a6cb0, tu.fadedAlpha), 2.5f, 0.0f, 0.0f, Rgba{0, 0, 0, 0}, 0.0f};
    addArrow(f.list.overlayLines, Vec2(x0, y), Vec2(x0 + 40, y), 12.0, st, Space::Pixel);
    f.list.add(inkLabel("faded: fewer than " + std::to_string(tu.minSamples) + " windows in the bin (" +
                            std::to_string(f.faded) + " bins)",
                        Vec2(xt, y), 16.0f));
    y += rowH;
  }
  {
    const LineStyle st{kUniform, 4.5f, 0.0f, 0.0f, Rgba{0, 0, 0, 0}, 0.0f};
    addArrow(f.list.overlayLines, Vec2(x0, y), Vec2(x0 + 40, y), 14.0, st, Space::Pixel);
    f.list.add(inkLabel("uniform part (" + fmt("%.2f", 1e3 * field.uniform.x()) + ", " +
                            fmt("%.2f", 1e3 * field.uniform.y()) + ") +- " + fmt("%.2f", 1e3 * field.uniformSigma.x()) +
                            " mm/s^2, from the table's centre on the same scale" +
                            (f.uniformArrow ? "" : " (too short to see: the dot)") + ": a bed slope of slope_x " +
                            fmt("%.2e", field.slopeX) + ", slope_y " + fmt("%.2e", field.slopeY) + " +- " +
                            fmt("%.1e", field.slopeSigma) + " rad",
                        Vec2(xt, y), 16.0f));
    y += rowH;
  }
  if (field.hotspots.empty()) {
    f.list.overlayMarkers.push_back(
        makeMarker(MarkerShape::Ring, Vec2(x0 + 20, y), 22.0f, Rgba::hex(0xb8a800), Space::Pixel));
    f.list.add(inkLabel("hotspots (circles, by rank): none stands out of the noise", Vec2(xt, y), 16.0f));
  }
  for (size_t i = 0; i < field.hotspots.size(); ++i) {
    const Hotspot& h = field.hotspots[i];
    f.list.overlayMarkers.push_back(
        makeMarker(MarkerShape::Ring, Vec2(x0 + 20, y), 22.0f, Rgba::hex(0xb8a800), Space::Pixel));
    f.list.overlayMarkers.push_back(
        makeMarker(MarkerShape::Cross, Vec2(x0 + 20, y), 9.0f, Rgba::hex(0xb8a800), Space::Pixel));
    f.list.add(inkLabel("hotspot " + std::to_string(i + 1) + ": " + (h.dip ? "dip" : "bump") + " at x " +
                            fmt("%.2f", h.x) + ", y " + fmt("%.2f", h.y) + " m, peak " + fmt("%.3f", h.magnitude) +
                            " m/s^2, width " + fmt("%.2f", h.scale) +
                            " m (the circle's radius: its force peaks there), " + (h.dip ? "depth " : "height ") +
                            fmt("%.2f", h.depth * 1e3) + " mm, z " + fmt("%.1f", h.z),
                        Vec2(xt, y), 16.0f));
    y += rowH;
  }
  return f;
}

std::optional<Picture> fieldMapPicture(const MotionField& field, const Model& model) {
  FieldMapFigure f = fieldMapFigure(field, model);
  return Picture{f.camera, std::move(f.list), {}};
}
#else
std::optional<render::Picture> fieldMapPicture(const MotionField&, const Model&) { return std::nullopt; }
#endif

}  // namespace carom
