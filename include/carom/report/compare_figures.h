// The figures of a comparison (what `carom compare`, each rung of `carom diagnose` and each shot
// of `carom fit` write), described here and written through the figure sink (figure_sink.h):
//   paths.png            measured samples as open rings (thinned to some ring diameters apart, so
//                        the line shows at any frame rate) and simulated paths as lines (same hue
//                        per ball) on the table, error ticks joining a measured sample to the
//                        simulated position at the same time, faded discs at the start
//                        positions, the divergence marked and an inset zoomed on it with its
//                        frame and scale (draw lists: a render::Picture, drawn only when carom
//                        is built with the renderer, whose font measures its text);
//   error.svg, .png      error against time per ball, log scale, with every event labelled, the
//                        noise floor and the divergence threshold (a plot::Figure).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "carom/plot/figure.h"
#include "carom/render/camera.h"
#include "carom/render/draw_list.h"
#include "carom/render/picture.h"
#include "carom/report/compare_report.h"
#include "carom/report/figure_sink.h"

namespace carom {
namespace render {
class Renderer;
}

// Error (mm, log scale) against measurement time per ball. A ball's samples are joined only
// where they are close in time (a tracker keeps no rows for a ball at rest); samples apart are
// drawn as points, so two samples never look like smooth growth. Every event line is labelled
// (grey: both sides have it; pink: only the data or only the model); the event after which the
// model leaves the data is drawn solid in magenta.
plot::Figure errorFigure(const Comparison& c);

// The table region paths.png's inset shows: the diverging ball from the event blamed until its
// error reaches a few divergence thresholds (or a short time after it first passed one).
struct ZoomRegion {
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // corners in the table frame, m
  int ball = -1;                              // index into Comparison::ids
  double t0 = 0.0, t1 = 0.0;                  // measurement times it covers, s
};

// paths.png as draw lists: the picture (table above, legend beneath, the inset's place beside
// the legend) and the inset drawn through its own camera, then copied in at (insetX, insetY).
struct PathsFigure {
  render::Camera camera;  // the whole picture
  render::DrawList main;
  std::optional<ZoomRegion> zoom;  // no inset without a divergence
  render::Camera insetCamera;      // the inset's own image (insetCamera.width x height px)
  render::DrawList inset;
  int insetX = 0, insetY = 0;  // top-left corner of the inset in the picture, px
  double tickStep = 0.0;       // s between error ticks in the main view
  double sampleSpacing = 0.0;  // m: measured rings in the main view are at least this far apart
                               // along a track (besides the samples that carry a tick)
  double tickCap = 0.0;        // m: error ticks longer than this are cut here, with an arrow head
};
// Needs the renderer's font (a build without it has no paths figure: pathsPicture says none).
PathsFigure pathsFigure(const ReportInput& in);

// The paths figure as one picture (the inset as its inset); none in a build without the renderer.
std::optional<render::Picture> pathsPicture(const ReportInput& in);

// The samples of `tr` paths.png draws: the first, then each at least `spacing` (m) from the last
// one kept, and the last when it is half a spacing away (indices into tr.samples).
std::vector<size_t> thinnedSamples(const Track& tr, double spacing);
render::Image drawPathsFigure(render::Renderer& r, const PathsFigure& f);

// Hands DIR/paths.png (with the renderer), DIR/error.svg and DIR/error.png (with the renderer)
// to the sink; returns the figures report.md shows, with their captions.
std::vector<Figure> writeCompareFigures(FigureSink& sink, const std::string& dir, const ReportInput& in);

// writeCompareFigures through `sink`, as the FigureWriter the diagnosis reports hand on to each
// comparison they write (the sink must outlive it).
FigureWriter comparisonFigures(FigureSink& sink);

}  // namespace carom
