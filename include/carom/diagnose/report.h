// The comparison report: report.md (tables and figures, readable by itself), report.json (every
// number) and two SVG figures (paths.svg: measured vs simulated paths on the table with the
// divergence marked; error.svg: error versus time per ball with event lines and the noise floor).
#pragma once
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/measure/track.h"
#include "carom/physics/evolve.h"

namespace carom {

struct ReportInput {
  std::string sceneFile;
  std::string measuredFile;
  const Model* model = nullptr;
  const Shot* shot = nullptr;            // the simulation compared
  const Measurement* measurement = nullptr;
  const Comparison* comparison = nullptr;
  const State* initial = nullptr;        // state right after the strike (what was simulated)
  std::optional<InitialFit> fit;         // when --fit-initial ran
  std::optional<double> rmseBeforeFit;   // RMSE with the scene's own initial state, m
};

// Every number of the comparison as JSON (the keys of docs/measurements.md).
nlohmann::json reportJson(const ReportInput& in);

// Writes DIR/report.md, DIR/report.json, DIR/paths.svg, DIR/error.svg (each to a temporary name,
// then renamed). Creates DIR when missing.
void writeReport(const std::string& dir, const ReportInput& in);

// The figures on their own (SVG text).
std::string pathsSvg(const ReportInput& in);
std::string errorSvg(const ReportInput& in);

}  // namespace carom
