// What `carom fit` writes beside fit.json: a report of the fit (DIR/report.md), every shot's
// comparison report under the fitted physics (DIR/shots/NAME/, its figures through the figure
// sink), and, on request, every shot's scene with its fitted strike and the fitted physics.
#pragma once
#include <string>
#include <vector>

#include "carom/diagnose/fit.h"
#include "carom/report/compare_report.h"
#include "carom/report/figure_sink.h"

namespace carom {

struct FitOutputs {
  std::string reportDir;                // "" = no report
  std::string scenesDir;                // "" = no scenes
  std::string scenesDirShown;           // the scenes' folder as the report names it (the final
                                        // place when scenesDir is a scratch folder; "" = scenesDir)
  std::vector<std::string> scenePaths;  // scene file of each case, in case order
  std::vector<std::string> measuredPaths;
  std::string physicsFile;  // --physics of the fit, "" if none (named in the report)
};

// The cases carry the fitted physics (fitPhysics sets it). Returns the scene files written.
std::vector<std::string> writeFitOutputs(const FitOutputs& out, const FitResult& r, const std::vector<FitCase>& cases,
                                         FigureSink& sink);

}  // namespace carom
