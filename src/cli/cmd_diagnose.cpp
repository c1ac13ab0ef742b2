// carom diagnose SCENE.json MEASURED --report DIR [--only a,b]
#include <cstdio>

#include "carom/diagnose/dataset.h"
#include "carom/diagnose/diagnose_report.h"
#include "carom/diagnose/tuning.h"
#include "cli/commands.h"
#ifdef CAROM_HAVE_RENDER
#include "carom/render/compare_figures.h"
#include "carom/render/figure_png.h"
#endif
#include "cli/lists.h"

namespace carom::cli {
namespace {
struct DiagnoseCliOptions {
  std::string scene, measured, report, only;
  bool quiet = false;
  int rungs = 3;
};

int runDiagnose(const DiagnoseCliOptions& o) {
  const FitCase shot = loadFitCase(o.scene, o.measured);
  DiagnoseOptions opt;
  opt.progress = !o.quiet;
  opt.maxRungs = o.rungs;
  opt.only = splitList(o.only);
  const Diagnosis d = diagnose(shot, opt);
#ifdef CAROM_HAVE_RENDER
  writeDiagnosisReport(o.report, d, shot, o.scene, o.measured, render::drawCompareFigures,
                       [](const plot::Figure& f, const std::string& path) { render::writeFigurePng(f, path); });
#else
  writeDiagnosisReport(o.report, d, shot, o.scene, o.measured);
#endif
  std::printf("noise floor %.2f mm, baseline RMSE %.2f mm (initial state fitted)\n", d.noiseFloor * 1e3,
              d.baselineRmse * 1e3);
  if (d.firstDivergence) std::printf("%s\n", d.firstDivergence->sentence.c_str());
  std::printf("ranking (dBIC < 0 is better; decisive below -%.0f):\n", kDiagnoseTuning.decisiveEvidence);
  for (size_t k = 0; k < d.ranking.size() && k < 6; ++k)
    std::printf("  %zu. %-26s RMSE %7.2f -> %7.2f mm  dBIC %+9.1f%s\n", k + 1, d.ranking[k].name.c_str(),
                d.ranking[k].rmseBefore * 1e3, d.ranking[k].rmseAfter * 1e3, d.ranking[k].deltaBic,
                d.ranking[k].decisive ? "  decisive" : "");
  for (const CandidateResult& r : d.failed)
    std::printf("  failed fit: %s (ended at %.2f mm, worse than the baseline)\n", r.name.c_str(), r.rmseAfter * 1e3);
  for (const auto& [a, b] : d.confounded) std::printf("confounded: %s and %s fit the data about equally\n", a.c_str(), b.c_str());
  std::printf("ladder:");
  for (const Rung& r : d.ladder) {
    std::string dropped;
    for (const std::string& n : r.dropped) dropped += " -" + n;
    std::printf(" %s%s %.2f mm;", r.laws.empty() ? "baseline" : ("+" + r.added).c_str(), dropped.c_str(), r.rmse * 1e3);
  }
  std::printf("\n%s\nreport: %s/report.md (%.1f s)\n", d.sentence.c_str(), o.report.c_str(), d.seconds);
  std::printf("%s\n", d.verdict.c_str());  // the verdict is always the last line
  return 0;
}
}  // namespace

std::function<int()> setupDiagnose(CLI::App& sub) {
  auto o = std::make_shared<DiagnoseCliOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON)")->required();
  sub.add_option("measured", o->measured, "measurement file (any format compare reads)")->required();
  sub.add_option("--report", o->report, "folder for report.md, report.json, ladder.svg, baseline/ and final/")
      ->required();
  sub.add_option("--only", o->only, "candidates to try, comma separated (default: every law not on and the "
                                    "parameters mu_cloth, M_R, M_z, e_ball, eps)");
  sub.add_option("--rungs", o->rungs, "most candidates the ladder adds (default 3)")->check(CLI::PositiveNumber);
  sub.add_flag("-q,--quiet", o->quiet, "no progress on stderr");
  sub.footer("Fits the initial state, then every candidate with it, ranks them by BIC and climbs the ladder "
             "baseline -> + best -> ... until nothing helps. The last line of output is the verdict: "
             "\"most likely missing: NAME[+NAME]\", \"no missing effect\" (the data are explained) or \"no candidate "
             "explains the error (RMSE X mm, N noise floors)\" (docs/diagnosis.md).");
  return [o] { return runDiagnose(*o); };
}

}  // namespace carom::cli
