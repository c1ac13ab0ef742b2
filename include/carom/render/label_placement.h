// Labels kept off what they describe: a movable label (Label::movable) is tried at its own place
// and then at rings of places around its anchor, and put at the first whose box touches no line,
// marker, ball or label already placed (else at the one touching the fewest). The test is on
// pixel boxes against the drawn polylines (their stroke and halo widths), marker discs and ball
// discs, so a label never sits on a path it does not describe.
#pragma once
#include <vector>

#include "carom/render/camera.h"
#include "carom/render/draw_list.h"

namespace carom::render {

// An axis-aligned box in pixels (u right, v down), x0 <= x1, y0 <= y1.
struct PixelBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool overlaps(const PixelBox& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// The box the renderer fills with the label's glyphs and halo, px.
PixelBox labelBox(const Label& l, const Camera& cam);

// Whether the polyline (px) stroked `halfWidth` px either side comes into the box.
bool boxTouchesLine(const PixelBox& box, const std::vector<Vec2>& px, double halfWidth);

// Number of lines, markers, balls and labels of `dl` (the label at index `skip` left out) the
// box touches, and whether it leaves the image.
int obstaclesTouched(const DrawList& dl, const Camera& cam, const PixelBox& box, int skip = -1);

struct LabelPlacementTuning {
  // rings around the anchor, in label em sizes: the first close enough to read as belonging to
  // its marker, the last far enough to clear a crowded corner of paths
  std::vector<double> radii{0.9, 1.6, 2.5, 3.6};
  // directions tried on each ring (every 30 degrees: enough to find the gap between two paths
  // meeting at a cushion, few enough to stay fast with thousands of path points)
  int directions = 12;
};

// Moves every movable label of `dl` (in order) to a place clear of everything drawn; returns
// the number that could not be cleared (they keep the place touching the fewest things).
int placeLabels(DrawList& dl, const Camera& cam, const LabelPlacementTuning& tune = {});

}  // namespace carom::render
