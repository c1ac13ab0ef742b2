// What `carom diagnose --dataset DIR --report OUT` writes (docs/diagnosis.md, "A dataset"):
//  - OUT/fit.json: the final rung's physics and every shot's strike (fit --physics reads it);
//  - OUT/report.json: per rung the laws, parameters with standard errors, in-sample and
//    held-out median and quartiles of the cue-ball RMSE and of all balls, shots improved, BIC,
//    the candidates tried; a per-shot table; the verdict;
//  - OUT/report.md: the same for a reader;
//  - OUT/ladder_cdf.svg and .png: the share of shots against cue-ball RMSE, one line per rung;
//  - OUT/worst/NNN/: the comparison reports of the five worst shots under the final physics.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "carom/diagnose/dataset_diagnosis.h"
#include "carom/report/diagnose_report.h"
#include "carom/report/compare_report.h"
#include "carom/plot/figure.h"

namespace carom {

nlohmann::json datasetDiagnosisJson(const DatasetDiagnosis& d);

// The verdict explained in one sentence, with the dataset's numbers (report.md, report.json and
// the command's output).
std::string datasetSentence(const DatasetDiagnosis& d);

// Cumulative share of shots against cue-ball RMSE (cm), one line per rung (in sample), the last
// rung held out dashed.
plot::Figure ladderCdfFigure(const DatasetDiagnosis& d);

struct DatasetReportFiles {
  std::vector<std::string> scenePaths, measuredPaths;  // per case
  std::vector<std::string> skipped;                    // shots left out (--skip-bad), with why
  int worst = 5;                                       // comparison reports of the worst shots
};

// `cases` carry the final physics (diagnoseDataset sets it); every figure (the ladder chart, the
// worst shots' comparison figures) is handed to `sink`.
void writeDatasetDiagnosisReport(const std::string& dir, const DatasetDiagnosis& d, const std::vector<FitCase>& cases,
                                 const DatasetReportFiles& files, FigureSink& sink);

}  // namespace carom
