// field.png of `carom empirical` (docs/empirical.md) as a draw list, no GL: the table seen from
// above with one arrow per bin of the motion field (motion_field.csv) on the cloth, its length
// proportional to the bin's mean residual acceleration of rolling balls (measured minus the
// model's rolling deceleration), a scale arrow with its value beneath the table, the uniform
// part (the bed slope estimate) as one arrow at the table's centre on the same scale, and a ring
// at each hotspot's centre labelled with its rank (1 = strongest evidence). Its text is measured
// with the renderer's font: a build without the renderer has no table map (fieldMapPicture says
// none).
#pragma once
#include <optional>

#include "carom/diagnose/empirical.h"
#include "carom/render/camera.h"
#include "carom/render/draw_list.h"
#include "carom/render/picture.h"

namespace carom {

// Tuning constants of the field map, each with why it has its value.
struct FieldMapTuning {
  int width = 1500;  // image width, px: a bin (L/32) is then about 40 px, room for an arrow
  // a bin with fewer rolling windows than this is drawn faded (its mean is one or two windows'
  // noise, of the order of 0.05 m/s^2 for a 0.4 s window)
  int minSamples = 3;
  float fadedAlpha = 0.35f;
  // arrow scale: the `quantile` of the bins' |a| (the well-sampled ones) is drawn `quantileBins`
  // bins long, so most arrows stay within their bin and neighbours do not cross; an arrow longer
  // than `longestBins` bins is cut to that length (and counted), so one wild bin cannot cover the map
  double quantile = 0.9;
  double quantileBins = 0.9;
  double longestBins = 1.8;
  // the uniform part's arrow is drawn only when at least this long, px (its head would be a blot)
  double shortestArrowPx = 8.0;
};

struct FieldMapFigure {
  render::Camera camera;  // top-down, the table above the legend
  render::DrawList list;
  double metresPerAccel = 0.0;  // arrow length on the table per m/s^2 of residual acceleration, m / (m/s^2)
  double scaleValue = 0.0;      // the scale arrow's value, m/s^2
  int arrows = 0;               // bins drawn (one arrow each: every bin with a window)
  int faded = 0;                // of which faded (fewer than FieldMapTuning::minSamples windows)
  int capped = 0;               // of which cut to FieldMapTuning::longestBins
  int hotspots = 0;             // hotspot circles drawn
  bool uniformArrow = false;    // the uniform part drawn as an arrow (else too short: a dot alone)
};

FieldMapFigure fieldMapFigure(const MotionField& field, const Model& model, const FieldMapTuning& tu = {});

// The map as a picture for the figure sink; none in a build without the renderer.
std::optional<render::Picture> fieldMapPicture(const MotionField& field, const Model& model);

}  // namespace carom
