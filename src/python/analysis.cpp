// Model versus measurement: compare, fit, diagnose (one shot and a dataset), empirical and synth,
// each as the CLI command runs it. Results are the JSON of the command's report file; when a
// folder is given the command's files are written there and the JSON is read back from them,
// so the Python object and the file hold the same content.
#include <cmath>
#include <filesystem>
#include <fstream>

#include "carom/core/error.h"
#include "carom/core/parallel.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/fit_scores.h"
#include "carom/report/dataset_diagnosis_report.h"
#include "carom/report/diagnose_report.h"
#include "carom/diagnose/empirical.h"
#include "carom/report/empirical_figures.h"
#include "carom/report/compare_report.h"
#include "carom/diagnose/synth.h"
#include "carom/io/input_limits.h"
#include "carom/io/scene_writer.h"
#include "carom/io/simulate_scene.h"
#include "carom/measure/plausibility.h"
#include "python/bindings.h"

namespace carom::python {
namespace {
namespace fs = std::filesystem;

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// a shot to fit: the scene's model and balls with the measurement checked against them
FitCase fitCase(const SceneHandle& s, const MeasurementHandle& mh, const std::string& name) {
  FitCase c;
  c.name = name;
  c.model = s.scene->model;
  c.before = s.scene->initial;
  c.measured = *mh.m;
  checkAgainstScene(c.measured, c.model, c.before.ids);
  if (c.measured.sampleCount() == 0) throw InputError(c.measured.source, "no usable samples");
  return c;
}

std::vector<FitCase> fitCases(const std::vector<std::tuple<SceneHandle, MeasurementHandle, std::string>>& shots,
                              const std::string& dataset, int limit, const std::vector<std::string>& only) {
  if (!dataset.empty()) return loadDataset(dataset, limit, only);
  std::vector<FitCase> cases;
  for (const auto& [s, m, name] : shots) cases.push_back(fitCase(s, m, name));
  if (cases.empty()) throw InputError("", "no shot given");
  return cases;
}

py::list warningsOf(const std::vector<FitCase>& cases) {
  py::list out;
  for (const FitCase& c : cases)
    for (const std::string& w : plausibilityWarnings(c.measured, c.before)) out.append(w);
  return out;
}

// ---- compare ----
py::dict compare(const SceneHandle& s, const MeasurementHandle& mh, bool fitInitial, bool fitElevation,
                 double fitWindow, std::optional<double> timeOffset, const std::string& ball,
                 const std::string& physics, const std::string& report,
                 const std::map<std::string, std::string>& rename, bool mirror) {
  Scene sc = *s.scene;
  if (!physics.empty()) applyFitPhysics(sc.model, physics);
  Measurement m = *mh.m;
  if (!rename.empty()) renameBalls(m, rename);
  if (mirror) mirrorY(m, sc.model.table.width);
  checkAgainstScene(m, sc.model, sc.initial.ids);
  if (m.sampleCount() == 0) throw InputError(m.source, "no usable samples");
  checkSceneMoves(sc, m, fitInitial);
  py::list warnings;
  for (const std::string& w : plausibilityWarnings(m, sc.initial)) warnings.append(w);
  int b = -1;
  if (!ball.empty()) {
    b = sc.initial.indexOf(ball);
    if (b < 0) throw InputError("ball", "no ball \"" + ball + "\" in the scene");
  }
  CompareRunOptions ro;
  ro.fitInitial = fitInitial;
  ro.fit.ball = b;
  ro.fit.fitElevation = fitElevation;
  ro.fit.window = fitWindow;
  ro.timeOffset = timeOffset;
  ro.compare.cueBall = b;
  CompareRun run;
  {
    py::gil_scoped_release nogil;
    run = compareScene(sc, m, ro);
  }
  ReportInput in;
  in.sceneFile = sc.source;
  in.measuredFile = m.source;
  in.model = &sc.model;
  in.shot = &run.shot;
  in.measurement = &m;
  in.comparison = &run.comparison;
  in.initial = &run.initial;
  in.fit = run.fit;
  in.usedFit = run.usedFit;
  if (run.fit) in.rmseBeforeFit = run.rmseScene;
  nlohmann::json j;
  if (!report.empty()) {
    FigureSink sink;
    writeReport(report, in, sink);
    j = readJson(fs::path(report) / "report.json");
  } else {
    j = reportJson(in);
    j["figures"] = nlohmann::json::array();
  }
  py::dict out;
  out["report"] = toPython(j);
  // the scene with the strike compared (the fitted one, or the scene's own) and the physics held
  const std::optional<Strike> strike = run.usedFit ? std::optional<Strike>(run.fit->strike) : sc.strike;
  out["scene"] = strike && s.text && !s.text->empty()
      ? toPython(sceneWithStrike(*s.text, sc.source, sc.model, sc.initial.ids, *strike))
      : py::object(py::none());
  out["warnings"] = warnings;
  out["notes"] = m.notes;
  return out;
}

// ---- fit ----
py::dict fit(const std::vector<std::tuple<SceneHandle, MeasurementHandle, std::string>>& shots,
             const std::string& dataset, int limit, const std::vector<std::string>& only,
             const std::optional<std::vector<std::string>>& params, bool initial, bool elevation,
             const std::string& physics, int starts, int jobs, const std::string& out) {
  std::vector<FitCase> cases = fitCases(shots, dataset, limit, only);
  py::list warnings = warningsOf(cases);
  std::vector<std::string> fixed;
  if (!physics.empty())
    for (FitCase& c : cases) fixed = applyFitPhysics(c.model, physics);
  std::vector<std::string> names;
  if (params) names = *params;
  else if (physics.empty()) names = defaultFreeParams(cases[0].model);
  std::vector<FreeParam> free;
  // the cases as given: the baseline of the scores (fit_scores.h), as `carom fit` reports it
  const std::vector<FitCase> asGiven = names.empty() ? std::vector<FitCase>{} : cases;
  for (FitCase& c : cases) free = resolveFreeParams(c.model, names);
  FitOptions fo;
  fo.starts = starts;
  fo.initial.fitElevation = elevation;
  fo.jobs = jobs > 0 ? jobs : hardwareJobs();
  fo.refitStrikeInSearch = true;  // as carom fit
  fo.initial.spinEscape = true;
  std::vector<InitialFit> held;
  const bool hold = dataset.empty() && shots.size() == 1 && !initial;
  if (hold) {
    held.push_back(sceneStrikeFit(*std::get<0>(shots[0]).scene, cases[0]));
    fo.holdStrike = true;
  } else if (!physics.empty()) {
    held = readFitStrikes(physics, cases);
  }
  FitResult r;
  {
    py::gil_scoped_release nogil;
    r = fitPhysics(cases, free, fo, held.empty() ? nullptr : &held);
  }
  FitScores sc;
  {
    py::gil_scoped_release nogil;
    FitScoreOptions so;
    so.fit = fo;
    sc = scoreFit(asGiven, cases, r, &held, so);
  }
  nlohmann::json j = fitJson(r, cases);
  addFitScores(j, sc, r);
  addHeldPhysics(j, physics);  // marked held, as `carom fit --physics` writes it
  if (!out.empty()) {
    fs::create_directories(out);
    std::ofstream f(fs::path(out) / "fit.json");
    f << j.dump(2) << "\n";
    if (!f) throw InputError(out, "cannot write fit.json");
  }
  py::dict d;
  d["fit"] = toPython(j);
  d["warnings"] = warnings;
  return d;
}

// ---- diagnose ----
py::object diagnoseShot(const SceneHandle& s, const MeasurementHandle& mh, const std::vector<std::string>& only,
                        int rungs, bool elevation, const std::string& report) {
  // named as loadFitCase names it: the scene's folder, else the file's stem
  std::string name = fs::path(s.scene->source).parent_path().filename().string();
  if (name.empty() || name == ".") name = fs::path(s.scene->source).stem().string();
  const FitCase shot = fitCase(s, mh, name);
  DiagnoseOptions opt;
  opt.maxRungs = rungs;
  opt.only = only;
  opt.fit.initial.fitElevation = elevation;
  opt.scene = s.scene.get();  // localised on the scene's own strike when it gives one, as the CLI does
  Diagnosis d;
  {
    py::gil_scoped_release nogil;
    d = diagnose(shot, opt);
  }
  if (report.empty()) return toPython(diagnosisJson(d));
  FigureSink sink;
  writeDiagnosisReport(report, d, shot, s.scene->source, mh.m->source, sink);
  return toPython(readJson(fs::path(report) / "report.json"));
}

py::object diagnoseDatasetDir(const std::string& dir, int limit, const std::vector<std::string>& shots, int folds,
                              int rungs, int jobs, const std::vector<std::string>& only, bool elevation,
                              const std::string& report, int outerFolds) {
  std::vector<FitCase> cases = loadDataset(dir, limit, shots);
  if (cases.size() < 2)
    throw InputError(dir, "a dataset diagnosis needs at least 2 shots (found " + std::to_string(cases.size()) + ")");
  if (folds < 2 || folds > int(cases.size()))
    throw InputError("folds", std::to_string(folds) + " folds for " + std::to_string(cases.size()) + " shots");
  if (outerFolds == 1) throw InputError("outer_folds", "1 outer fold holds nothing out: give 0 (none) or at least 2");
  DatasetDiagnoseOptions opt;
  opt.folds = folds;
  opt.outerFolds = outerFolds;  // < 0: DatasetDiagnoseOptions' default rule
  opt.maxRungs = rungs;
  opt.jobs = jobs > 0 ? jobs : hardwareJobs();
  opt.only = only;
  opt.fit.initial.fitElevation = elevation;
  DatasetDiagnosis d;
  {
    py::gil_scoped_release nogil;
    d = diagnoseDataset(cases, opt);
  }
  if (report.empty()) {
    nlohmann::json j = datasetDiagnosisJson(d);
    j["skipped"] = nlohmann::json::array();
    return toPython(j);
  }
  DatasetReportFiles files;
  for (const FitCase& c : cases) {
    const fs::path shot = fs::path(dir) / "shots" / c.name;
    files.scenePaths.push_back((shot / "scene.json").string());
    files.measuredPaths.push_back((shot / "measured.csv").string());
  }
  FigureSink sink;
  writeDatasetDiagnosisReport(report, d, cases, files, sink);
  return toPython(readJson(fs::path(report) / "report.json"));
}

// ---- empirical ----
py::dict empirical(const std::vector<std::tuple<SceneHandle, MeasurementHandle, std::string>>& shots,
                   const std::string& dataset, int limit, const std::vector<std::string>& only, bool fitLaws,
                   bool fitStrike, const std::string& out) {
  std::vector<FitCase> cases = fitCases(shots, dataset, limit, only);
  EmpiricalOptions eo;
  eo.fitLaws = fitLaws;
  eo.fitStrike = fitStrike;
  if (dataset.empty())
    for (const auto& sh : shots) eo.strikes.push_back(std::get<0>(sh).scene->strike);
  else
    for (const FitCase& c : cases)
      eo.strikes.push_back(loadScene((fs::path(dataset) / "shots" / c.name / "scene.json").string()).strike);
  EmpiricalResult r;
  {
    py::gil_scoped_release nogil;
    r = analyseEmpirics(cases, eo);
  }
  const Model& model = cases.front().model;
  py::dict d;
  py::list figures;
  if (!out.empty()) {
    fs::create_directories(out);
    writeEmpirics(r, model, out);
    FigureSink sink;
    for (const std::string& f : writeEmpiricalFigures(sink, r, model, out)) figures.append(f);
  }
  d["summary"] = toPython(empiricalSummary(r, model));
  d["physics"] = r.lawsFitted ? toPython(empiricalPhysics(r)) : py::object(py::none());
  d["figures"] = figures;
  return d;
}

// ---- synth ----
MeasurementHandle synth(const SceneHandle& s, const std::vector<std::string>& effects, const SynthOptions& opt) {
  Scene sc = *s.scene;
  std::vector<HiddenEffect> hidden;
  for (const std::string& spec : effects) hidden.push_back(parseHiddenEffect(spec, "effects"));
  applyHiddenEffects(sc.model, hidden, "effects");
  py::gil_scoped_release nogil;
  const Simulation shot = simulate(sc);
  checkFrameBudget(opt.fps, opt.before + shot.restTime - shot.startTime() + opt.after, double(shot.ids.size()),
                   kInputLimits.trajectoryRows, "measurement rows", "fps");
  return {std::make_shared<const Measurement>(synthesize(sc.model, shot, opt))};
}

}  // namespace

void bindAnalysis(py::module_& m) {
  using py::arg;
  m.def("compare", &compare, arg("scene"), arg("measurement"), arg("fit_initial"), arg("fit_elevation"),
        arg("fit_window"), arg("time_offset"), arg("ball"), arg("physics"), arg("report"), arg("rename"),
        arg("mirror_y"));
  m.def("fit", &fit, arg("shots"), arg("dataset"), arg("limit"), arg("only"), arg("params"), arg("initial"),
        arg("elevation"), arg("physics"), arg("starts"), arg("jobs"), arg("out"));
  m.def("diagnose", &diagnoseShot, arg("scene"), arg("measurement"), arg("only"), arg("rungs"), arg("elevation"),
        arg("report"));
  m.def("diagnose_dataset", &diagnoseDatasetDir, arg("dataset"), arg("limit"), arg("shots"), arg("folds"), arg("rungs"),
        arg("jobs"), arg("only"), arg("elevation"), arg("report"), arg("outer_folds") = -1);
  m.def("empirical", &empirical, arg("shots"), arg("dataset"), arg("limit"), arg("only"), arg("fit"), arg("fit_strike"),
        arg("out"));
  m.def(
      "synth",
      [](const SceneHandle& s, const std::vector<std::string>& effects, double noise, double fps, double drop,
         std::uint64_t seed, double t0, double before, double after, double round, double minMove) {
        if (!(fps > 0.0)) throw InputError("fps", "must be positive");
        if (!(noise >= 0.0)) throw InputError("noise", "must be non-negative");
        if (!(drop >= 0.0 && drop <= 0.99)) throw InputError("drop", "must lie in [0, 0.99]");
        if (!(before >= 0.0) || !(after >= 0.0)) throw InputError("before", "before and after must be non-negative");
        if (!(round >= 0.0) || !(minMove >= 0.0)) throw InputError("round", "round and min_move must be non-negative");
        SynthOptions o;
        o.noise = noise;
        o.fps = fps;
        o.drop = drop;
        o.seed = seed;
        o.strikeTime = t0;
        o.before = before;
        o.after = after;
        o.round = round;
        o.minMove = minMove;
        return synth(s, effects, o);
      },
      arg("scene"), arg("effects"), arg("noise"), arg("fps"), arg("drop"), arg("seed"), arg("t0"), arg("before"),
      arg("after"), arg("round"), arg("min_move"));
}

}  // namespace carom::python
