// The comparison report: report.md (tables and figures, readable by itself), report.json (every
// number) and two figures: paths (measured vs simulated paths on the table, the divergence
// marked) and error (error versus time per ball with event lines and the noise floor), described
// in report/compare_figures.h and written through a figure sink (report/figure_sink.h). Without
// figures the report says it has none and why.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/measure/track.h"
#include "carom/physics/evolve.h"

namespace carom {

class FigureSink;

struct ReportInput {
  std::string sceneFile;
  std::string measuredFile;
  const Model* model = nullptr;
  const Simulation* shot = nullptr;  // the simulation compared
  const Measurement* measurement = nullptr;
  const Comparison* comparison = nullptr;
  const State* initial = nullptr;       // state right after the strike (what was simulated)
  std::optional<InitialFit> fit;        // when --fit-initial ran
  std::optional<double> rmseBeforeFit;  // RMSE with the scene's own initial state, m
  bool usedFit = false;                 // the fitted state is the one compared
};

// A figure written next to report.md.
struct Figure {
  std::string file;     // name inside the report folder ("paths.png")
  std::string caption;  // one line
};
// Draws the figures into `dir`; may throw (the report then says why it has none). The one
// writer is comparisonFigures(sink) (report/compare_figures.h), which the diagnosis reports hand
// on to each comparison they write.
using FigureWriter = std::function<std::vector<Figure>(const std::string& dir, const ReportInput& in)>;

// Every number of the comparison as JSON (the keys of docs/measurements.md).
nlohmann::json reportJson(const ReportInput& in);

// Writes DIR/report.md and DIR/report.json (each to a temporary name, then renamed) and the
// figures of `figures`; `noFigures` says why there are none when figures is empty. Creates DIR.
void writeReport(const std::string& dir, const ReportInput& in, const FigureWriter& figures = nullptr,
                 const std::string& noFigures = "carom was built without the renderer");
// The same with the comparison figures handed to `sink`.
void writeReport(const std::string& dir, const ReportInput& in, FigureSink& sink);

struct FitCase;
struct CaseFit;
// One shot of a fit compared under the fitted physics (the case's model) and its fitted strike,
// as `carom compare` writes it: DIR/report.md, report.json and the figures of `figures`.
void writeFitCaseReport(const std::string& dir, const FitCase& c, const CaseFit& cf, const std::string& scenePath,
                        const std::string& measuredPath, const FigureWriter& figures = nullptr);
void writeFitCaseReport(const std::string& dir, const FitCase& c, const CaseFit& cf, const std::string& scenePath,
                        const std::string& measuredPath, FigureSink& sink);

}  // namespace carom
