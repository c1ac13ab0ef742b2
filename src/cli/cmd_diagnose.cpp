// carom diagnose SCENE.json MEASURED --report DIR [--only a,b]
// carom diagnose --dataset DIR --report OUT [--limit N] [--shots a,b] [--folds K] [--jobs N] [--only a,b]
#include <cstdio>
#include <filesystem>

#include "carom/core/error.h"
#include "carom/core/parallel.h"
#include "carom/core/atomic_file.h"
#include "carom/report/dataset_diagnosis_report.h"

#include "carom/diagnose/dataset.h"
#include "carom/report/diagnose_report.h"
#include "carom/io/scene_writer.h"
#include "carom/diagnose/tuning.h"
#include "carom/io/scene_json.h"
#include "cli/commands.h"
#include "cli/lists.h"
#include "cli/param_names.h"

#include <fstream>
#include <map>
#include <sstream>

namespace carom::cli {
namespace {
struct DiagnoseCliOptions {
  std::string scene, measured, report, only, dataset, shots;
  bool quiet = false, skipBad = false, elevation = false, holdInitial = false, whiteFloor = false;
  std::string writeScene;  // --write-scene OUT.json: the scene with the verdict's physics
  int rungs = 3, limit = 0, folds = -1, choiceFolds = 2, jobs = 0;  // folds -1: 5, fewer on small datasets
  std::string foldBy = "contiguous";
  double scoreWindow = 0.0;
};

// per shot, the value of column `field` of DIR/shots.csv (the shots' grouping for --fold-by)
std::vector<std::string> foldKeysFrom(const std::string& dir, const std::string& field,
                                      const std::vector<FitCase>& cases) {
  const std::string path = (std::filesystem::path(dir) / "shots.csv").string();
  std::ifstream in(path);
  if (!in) throw InputError(path, "--fold-by " + field + " needs this file with a \"shot\" and a \"" + field + "\" column");
  auto split = [](const std::string& line) {
    std::vector<std::string> v;
    std::string cell;
    std::istringstream ss(line);
    while (std::getline(ss, cell, ',')) {
      while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
      v.push_back(cell);
    }
    return v;
  };
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "empty");
  const std::vector<std::string> head = split(line);
  const auto col = [&](const std::string& n) { return std::find(head.begin(), head.end(), n) - head.begin(); };
  const long shotCol = col("shot"), keyCol = col(field);
  if (size_t(shotCol) >= head.size()) throw InputError(path + ":1", "no \"shot\" column");
  if (size_t(keyCol) >= head.size()) throw InputError(path + ":1", "no \"" + field + "\" column for --fold-by");
  std::map<std::string, std::string> key;
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> c = split(line);
    if (size_t(std::max(shotCol, keyCol)) >= c.size())
      throw InputError(path + ":" + std::to_string(ln), "too few columns");
    key[c[size_t(shotCol)]] = c[size_t(keyCol)];
  }
  std::vector<std::string> out;
  for (const FitCase& c : cases) {
    auto it = key.find(c.name);
    if (it == key.end()) throw InputError(path, "no row for shot " + c.name + " (--fold-by " + field + ")");
    out.push_back(it->second);
  }
  return out;
}

int runDatasetDiagnosis(const DiagnoseCliOptions& o) {
  if (!o.scene.empty() || !o.measured.empty())
    throw UsageError("--dataset: give either SCENE MEASURED or --dataset DIR, not both");
  if (o.holdInitial || !o.writeScene.empty())
    throw UsageError(std::string(o.holdInitial ? "--hold-initial" : "--write-scene") +
                     " is for one shot (a dataset's diagnosis writes fit.json; carom fit --dataset --physics "
                     "OUT/fit.json --write-scenes DIR writes its scenes)");
  StagedFolder report(o.report);  // the report appears whole, or not at all
  std::vector<std::string> skipped;
  std::vector<FitCase> cases = loadDataset(o.dataset, o.limit, splitList(o.shots), o.skipBad ? &skipped : nullptr);
  // the first few shots left out, one line each, then how many more (the report lists all)
  constexpr size_t kListed = 20;
  for (size_t k = 0; k < skipped.size() && k < kListed; ++k)
    std::fprintf(stderr, "carom: left out %s\n", skipped[k].c_str());
  if (skipped.size() > kListed)
    std::fprintf(stderr, "carom: left out %zu more shots\n", skipped.size() - kListed);
  if (cases.size() < 2)
    throw InputError(o.dataset,
                     "a dataset diagnosis needs at least 2 shots (found " + std::to_string(cases.size()) + ")");
  if (o.choiceFolds > int(cases.size()))
    throw InputError("--choice-folds",
                     std::to_string(o.choiceFolds) + " folds for " + std::to_string(cases.size()) + " shots");
  if (o.folds == 1) throw InputError("--folds", "1 outer fold holds nothing out: give 0 (none) or at least 2");
  DatasetDiagnoseOptions opt;
  opt.folds = o.choiceFolds;
  opt.outerFolds = o.folds;
  if (o.folds < 0) {
    // the default: 5 outer folds, fewer where each training fold would hold too few shots
    opt.outerFolds = defaultOuterFolds(cases.size());
    if (opt.outerFolds < kDiagnoseTuning.outerFolds)
      std::fprintf(stderr, "diagnose: %zu shots: %s\n", cases.size(),
                   opt.outerFolds ? ("nested validation over " + std::to_string(opt.outerFolds) + " outer folds").c_str()
                                  : "too few shots for a nested validation (no held-out score)");
  }
  opt.scoreWindow = o.scoreWindow;
  if (o.foldBy == "contiguous" || o.foldBy == "mod") {
    opt.foldBy = o.foldBy;
  } else {
    opt.foldBy = "field";
    opt.foldKeys = foldKeysFrom(o.dataset, o.foldBy, cases);
  }
  opt.maxRungs = o.rungs;
  opt.jobs = o.jobs > 0 ? o.jobs : hardwareJobs();
  opt.progress = !o.quiet;
  opt.only = splitList(o.only);
  opt.fit.initial.fitElevation = o.elevation;
  if (!o.quiet)
    std::fprintf(stderr, "diagnose: %zu shots, %d outer folds (%s), %d choice folds, %d thread(s)\n", cases.size(),
                 opt.outerFolds, o.foldBy.c_str(), opt.folds, opt.jobs);
  const DatasetDiagnosis d = diagnoseDataset(cases, opt);
  DatasetReportFiles files;
  files.skipped = skipped;
  for (const FitCase& c : cases) {
    const std::filesystem::path shot = std::filesystem::path(o.dataset) / "shots" / c.name;
    files.scenePaths.push_back((shot / "scene.json").string());
    files.measuredPaths.push_back((shot / "measured.csv").string());
  }
  FigureSink sink;
  writeDatasetDiagnosisReport(report.str(), d, cases, files, sink);
  report.commit();
  std::printf("%zu shots, %d folds, noise floor %.2f mm\n", cases.size(), d.folds, d.noiseFloor * 1e3);
  std::printf("ladder (median cue-ball RMSE, in sample / choice folds' validation):\n");
  for (const Rung& r : d.ladder) {
    std::string name = r.laws.empty() ? "baseline" : "+ " + r.added;
    for (const std::string& x : r.dropped) name += " - " + x;
    std::printf("  %-30s %6.1f / %6.1f cm  (RMSE %.2f mm, BIC %.0f)\n", name.c_str(), r.cue.median * 100,
                r.cueHeldOut.median * 100, r.fit.rmse * 1e3, r.fit.bic());
    for (size_t k = 0; k < r.fit.params.size(); ++k)
      std::printf("      %-24s = %-12.6g %s\n", r.fit.params[k].name.c_str(), r.fit.value[Eigen::Index(k)],
                  r.fit.status[k] == ParamStatus::Free || r.fit.status[k] == ParamStatus::OnGrid
                      ? ("+- " + std::to_string(r.fit.stdErr[Eigen::Index(k)]) +
                         (r.fit.status[k] == ParamStatus::OnGrid ? " (on_grid)" : ""))
                            .c_str()
                      : (std::string("(") + paramStatusName(r.fit.status[k]) + ")").c_str());
  }
  const NestedValidation& nv = d.nested;
  if (nv.folds > 0)
    std::printf(
        "held out (%d outer folds, each ladder climbed without its shots), median cue-ball RMSE: refit %.1f cm, "
        "prediction %.1f cm; under the scenes' physics %.1f / %.1f cm (prediction better on %d of %zu shots)\n",
        nv.folds, nv.refitQ.median * 100, nv.predictQ.median * 100, nv.refitBaseQ.median * 100,
        nv.predictBaseQ.median * 100, nv.predictBetter, cases.size());
  for (const LocalEffect& e : d.local) std::printf("local effect: %s\n", e.sentence.c_str());
  std::printf("%s\nreport: %s/report.md (%d simulations, %.0f s)\n", datasetSentence(d).c_str(), o.report.c_str(),
              d.evals, d.seconds);
  std::printf("%s\n", verdictLine(d.verdict).c_str());  // the verdict is always the last line
  return 0;
}

int runDiagnose(const DiagnoseCliOptions& o) {
  if (!o.dataset.empty()) return runDatasetDiagnosis(o);
  if (o.scene.empty() || o.measured.empty()) throw UsageError("diagnose needs SCENE.json MEASURED, or --dataset DIR");
  StagedFolder report(o.report);  // the report appears whole, or not at all
  const FitCase shot = loadFitCase(o.scene, o.measured);
  const Scene scene = loadScene(o.scene);
  DiagnoseOptions opt;
  opt.scene = &scene;
  opt.progress = !o.quiet;
  opt.maxRungs = o.rungs;
  opt.only = splitList(o.only);
  opt.fit.initial.fitElevation = o.elevation;
  opt.correlatedNoise = !o.whiteFloor;
  if (o.holdInitial) {
    // the scene's strike, or its balls' given velocities and spins, held in every fit
    opt.fit.holdStrike = true;
    opt.fit.initial.hold = std::make_shared<const InitialFit>(sceneStrikeFit(scene, shot, true));
  }
  const Diagnosis d = diagnose(shot, opt);
  FigureSink sink;
  writeDiagnosisReport(report.str(), d, shot, o.scene, o.measured, sink);
  // fit.json of the last rung, as carom fit writes it: `fit --physics` and `compare --physics` hold it
  if (!d.ladder.empty()) {
    std::vector<FitCase> final = {shot};
    final[0].model = d.finalModel;
    nlohmann::json j = fitJson(d.ladder.back().fit, final);
    j["baseline_rmse_m"] = d.baselineRmse;
    j["worse_than_baseline"] = d.verdict.finalRmse > d.baselineRmse;
    writeFileAtomic((std::filesystem::path(report.str()) / "fit.json").string(),
                    [&](std::ostream& s) { s << j.dump(2) << "\n"; });
  }
  report.commit();
  // the scene with the verdict's physics: its held start as it was, else the last rung's strike
  if (!o.writeScene.empty() && !d.ladder.empty() && !d.ladder.back().fit.cases.empty()) {
    const InitialFit& f = d.ladder.back().fit.cases[0].initial;
    if (f.stateGiven || o.holdInitial) writeSceneWithPhysics(o.scene, o.writeScene, d.finalModel);
    else writeSceneWithStrike(o.scene, o.writeScene, d.finalModel, shot.before.ids, f.strike);
  }
  std::printf("noise floor %.2f mm, baseline RMSE %.2f mm (%s)\n", d.noiseFloor * 1e3, d.baselineRmse * 1e3,
              o.holdInitial ? "the scene's initial state held" : "initial state fitted");
  if (d.correlatedNoise.found)
    std::printf("the floor includes a time-correlated tracking error: %.2f mm per axis, correlation time %.2f s\n",
                d.correlatedNoise.sd * 1e3, d.correlatedNoise.tau);
  if (d.firstDivergence) std::printf("%s\n", d.firstDivergence->sentence.c_str());
  std::printf("ranking (dBIC < 0 is better; decisive below -%.0f):\n", kDiagnoseTuning.decisiveEvidence);
  for (size_t k = 0; k < d.ranking.size() && k < 6; ++k)
    std::printf("  %zu. %-26s RMSE %7.2f -> %7.2f mm  dBIC %+9.1f%s\n", k + 1, d.ranking[k].name.c_str(),
                d.ranking[k].rmseBefore * 1e3, d.ranking[k].rmseAfter * 1e3, d.ranking[k].deltaBic,
                d.ranking[k].decisive ? "  decisive" : "");
  for (const Candidate& r : d.failed)
    std::printf("  failed fit: %s (ended at %.2f mm, worse than the baseline)\n", r.name.c_str(), r.rmseAfter * 1e3);
  for (const auto& [a, b] : d.confounded)
    std::printf("confounded: %s and %s fit the data about equally\n", a.c_str(), b.c_str());
  std::printf("ladder:");
  for (const Rung& r : d.ladder) {
    std::string dropped;
    for (const std::string& n : r.dropped) dropped += " -" + n;
    std::printf(" %s%s %.2f mm;", r.laws.empty() ? "baseline" : ("+" + r.added).c_str(), dropped.c_str(), r.fit.rmse * 1e3);
  }
  std::printf("\n");
  for (const LocalEffect& e : d.local) std::printf("local effect: %s\n", e.sentence.c_str());
  std::printf("%s\nreport: %s/report.md (%.1f s)\n", diagnosisSentence(d).c_str(), o.report.c_str(), d.seconds);
  if (!o.writeScene.empty())
    std::printf("wrote %s: the scene with the last rung's physics%s\n", o.writeScene.c_str(),
                o.holdInitial ? "" : " and strike");
  if (d.verdict.finalRmse > d.baselineRmse)
    std::printf("the diagnosis ends worse than its baseline: RMSE %.2f mm against %.2f mm\n",
                d.verdict.finalRmse * 1e3, d.baselineRmse * 1e3);
  std::printf("%s\n", verdictLine(d.verdict).c_str());  // the verdict is always the last line
  return 0;
}
}  // namespace

std::function<int()> setupDiagnose(CLI::App& sub) {
  auto o = std::make_shared<DiagnoseCliOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON)");
  sub.add_option("measured", o->measured, "measurement file (any format compare reads)");
  sub.add_option("--dataset", o->dataset,
                 "a folder of shots DIR/shots/NNN/{scene.json,measured.csv}: physics shared "
                 "by all shots, each with its own strike, cross-validated over shots");
  sub.add_option("--limit", o->limit, "with --dataset: the first N shots only")->check(CLI::NonNegativeNumber);
  sub.add_option("--shots", o->shots, "with --dataset: these shots only (comma separated)");
  sub.add_option("--folds", o->folds,
                 "with --dataset: outer folds of the nested validation (default 5, at most half the shots; 0: none): the whole ladder "
                 "climbs again without each fold and scores its shots, the only figures called held out")
      ->check(CLI::Range(0, 1000));
  sub.add_option("--choice-folds", o->choiceFolds,
                 "with --dataset: folds of the held-out gate inside the shots a ladder climbs on (default 2)")
      ->check(CLI::Range(2, 1000));
  sub.add_option("--fold-by", o->foldBy,
                 "with --dataset: how shots go into folds: contiguous (blocks in name order, default), mod "
                 "(shot i in fold i mod K), or a column of DIR/shots.csv (shots sharing its value stay together)");
  sub.add_option("--score-window", o->scoreWindow,
                 "with --dataset: the prediction score fits each strike on this many seconds after the strike "
                 "(default 0: through the cue ball's 3rd event) and predicts the rest")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--jobs", o->jobs,
                 "threads that simulate and fit the shots (default: every core; the result is "
                 "the same for any number)")
      ->check(CLI::PositiveNumber);
  sub.add_flag("--skip-bad", o->skipBad,
               "with --dataset: leave out shots that fail to load (listed in the report) "
               "instead of stopping");
  sub.add_flag("--elevation", o->elevation, "fit the cue elevation of every strike too (masse, swerve)");
  sub.add_flag("--hold-initial", o->holdInitial,
               "hold the scene's initial state (its shot, or the balls' given vel and spin) in every fit, only the "
               "clock offset fitted; the sensible default when the start is known: a simulated or synthetic shot, "
               "a scene written by --write-scene or carom fit --write-scenes (without it the strike is fitted anew)");
  sub.add_flag("--white-floor", o->whiteFloor,
               "the noise floor and the evidence from the white noise alone (no time-correlated tracking error "
               "looked for on the baseline's rolling and resting windows)");
  sub.add_option("--write-scene", o->writeScene,
                 "write the scene with the verdict's physics (the last rung's) and its fitted strike (or the held "
                 "start) to this file, e.g. to compare, fit or simulate it next");
  sub.add_option("--report", o->report,
                 "folder for report.md, report.json, ladder.svg, baseline/ and final/ (with --dataset: fit.json, "
                 "report.json, report.md, ladder_cdf.png and worst/NNN/)")
      ->required();
  sub.add_option("--only", o->only,
                 "candidates to try, comma separated (default: every law not on and the "
                 "parameters " +
                     candidateParamNames() + ")");
  sub.add_option("--rungs", o->rungs, "most candidates the ladder adds (default 3)")->check(CLI::PositiveNumber);
  sub.add_flag("-q,--quiet", o->quiet, "no progress on stderr");
  sub.footer(
      "Fits the initial state, then every candidate with it, ranks them by BIC and climbs the ladder "
      "baseline -> + best -> ... until nothing helps. The last line of output is the verdict: "
      "\"most likely missing: NAME[+NAME]\", \"no missing effect\" (the data are explained) or \"no candidate "
      "explains the error (RMSE X mm, N noise floors)\" (docs/diagnosis.md).");
  return [o] { return runDiagnose(*o); };
}

}  // namespace carom::cli
