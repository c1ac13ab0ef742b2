// carom compare SCENE.json MEASURED --report DIR [--fit-initial] [--physics fit.json]
//               [--write-scene FILE] [--format F] [--corners ...]
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "carom/diagnose/align.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/diagnose/noise.h"
#include "carom/report/compare_report.h"
#include "carom/report/figure_sink.h"
#include "carom/io/scene_json.h"
#include "carom/io/scene_writer.h"
#include "carom/measure/formats.h"
#include "carom/measure/plausibility.h"
#include "cli/commands.h"

namespace carom::cli {
namespace {
struct CompareCliOptions {
  std::string scene;
  std::string measured;
  std::string report;
  std::string format = "auto";
  std::string corners;
  std::string rename;
  std::string shotId;
  std::string ball;
  std::string physics;
  std::string writeScene;
  bool fitInitial = false;
  bool fitElevation = false;
  bool mirror = false;
  double timeOffset = NAN;
  double fitWindow = -1.0;
};

std::array<Vec2, 4> parseCorners(const std::string& s) {
  std::string t = s;
  for (char& c : t)
    if (c == ',' || c == ';') c = ' ';
  std::istringstream in(t);
  std::array<Vec2, 4> c;
  for (auto& p : c)
    if (!(in >> p.x() >> p.y()))
      throw InputError("--corners",
                       "expected 8 numbers u0,v0,u1,v1,u2,v2,u3,v3 (pixels of the "
                       "lower-left, lower-right, upper-right, upper-left nose corners)");
  std::string extra;
  if (in >> extra) throw InputError("--corners", "expected exactly 8 numbers");
  return c;
}

std::map<std::string, std::string> parseRename(const std::string& s) {
  std::map<std::string, std::string> m;
  std::istringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw InputError("--rename", "expected NAME=BALL pairs separated by commas (got \"" + item + "\")");
    m[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return m;
}

int runCompare(const CompareCliOptions& o) {
  Scene sc = loadScene(o.scene);
  StagedFolder report(o.report);  // the report appears whole, or not at all
  if (!o.writeScene.empty() && !o.fitInitial && !sc.strike)
    throw InputError(o.scene, "no \"shot\" to write: --write-scene needs --fit-initial or a scene with a \"shot\"");
  if (!o.physics.empty()) applyFitPhysics(sc.model, o.physics);
  ReadOptions ro;
  ro.format = measureFormatFromName(o.format);
  if (!o.corners.empty()) ro.cornersPx = parseCorners(o.corners);
  ro.tableLength = sc.model.table.length;
  ro.tableWidth = sc.model.table.width;
  ro.shotId = o.shotId;
  Measurement m = readMeasurement(o.measured, ro);
  if (!o.rename.empty()) renameBalls(m, parseRename(o.rename));
  if (o.mirror) mirrorY(m, sc.model.table.width);
  checkAgainstScene(m, sc.model, sc.initial.ids);
  if (m.sampleCount() == 0) throw InputError(o.measured, "no usable samples");
  checkSceneMoves(sc, m, o.fitInitial);  // balls at rest held against a measured strike
  for (const std::string& w : plausibilityWarnings(m, sc.initial))
    std::fprintf(stderr, "carom: warning: %s\n", w.c_str());
  int ball = -1;
  if (!o.ball.empty()) {
    ball = sc.initial.indexOf(o.ball);
    if (ball < 0) throw InputError("--ball", "no ball \"" + o.ball + "\" in the scene");
  }

  CompareRunOptions ro2;
  ro2.fitInitial = o.fitInitial;
  ro2.fit.ball = ball;
  ro2.fit.fitElevation = o.fitElevation;
  ro2.fit.window = o.fitWindow;
  if (std::isfinite(o.timeOffset)) ro2.timeOffset = o.timeOffset;
  ro2.compare.cueBall = ball;
  const CompareRun run = compareScene(sc, m, ro2);
  const Comparison& c = run.comparison;
  const std::optional<InitialFit>& fit = run.fit;

  ReportInput in;
  in.sceneFile = o.scene;
  in.measuredFile = o.measured;
  in.model = &sc.model;
  in.shot = &run.shot;
  in.measurement = &m;
  in.comparison = &c;
  in.initial = &run.initial;
  in.fit = fit;
  in.usedFit = run.usedFit;
  if (fit) in.rmseBeforeFit = run.rmseScene;
  FigureSink sink;
  writeReport(report.str(), in, sink);
  // the scene with the strike compared (fitted or the scene's own) and the physics held
  if (!o.writeScene.empty()) {
    const std::optional<Strike> strike = run.usedFit ? std::optional<Strike>(fit->strike) : sc.strike;
    if (!strike)
      throw InputError("--write-scene", "the scene has no \"shot\" and no strike was fitted: nothing to write");
    writeSceneWithStrike(o.scene, o.writeScene, sc.model, sc.initial.ids, *strike);
  }
  report.commit();

  std::printf("measured:  %s (%s, %zu samples, %zu balls)\n", o.measured.c_str(), m.format.c_str(), m.sampleCount(),
              m.tracks.size());
  if (fit && fit->ok)
    std::printf(
        "fit:       %s speed %.3f m/s, aim %.2f deg, side %.3f R, height %.3f R, strike at %.3f s "
        "(%d simulations, %.3f s)\n",
        sc.initial.ids[size_t(fit->ball)].c_str(), *fit->strike.speed, fit->strike.aimDeg, fit->strike.side,
        fit->strike.height, fit->timeOffset, fit->evals, fit->seconds);
  else if (fit) std::printf("fit:       %s\n", fit->message.c_str());
  std::printf("rmse:      %.1f mm (noise floor %.2f mm)\n", c.rmse * 1e3, c.noiseFloor * 1e3);
  for (const BallErrors& b : c.balls)
    std::printf("           %-8s %.1f mm (max %.1f mm)\n", b.ball.c_str(), b.rmse * 1e3, b.max * 1e3);
  std::printf("diverges:  %s\n",
              c.firstDivergence ? c.firstDivergence->sentence.c_str() : "no (within the noise floor)");
  std::printf("report:    %s/report.md\n", o.report.c_str());
  if (!o.writeScene.empty())
    std::printf("scene:     %s (strike at t = %.4f s of the measurement: --time-offset %.6f compares it again)\n",
                o.writeScene.c_str(), c.timeOffset, c.timeOffset);
  for (const auto& n : m.notes) std::fprintf(stderr, "carom: note: %s: %s\n", o.measured.c_str(), n.c_str());
  return 0;
}
}  // namespace

std::function<int()> setupCompare(CLI::App& sub) {
  auto o = std::make_shared<CompareCliOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON): table, balls, physics, optional strike")->required();
  sub.add_option("measured", o->measured, "measured tracks (docs/measurements.md)")->required();
  sub.add_option("--report", o->report, "folder for report.md, report.json and the figures paths.png, error.png")
      ->required();
  sub.add_flag("--fit-initial", o->fitInitial,
               "estimate the struck ball's speed, direction, spin and the strike time "
               "from the data");
  sub.add_option("--physics", o->physics,
                 "fit.json of carom fit: its parameters are set on the scene's model "
                 "(turning on the laws they belong to) before comparing");
  sub.add_option("--write-scene", o->writeScene,
                 "write the scene with the strike compared (the fitted one with "
                 "--fit-initial) and the physics used, to simulate, draw or render it");
  sub.add_flag("--fit-elevation", o->fitElevation, "with --fit-initial: free the cue elevation too");
  sub.add_option("--fit-window", o->fitWindow,
                 "with --fit-initial: seconds of data after the strike to fit; -1 "
                 "(default): the whole measurement; 0: through the struck ball's 3rd event");
  sub.add_option("--format", o->format, "auto, carom, pixel, tracker, kinovea, mywebsport (default auto)");
  sub.add_option("--corners", o->corners,
                 "pixel tracks: u0,v0,u1,v1,u2,v2,u3,v3 of the lower-left, lower-right, "
                 "upper-right, upper-left cushion-nose corners");
  sub.add_option("--rename", o->rename, "NAME=BALL,... maps track names in the file to scene ball ids");
  sub.add_flag("--mirror-y", o->mirror, "mirror the measurement: y -> W - y");
  sub.add_option("--shot", o->shotId, "mywebsport: PathTrackingId of the shot in a match file");
  sub.add_option("--ball", o->ball, "the struck ball (default: the scene's, else the first ball that moves)");
  sub.add_option("--time-offset", o->timeOffset, "measurement time of the strike, s (default: estimated)");
  sub.footer(
      "A scene without a \"shot\" (and no moving ball) needs --fit-initial when the data show a strike.\n"
      "Warns on stderr when the measurement lasts longer than any shot (times in ms?) or a ball is "
      "first seen more than 5 cm from its scene position (another shot's scene?).\n"
      "Exit code 0 whenever the comparison ran, however large the error; 1 on bad input.\n"
      "Every output file is written under a temporary name and renamed when complete.");
  return [o] { return runCompare(*o); };
}

}  // namespace carom::cli
