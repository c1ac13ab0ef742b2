// Figures of `carom compare` drawn with the renderer (only when carom is built with it).
#pragma once
#include <string>
#include <vector>

#include "carom/diagnose/report.h"

namespace carom::cli {

#ifdef CAROM_HAVE_RENDER
// Writes DIR/paths.png and DIR/error.png; returns them with captions.
std::vector<Figure> drawCompareFigures(const std::string& dir, const ReportInput& in);
#endif

}  // namespace carom::cli
