// The diagnosis report: DIR/report.json (verdict, ranking, ladder, localization and every
// number), DIR/report.md (readable by itself), DIR/ladder.svg and DIR/ladder.png (RMSE per rung
// against the noise floor, log scale; the PNG when a PNG writer is given) and the comparison
// reports of the first and last rung in DIR/baseline/ and DIR/final/ (their path overlays among
// their figures). Callers hand a figure sink (report/figure_sink.h).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "carom/diagnose/diagnose.h"
#include "carom/report/compare_report.h"
#include "carom/report/figure_sink.h"
#include "carom/plot/figure.h"

namespace carom {

nlohmann::json diagnosisJson(const Diagnosis& d);

// The verdict explained in one sentence, with the last rung's numbers (report.md, report.json
// and the command's output): the values of the set named, the fall of the error, the evidence.
std::string diagnosisSentence(const Diagnosis& d);

// The keys a rung has in every report.json, one shot's and a dataset's: laws, added, dropped,
// rmse_m, bic, evidence (each report adds its own: parameters, scores).
nlohmann::json rungJson(const Rung& r);

// The ladder figure: RMSE (mm, log scale) of each rung, the noise floor as a labelled line.
plot::Figure ladderFigure(const Diagnosis& d);

// report.json, report.md, ladder.svg (and .png) and the comparison reports of the first and the
// last rung (baseline/, final/), every figure handed to `sink`.
void writeDiagnosisReport(const std::string& dir, const Diagnosis& d, const FitCase& shot, const std::string& sceneFile,
                          const std::string& measuredFile, FigureSink& sink);

}  // namespace carom
