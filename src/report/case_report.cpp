// One shot of a fit, compared under the fitted physics and its fitted strike (compare_report.h).
#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit.h"
#include "carom/report/compare_figures.h"
#include "carom/report/compare_report.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/evolve.h"

namespace carom {

// one shot's comparison under the fitted physics and its fitted strike, as `carom compare`
// writes it (report.md, report.json, figures)
void writeFitCaseReport(const std::string& dir, const FitCase& c, const CaseFit& cf, const std::string& scenePath,
                        const std::string& measuredPath, const FigureWriter& figures) {
  const Simulation shot = simulateStruck(c.model, cf.initial.state, cf.initial.ball);
  CompareOptions co;
  co.timeOffset = cf.initial.timeOffset;
  co.cueBall = cf.initial.ball;
  const Comparison cmp = compareShot(c.model, shot, c.measured, co);
  ReportInput in;
  in.sceneFile = scenePath;
  in.measuredFile = measuredPath;
  in.model = &c.model;
  in.shot = &shot;
  in.measurement = &c.measured;
  in.comparison = &cmp;
  in.initial = &cf.initial.state;
  in.fit = cf.initial;
  in.usedFit = true;
  writeReport(dir, in, figures);
}

void writeFitCaseReport(const std::string& dir, const FitCase& c, const CaseFit& cf, const std::string& scenePath,
                        const std::string& measuredPath, FigureSink& sink) {
  writeFitCaseReport(dir, c, cf, scenePath, measuredPath, comparisonFigures(sink));
}

}  // namespace carom
