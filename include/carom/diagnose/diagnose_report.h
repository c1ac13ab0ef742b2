// The diagnosis report: DIR/report.json (verdict, ranking, ladder, localization and every
// number), DIR/report.md (readable by itself), DIR/ladder.svg (RMSE per rung against the noise
// floor) and the comparison reports of the first and last rung in DIR/baseline/ and DIR/final/
// (their path overlays among their figures).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "carom/diagnose/diagnose.h"
#include "carom/diagnose/report.h"

namespace carom {

nlohmann::json diagnosisJson(const Diagnosis& d);

// `figures` draws the comparison figures of the two rungs (the renderer's; may be empty).
void writeDiagnosisReport(const std::string& dir, const Diagnosis& d, const FitCase& shot,
                          const std::string& sceneFile, const std::string& measuredFile,
                          const FigureWriter& figures = nullptr);

}  // namespace carom
