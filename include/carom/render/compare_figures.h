// The figures of a comparison (what `carom compare` and each rung of `carom diagnose` write):
//   paths.png            measured (solid, dots at the samples) and simulated (dashed) paths on
//                        the table, the divergence point marked (the renderer's draw list);
//   error.png, .svg      error against time per ball, log scale, with every event labelled, the
//                        noise floor and the divergence threshold (a plot::Figure).
#pragma once
#include <string>
#include <vector>

#include "carom/diagnose/report.h"
#include "carom/plot/figure.h"

namespace carom::render {

// Error (mm, log scale) against measurement time per ball. A ball's samples are joined only
// where they are close in time (a tracker keeps no rows for a ball at rest); samples apart are
// drawn as points, so two samples never look like smooth growth. Every event line is labelled
// (grey: both sides have it; pink: only the data or only the model); the event after which the
// model leaves the data is drawn solid in magenta.
plot::Figure errorFigure(const Comparison& c);

// Writes DIR/paths.png, DIR/error.png and DIR/error.svg; returns the PNGs with captions
// (a FigureWriter for writeReport).
std::vector<carom::Figure> drawCompareFigures(const std::string& dir, const ReportInput& in);

}  // namespace carom::render
