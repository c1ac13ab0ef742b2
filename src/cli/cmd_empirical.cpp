// carom empirical SCENE.json MEASURED --out DIR [--fit]
// carom empirical --dataset DIR --out DIR [--fit] [--limit N] [--shots a,b]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "carom/diagnose/dataset.h"
#include "carom/diagnose/empirical.h"
#include "carom/report/empirical_figures.h"
#include "carom/io/scene_json.h"
#include "cli/commands.h"
#include "cli/lists.h"

namespace carom::cli {
namespace {
struct EmpiricalCliOptions {
  std::string scene, measured, dataset, out;
  bool fit = false;
  bool fitStrike = false;
  int limit = 0;
  std::string shots;
};

int runEmpirical(const EmpiricalCliOptions& o) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();  // for the report only
  std::vector<FitCase> cases;
  if (!o.dataset.empty()) {
    if (!o.scene.empty()) throw InputError("--dataset", "give either SCENE MEASURED or --dataset DIR, not both");
    cases = loadDataset(o.dataset, o.limit, splitList(o.shots));
  } else {
    if (o.scene.empty() || o.measured.empty())
      throw InputError("empirical", "needs SCENE.json MEASURED, or --dataset DIR");
    cases.push_back(loadFitCase(o.scene, o.measured));
  }
  const fs::path out(o.out);
  if (fs::exists(out) && !fs::is_directory(out)) throw InputError(o.out, "--out exists and is not a folder");
  if (out.has_parent_path() && !fs::is_directory(out.parent_path()))
    throw InputError(o.out, "--out: the folder " + out.parent_path().string() + " does not exist");

  EmpiricalOptions eo;
  eo.fitLaws = o.fit;
  eo.fitStrike = o.fitStrike;
  // the scenes' strikes, where they have one: the incoming spins are carried from them
  for (const FitCase& c : cases) {
    const fs::path scene =
        o.dataset.empty() ? fs::path(o.scene) : fs::path(o.dataset) / "shots" / c.name / "scene.json";
    eo.strikes.push_back(loadScene(scene.string()).strike);
  }
  const EmpiricalResult r = analyseEmpirics(cases, eo);

  // the folder appears whole, or not at all (atomic_file.h)
  StagedFolder staged(o.out);
  std::vector<std::string> figures;
  writeEmpirics(r, cases.front().model, staged.str());
  FigureSink sink;
  figures = writeEmpiricalFigures(sink, r, cases.front().model, staged.str());
  staged.commit();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // one screen of what the data show
  size_t nc = 0, nb = 0, nw = 0;
  for (const ShotEmpirics& s : r.shots) {
    for (const MeasuredCushionContact& k : s.cushions) nc += k.in.ok && k.out.ok;
    for (const BallContact& k : s.balls) nb += std::isfinite(k.throwAngle);
    nw += s.windows.size();
  }
  std::printf("measured %zu shot(s): %zu cushion contacts, %zu ball-ball contacts, %zu rolling windows (%.1f s)\n",
              r.shots.size(), nc, nb, nw, seconds);
  const MotionField& f = r.field;
  // the same numbers, units and digits as field.png's legend
  std::printf("  uniform part (%.2f, %.2f) +- %.2f mm/s^2: a bed slope of slope_x %.2e, slope_y %.2e +- %.1e rad\n",
              1e3 * f.uniform.x(), 1e3 * f.uniform.y(), 1e3 * f.uniformSigma.x(), f.slopeX, f.slopeY, f.slopeSigma);
  for (const Hotspot& h : f.hotspots)
    std::printf("  hotspot (%s) at x %.3f, y %.3f m: %.3f m/s^2, width %.2f m, depth %.2f mm, z %.1f\n",
                h.dip ? "dip" : "bump", h.x, h.y, h.magnitude, h.scale, h.depth * 1e3, h.z);
  if (f.hotspots.empty()) std::printf("  no local residual force stands out of the noise\n");
  // a shot whose balls hardly roll freely says so: its part of the field is a few runs at most
  {
    std::string few;
    int nFew = 0;
    for (const ShotEmpirics& s : r.shots)
      if (s.rolling.size() < 3) few += (nFew++ ? ", " : "") + s.name + " (" + std::to_string(s.rolling.size()) + ")";
    if (nFew)
      std::printf("  %d shot(s) with fewer than 3 rolling runs, too few to tell a local force on their own: %s\n", nFew,
                  few.c_str());
  }
  if (r.lawsFitted) {
    const EmpiricalLaws& L = r.laws;
    std::printf("  e(v_n) = %.3f %+.3f v_n %+.3f v_n^2 (%d contacts; best constant %.3f +- %.3f)\n", L.e[0], L.e[1],
                L.e[2], L.eContacts, L.eConst, L.eConstSigma);
    if (L.muMeasured)
      std::printf(
          "  mu(theta) = %.3f %+.3f theta %+.3f theta^2, measured (%d sliding contacts, %d sticking ones as lower "
          "bounds; best constant %.3f)\n",
          L.mu[0], L.mu[1], L.mu[2], L.muSliding, L.muBounds, L.muConst);
    else
      std::printf(
          "  mu(theta) = Han's Eq. 27 (not determined: %d sliding contacts, %d sticking ones only bound it "
          "from below, %d read without the scene's strike's spin)\n",
          L.muSliding, L.muBounds, L.muSpinUnknown);
    std::printf("  mu_ball = %.3f +- %.3f (%d contacts)\n", L.muBall, L.muBallSigma, L.muBallContacts);
    std::printf("  outgoing cushion velocity RMS: %.3f m/s with the model's law, %.3f m/s with physics.json's\n",
                L.rmsBefore, L.rmsAfter);
    const PhysicsCheck& pc = r.check;
    if (pc.refused)
      std::printf("  physics.json not written: the block makes compare worse on the %d shot(s) it came from (RMSE %.1f mm "
                  "with the scenes' physics, %.1f mm with the block)\n",
                  pc.shots, 1e3 * pc.rmseBefore, 1e3 * pc.rmseAfter);
    else if (pc.checked)
      std::printf("  compare on the %d shot(s) with a strike: RMSE %.1f mm with the scenes' physics, %.1f mm with "
                  "physics.json\n",
                  pc.shots, 1e3 * pc.rmseBefore, 1e3 * pc.rmseAfter);
    else
      std::printf("  physics.json not checked against compare: no scene has a strike to run it from\n");
  }
  std::string list;
  for (const std::string& name : figures) list += (list.empty() ? "" : ", ") + name;
  std::printf("figures: %s\n", list.c_str());
  if (!FigureSink::drawsPng())
    std::printf("  built without the renderer: the figures are SVG, and field.png (the table map) is not drawn\n");
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}
}  // namespace

std::function<int()> setupEmpirical(CLI::App& sub) {
  auto o = std::make_shared<EmpiricalCliOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON)");
  sub.add_option("measured", o->measured, "measurement file (any format compare reads)");
  sub.add_option("--dataset", o->dataset, "folder of shots laid out as DIR/shots/NNN/{scene.json,measured.csv}");
  sub.add_option("--out", o->out, "folder for impacts.csv, motion_field.csv, summary.json, ...")->required();
  sub.add_flag("--fit", o->fit, "fit e(v_n), mu(theta) and mu_ball to the contacts and write physics.json");
  sub.add_flag("--fit-strike", o->fitStrike,
               "for a scene without a strike: fit one and carry its spin along the contacts (else rolling spin)");
  sub.add_option("--limit", o->limit, "with --dataset: the first N shots only")->check(CLI::NonNegativeNumber);
  sub.add_option("--shots", o->shots, "with --dataset: these shots only (comma separated)");
  sub.footer(
      "Rebounds, throw, deceleration and the residual acceleration over the table, measured from the "
      "tracks with the model's prediction beside them (docs/empirical.md).");
  return [o] { return runEmpirical(*o); };
}

}  // namespace carom::cli
