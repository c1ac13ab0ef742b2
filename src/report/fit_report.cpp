// The report of `carom fit` (fit_report.h).
#include "carom/report/fit_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/core/format.h"
#include "carom/diagnose/compare.h"
#include "carom/io/scene_writer.h"
#include "carom/report/compare_report.h"

namespace carom {
namespace {
namespace fs = std::filesystem;

std::string fitReportMd(const FitOutputs& out, const FitResult& r, const std::vector<FitCase>& cases,
                        const std::vector<std::string>& scenes) {
  std::ostringstream md;
  md << "# Fit\n\n";
  md << r.cases.size() << " shot(s), " << r.params.size() << " free physics parameter(s), " << r.residuals / 2
     << " samples: RMSE **" << fmt("%.2f", r.rmse * 1e3) << " mm** (" << r.evals << " simulations).";
  if (!out.physicsFile.empty()) md << " Physics held from `" << out.physicsFile << "`.";
  md << "\n\n";
  if (!r.params.empty()) {
    md << "| parameter | value | std. error | unit | bounds |\n|---|---|---|---|---|\n";
    for (size_t k = 0; k < r.params.size(); ++k)
      md << "| `" << r.params[k].name << "` | " << fmt("%.6g", r.value[Eigen::Index(k)]) << " | "
         << fmt("%.3g", r.stdErr[Eigen::Index(k)])
         << (k >= r.status.size() || r.status[k] == ParamStatus::Free ? ""
                 : r.status[k] == ParamStatus::OnGrid ? " (on a profile grid point: the refinement did not move it)"
                                                      : std::string(" (") + paramStatusName(r.status[k]) + ")")
         << " | " << (r.params[k].unit.empty() ? "-" : r.params[k].unit) << " | " << fmt("%g", r.params[k].lo) << " .. "
         << fmt("%g", r.params[k].hi) << " |\n";
    md << "\n";
    for (Eigen::Index a = 0; a < r.corr.rows(); ++a)
      for (Eigen::Index b = a + 1; b < r.corr.cols(); ++b)
        if (std::abs(r.corr(a, b)) > 0.8)
          md << "Strongly correlated: `" << r.params[size_t(a)].name << "` and `" << r.params[size_t(b)].name << "` ("
             << fmt("%.2f", r.corr(a, b)) << ").\n\n";
  }
  md << "Each shot's comparison under the fitted physics and its fitted strike:\n\n";
  md << "| shot | RMSE (mm) | samples | struck ball | speed (m/s) | aim (deg) | side (R) | height (R) | strike at (s) "
        "| "
        "report |"
     << (scenes.empty() ? "" : " scene |") << "\n|---|---|---|---|---|---|---|---|---|---|"
     << (scenes.empty() ? "" : "---|") << "\n";
  for (size_t i = 0; i < r.cases.size(); ++i) {
    const CaseFit& cf = r.cases[i];
    const InitialFit& f = cf.initial;
    const std::string ball = f.ball >= 0 ? cases[i].before.ids[size_t(f.ball)] : "-";
    md << "| " << cf.name << " | " << fmt("%.1f", cf.rmse * 1e3) << " | " << cf.samples << " | " << ball << " | "
       << (f.strike.speed ? fmt("%.3f", *f.strike.speed) : "-") << " | " << fmt("%.2f", f.strike.aimDeg) << " | "
       << fmt("%.3f", f.strike.side) << " | " << fmt("%.3f", f.strike.height) << " | " << fmt("%.3f", f.timeOffset)
       << " | [report](shots/" << cf.name << "/report.md) |";
    if (!scenes.empty()) md << " `" << scenes[i] << "` |";
    md << "\n";
  }
  md << "\nfit.json holds every number; `carom compare SCENE MEASURED --physics fit.json` holds this physics.\n";
  return md.str();
}
}  // namespace

std::vector<std::string> writeFitOutputs(const FitOutputs& out, const FitResult& r, const std::vector<FitCase>& cases,
                                         FigureSink& sink) {
  std::vector<std::string> scenes;
  if (!out.scenesDir.empty()) {
    fs::create_directories(out.scenesDir);
    for (size_t i = 0; i < r.cases.size(); ++i) {
      const std::string path = (fs::path(out.scenesDir) / (r.cases[i].name + ".json")).string();
      if (r.cases[i].initial.ball < 0) continue;
      // a held given state stays as the scene gives it; a strike is written as the shot
      if (r.cases[i].initial.stateGiven) writeSceneWithPhysics(out.scenePaths[i], path, cases[i].model);
      else writeSceneWithStrike(out.scenePaths[i], path, cases[i].model, cases[i].before.ids, r.cases[i].initial.strike);
      scenes.push_back(out.scenesDirShown.empty()
                           ? path
                           : (fs::path(out.scenesDirShown) / (r.cases[i].name + ".json")).string());
    }
  }
  if (!out.reportDir.empty()) {
    for (size_t i = 0; i < r.cases.size(); ++i)
      if (r.cases[i].initial.ok)
        writeFitCaseReport((fs::path(out.reportDir) / "shots" / r.cases[i].name).string(), cases[i], r.cases[i],
                           out.scenePaths[i], out.measuredPaths[i], sink);
    const std::string md =
        fitReportMd(out, r, cases, scenes.size() == r.cases.size() ? scenes : std::vector<std::string>{});
    writeFileAtomic((fs::path(out.reportDir) / "report.md").string(), [&](std::ostream& s) { s << md; });
  }
  return scenes;
}

}  // namespace carom
