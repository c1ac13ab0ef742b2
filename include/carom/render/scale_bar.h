// A length scale for top-down pictures: a bar of a round length (1, 2 or 5 times a power of ten
// metres) with end ticks and its length written above, so a reader can measure on the figure.
#pragma once
#include <string>

#include "carom/render/camera.h"
#include "carom/render/draw_list.h"

namespace carom::render {

// The longest length 1, 2 or 5 x 10^k m that is at most `maxLength` m (> 0).
double niceScaleLength(double maxLength);

// "1 m", "0.5 m", "2 cm", "5 mm": a scale length in the unit a reader expects.
std::string scaleLabel(double length);

// Pixels per metre on the table plane at height z (m) along x, at table point `at` (m).
double pixelsPerMetre(const Camera& cam, const Vec2& at, double z = 0.0);

struct ScaleBar {
  double length = 0.0;                             // m
  double px = 0.0;                                 // length of the bar, px
  Vec2 left = Vec2::Zero(), right = Vec2::Zero();  // ends of the bar, px
  std::string label;                               // "0.5 m"
};

// Adds a scale bar in pixel space (overlay lines and a label) whose left end sits at `leftPx`
// (px, the bar's baseline; the label goes above it): the longest round length whose bar is at
// most `maxPx` px long at the camera's scale at table point `at`. `ink` is the bar and text
// colour, `halo` an outline beneath both (a = 0: none). Returns what it drew.
ScaleBar addScaleBar(DrawList& dl, const Camera& cam, const Vec2& at, const Vec2& leftPx, double maxPx, const Rgba& ink,
                     const Rgba& halo, float textSize);

}  // namespace carom::render
