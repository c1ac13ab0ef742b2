// carom fit SCENE.json MEASURED [--params a,b] [--initial] [--out DIR]
// carom fit --dataset DIR [--params a,b] [--physics fit.json] [--out DIR]
//   --out DIR also writes DIR/report.md and DIR/shots/NAME/ (the comparison under the fitted
//   physics); --write-scenes DIR writes DIR/NAME.json (the scene with its fitted strike)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "carom/core/parallel.h"
#include "carom/diagnose/align.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/noise.h"
#include "carom/diagnose/fit_scores.h"
#include "carom/io/scene_json.h"
#include "carom/measure/plausibility.h"
#include "cli/commands.h"
#include "carom/report/fit_report.h"
#include "cli/lists.h"
#include "cli/param_names.h"

namespace carom::cli {
namespace {

struct FitCliOptions {
  std::string scene, measured, dataset, physics, out, params, writeScenes;
  bool initial = false, elevation = false, holdInitial = false;
  int limit = 0;
  std::string shots;
  int starts = 3;
  int jobs = 0;  // 0: every core
  bool quiet = false;
  double scoreWindow = 0.0;  // prediction score: the fitted opening (0: through the cue ball's 3rd event)
  bool noPredict = false;
};

int runFit(const FitCliOptions& o) {
  // the output folders appear whole, or not at all
  std::optional<StagedFolder> outDir, scenesDir;
  if (!o.out.empty()) outDir.emplace(o.out);
  if (!o.writeScenes.empty()) scenesDir.emplace(o.writeScenes);
  std::vector<FitCase> cases;
  if (!o.dataset.empty()) {
    if (!o.scene.empty()) throw UsageError("--dataset: give either SCENE MEASURED or --dataset DIR, not both");
    cases = loadDataset(o.dataset, o.limit, splitList(o.shots));
  } else {
    if (o.scene.empty() || o.measured.empty()) throw UsageError("fit needs SCENE.json MEASURED, or --dataset DIR");
    cases.push_back(loadFitCase(o.scene, o.measured));
  }
  for (const FitCase& c : cases)
    for (const std::string& w : plausibilityWarnings(c.measured, c.before))
      std::fprintf(stderr, "carom: warning: %s\n", w.c_str());
  // fixed physics of an earlier fit
  std::vector<std::string> fixed;
  if (!o.physics.empty())
    for (FitCase& c : cases) fixed = applyFitPhysics(c.model, o.physics);
  // the free parameters: named, or the default set (none when the physics is fixed)
  std::vector<std::string> names = o.params == "none" ? std::vector<std::string>{} : splitList(o.params);
  if (o.params.empty() && o.physics.empty()) names = defaultFreeParams(cases[0].model);
  // the cases as given: their physics with only the strikes fitted is the baseline a fit of
  // new physics must beat (turning laws on at their defaults can start worse than it)
  const std::vector<FitCase> asGiven = names.empty() ? std::vector<FitCase>{} : cases;
  std::vector<FreeParam> params;
  for (FitCase& c : cases) params = resolveFreeParams(c.model, names);  // same laws on every case

  FitOptions fo;
  fo.progress = !o.quiet;
  fo.starts = o.starts;
  fo.initial.fitElevation = o.elevation;
  fo.jobs = o.jobs > 0 ? o.jobs : hardwareJobs();
  fo.refitStrikeInSearch = true;  // a user's start may be far from the truth
  fo.initial.spinEscape = true;   // a strike left in a wrong spin basin is what a user fits to escape
  std::vector<InitialFit> held;
  if (o.holdInitial && o.initial) throw UsageError("--hold-initial holds the initial state, --initial fits it: give one");
  const bool hold = (o.dataset.empty() && !o.initial) || o.holdInitial;
  if (hold) {
    // each scene's strike, or (--hold-initial) its balls' given velocities and spins
    for (const FitCase& c : cases)
      held.push_back(sceneStrikeFit(
          loadScene(o.dataset.empty() ? o.scene
                                      : (std::filesystem::path(o.dataset) / "shots" / c.name / "scene.json").string()),
          c, o.holdInitial));
    fo.holdStrike = true;
  } else if (!o.physics.empty()) {
    // the strikes and clock offsets of that fit are the start (the error it reported is
    // reproduced, and a fit from there is never worse); shots it does not hold are fitted anew
    held = readFitStrikes(o.physics, cases);
  }
  if (!o.quiet)
    std::fprintf(stderr, "fit: %zu shot(s), %zu free parameter(s)%s%s\n", cases.size(), params.size(),
                 hold ? ", strike held at the scene's" : ", initial states fitted",
                 fixed.empty() ? "" : ", physics fixed from --physics");
  const FitResult r = fitPhysics(cases, params, fo, held.empty() ? nullptr : &held);

  std::printf("fitted %zu parameter(s) over %zu shot(s), %d samples: RMSE %.2f mm (%d simulations, %.2f s)\n",
              r.params.size(), r.cases.size(), r.residuals / 2, r.rmse * 1e3, r.evals, r.seconds);
  for (size_t k = 0; k < r.params.size(); ++k) {
    const double v = r.value[Eigen::Index(k)];
    const char* unit = r.params[k].unit.c_str();
    if (r.status[k] == ParamStatus::AtBound)
      std::printf("  %-22s = %-12.6g (on its bound: the optimum may lie beyond) %s\n", r.params[k].name.c_str(), v,
                  unit);
    else if (r.status[k] == ParamStatus::Unmoved)
      std::printf("  %-22s = %-12.6g (did not move from its start: not constrained by the data) %s\n",
                  r.params[k].name.c_str(), v, unit);
    else if (r.status[k] == ParamStatus::OnGrid)
      std::printf(
          "  %-22s = %-12.6g +- %-10.3g %s (on a profile grid point: the refinement did not move it; "
          "standard error from the profile)\n",
          r.params[k].name.c_str(), v, r.stdErr[Eigen::Index(k)], unit);
    else std::printf("  %-22s = %-12.6g +- %-10.3g %s\n", r.params[k].name.c_str(), v, r.stdErr[Eigen::Index(k)], unit);
  }
  if (r.modelError && !r.params.empty())
    std::printf(
        "  the error is %.1f noise floors: standard errors scaled x%.1f for the model error "
        "(residual autocorrelation %.3f)\n",
        r.noiseFloor > 0 ? r.rmse / r.noiseFloor : INFINITY, r.seScale, r.rho);
  for (Eigen::Index a = 0; a < r.corr.rows(); ++a)
    for (Eigen::Index b = a + 1; b < r.corr.cols(); ++b)
      if (std::abs(r.corr(a, b)) > 0.8)
        std::printf("  strongly correlated: %s and %s (%.2f)\n", r.params[size_t(a)].name.c_str(),
                    r.params[size_t(b)].name.c_str(), r.corr(a, b));
  if (r.cases.size() > 1) {
    std::vector<double> v;
    for (const CaseFit& c : r.cases) v.push_back(c.rmse);
    std::sort(v.begin(), v.end());
    std::printf("  per-shot RMSE: median %.1f mm, worst %.1f mm\n", v[v.size() / 2] * 1e3, v.back() * 1e3);
  } else {
    for (const auto& [id, e] : r.cases[0].ballRmse) std::printf("  %-8s RMSE %.2f mm\n", id.c_str(), e * 1e3);
  }
  // the scores beside the fit: the baseline and, over several shots, the prediction score
  FitScoreOptions so;
  so.predict = !o.noPredict;
  so.scoreWindow = o.scoreWindow;
  so.fit = fo;
  const FitScores sc = scoreFit(asGiven, cases, r, &held, so);
  if (sc.predicted)
    std::printf("  cue-ball RMSE over the shots (median, quartiles): refit %.1f mm (%.1f-%.1f), prediction %.1f mm "
                "(%.1f-%.1f; strikes fitted %s, the rest predicted)\n",
                sc.refitCue.median * 1e3, sc.refitCue.q1 * 1e3, sc.refitCue.q3 * 1e3, sc.predictCue.median * 1e3,
                sc.predictCue.q1 * 1e3, sc.predictCue.q3 * 1e3,
                o.scoreWindow > 0.0 ? ("on the first " + std::to_string(o.scoreWindow) + " s").c_str()
                                    : "through the cue ball's 3rd event");
  if (std::isfinite(sc.baselineRmse)) {
    std::printf("  baseline (the scene's physics as given, only the %s fitted): RMSE %.2f mm\n",
                hold ? "clock offset" : "strikes", sc.baselineRmse * 1e3);
    if (r.rmse > sc.baselineRmse)
      std::printf("  the fit ends worse than the baseline: RMSE %.2f mm against %.2f mm: the freed physics does not "
                  "explain these data better than the scene's own\n",
                  r.rmse * 1e3, sc.baselineRmse * 1e3);
  }
  if (outDir) {
    const std::string path = (outDir->path() / "fit.json").string();
    nlohmann::json j = fitJson(r, cases);
    addFitScores(j, sc, r);
    // the physics held from --physics goes along (marked held), so fits can be chained
    addHeldPhysics(j, o.physics);
    writeFileAtomic(path, [&](std::ostream& s) { s << j.dump(2) << "\n"; });
  }
  // the report of the fit, each shot's comparison under it, the scenes with the fitted strikes
  if (!o.out.empty() || !o.writeScenes.empty()) {
    FitOutputs fo2;
    fo2.reportDir = outDir ? outDir->str() : "";
    fo2.scenesDir = scenesDir ? scenesDir->str() : "";
    fo2.scenesDirShown = o.writeScenes;
    fo2.physicsFile = o.physics;
    for (const FitCase& c : cases) {
      const std::filesystem::path shot = std::filesystem::path(o.dataset) / "shots" / c.name;
      fo2.scenePaths.push_back(o.dataset.empty() ? o.scene : (shot / "scene.json").string());
      fo2.measuredPaths.push_back(o.dataset.empty() ? o.measured : (shot / "measured.csv").string());
    }
    FigureSink sink;
    const std::vector<std::string> scenes = writeFitOutputs(fo2, r, cases, sink);
    if (outDir) outDir->commit();
    if (scenesDir) scenesDir->commit();
    if (!o.out.empty())
      std::printf("wrote %s/fit.json, %s/report.md and %zu shot report(s)\n", o.out.c_str(), o.out.c_str(),
                  r.cases.size());
    if (!scenes.empty())
      std::printf("wrote %zu scene(s) with the fitted strike to %s\n", scenes.size(), o.writeScenes.c_str());
  }
  return 0;
}
}  // namespace

std::function<int()> setupFit(CLI::App& sub) {
  auto o = std::make_shared<FitCliOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON)");
  sub.add_option("measured", o->measured, "measurement file (any format compare reads)");
  sub.add_option("--dataset", o->dataset,
                 "folder of shots laid out as DIR/shots/NNN/{scene.json,measured.csv}: "
                 "shared physics, per-shot initial states");
  sub.add_option("--params", o->params,
                 "free parameters, comma separated: baseline (" + baselineParamNames() +
                     "), a law's (slope_y or table_slope.slope_y; a law not on is turned on) or a law name "
                     "(all its parameters). Default: " +
                     defaultFitParamNames() +
                     " and every parameter of the laws the scene turns on; \"none\": initial states only");
  sub.add_flag("--initial", o->initial,
               "fit the initial state (strike and clock offset) as well; without it a "
               "single shot keeps the scene's strike (always on with --dataset)");
  sub.add_flag("--hold-initial", o->holdInitial,
               "hold each scene's initial state: its shot, or the balls' given vel and spin (only the clock offset "
               "fitted; with --dataset too); the sensible default when the start is known (a simulated or synthetic "
               "shot, a scene written by --write-scenes or diagnose --write-scene)");
  sub.add_flag("--elevation", o->elevation, "fit the cue elevation of every strike too (masse, swerve)");
  sub.add_option("--physics", o->physics,
                 "fit.json of an earlier fit: its parameters are set and held "
                 "(only initial states, and any --params, are fitted)");
  sub.add_option("--limit", o->limit, "with --dataset: the first N shots only")->check(CLI::NonNegativeNumber);
  sub.add_option("--shots", o->shots, "with --dataset: these shots only (comma separated)");
  sub.add_option("--jobs", o->jobs,
                 "threads that simulate and fit the shots (default: every core; the result "
                 "is the same for any number)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--starts", o->starts, "starts of the global search (default 3)")->check(CLI::PositiveNumber);
  sub.add_option("--out", o->out,
                 "folder for fit.json, report.md (the fit) and shots/NAME/ (each shot's "
                 "comparison report under the fitted physics)");
  sub.add_option("--write-scenes", o->writeScenes,
                 "folder for NAME.json: each shot's scene with its fitted strike "
                 "and the fitted physics (to simulate, draw, render or compare it)");
  sub.add_flag("-q,--quiet", o->quiet, "no progress on stderr");
  sub.add_option("--score-window", o->scoreWindow,
                 "with --dataset: the prediction score fits each strike on this many seconds after the strike "
                 "(default 0: through the cue ball's 3rd event) and predicts the rest")
      ->check(CLI::NonNegativeNumber);
  sub.add_flag("--no-predict", o->noPredict, "with --dataset: skip the prediction score");
  sub.footer(
      "Bounded Nelder-Mead from several starts, then Levenberg-Marquardt over physics and initial "
      "states; standard errors and correlations from the Gauss-Newton covariance "
      "(docs/diagnosis.md).");
  return [o] { return runFit(*o); };
}

}  // namespace carom::cli
