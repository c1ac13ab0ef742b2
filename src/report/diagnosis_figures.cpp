// The two diagnosis reports through the figure sink: each rung's or worst shot's comparison
// figures (comparisonFigures) and the ladder charts' PNG (pngCharts) beside the SVG they write.
#include "carom/report/compare_figures.h"
#include "carom/report/dataset_diagnosis_report.h"
#include "carom/report/diagnose_report.h"
#include "carom/report/figure_sink.h"

namespace carom {

PlotPngWriter pngCharts(FigureSink& sink) {
  if (!FigureSink::drawsPng()) return nullptr;
  return [&sink](const plot::Figure& fig, const std::string& path) { sink.chart(fig, path, ChartFiles::Png); };
}

void writeDiagnosisReport(const std::string& dir, const Diagnosis& d, const FitCase& shot, const std::string& sceneFile,
                          const std::string& measuredFile, FigureSink& sink) {
  writeDiagnosisReport(dir, d, shot, sceneFile, measuredFile, comparisonFigures(sink), pngCharts(sink));
}

void writeDatasetDiagnosisReport(const std::string& dir, const DatasetDiagnosis& d, const std::vector<FitCase>& cases,
                                 const DatasetReportFiles& files, FigureSink& sink) {
  writeDatasetDiagnosisReport(dir, d, cases, files, comparisonFigures(sink), pngCharts(sink));
}

}  // namespace carom
