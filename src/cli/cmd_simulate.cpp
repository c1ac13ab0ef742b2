// carom simulate SCENE.json [--fps N] [--out traj.csv] [--events events.csv] [--json summary.json]
#include <cstdio>
#include <iostream>

#include "carom/core/atomic_file.h"
#include "carom/io/input_limits.h"
#include "carom/io/scene_json.h"
#include "carom/io/shot_summary.h"
#include "carom/io/simulate_scene.h"
#include "carom/io/trajectory_csv.h"
#include "carom/physics/rail_range.h"
#include "carom/physics/sample.h"
#include "carom/physics/three_cushion.h"
#include "cli/commands.h"

namespace carom::cli {
namespace {
struct SimulateOptions {
  std::string scene;
  double fps = 0.0;  // 0: the scene's frames.fps
  std::string out;
  std::string events;
  std::string json;
};

int runSimulate(const SimulateOptions& o) {
  Scene sc = loadScene(o.scene);
  Simulation shot = simulate(sc);  // the general evolver when effects need it
  const double fps = o.fps > 0.0 ? o.fps : sc.frames.fps;
  ThreeCushionReading r = readThreeCushion(sc.model, shot, sc.cueBall);
  const RailRangeCount rail = countRailRange(sc.model, shot);
  const int impacts = impactCount(shot);

  if (!o.out.empty()) {
    // the size of the trajectory before it is sampled
    const double until = sc.frames.until > 0.0 ? sc.frames.until : shot.restTime - shot.startTime();
    checkFrameBudget(fps, until, double(shot.ids.size()), kInputLimits.trajectoryRows, "trajectory rows",
                     o.fps > 0.0 ? "--fps" : o.scene + ": frames");
    auto frames = sampleFrames(sc.model, shot, fps, sc.frames.until);
    writeFileAtomic(o.out, [&](std::ostream& s) { writeTrajectoryCsv(s, shot.ids, frames); });
  }
  if (!o.events.empty()) writeFileAtomic(o.events, [&](std::ostream& s) { writeEventsCsv(s, shot); });
  if (!o.json.empty())
    writeFileAtomic(o.json, [&](std::ostream& s) { s << shotSummaryJson(o.scene, sc, shot).dump(2) << "\n"; });

  // summary
  std::printf("scene:     %s (%s table, %s physics)\n", o.scene.c_str(), sc.model.table.preset.c_str(),
              sc.model.physicsPreset.c_str());
  std::printf("events:    %zu (%d impacts)\n", shot.events.size(), impacts);
  std::printf("rest at:   %.3f s\n", shot.restTime);
  std::printf("cue ball:  %s, cushions: %s\n", shot.ids[size_t(sc.cueBall)].c_str(),
              r.cushions.empty() ? "none" : r.cushionSequence().c_str());
  for (const auto& c : r.cushions)
    std::printf("           %.3f s  %-6s at %.3f m = %.2f diamonds\n", c.t, cushionName(c.cushion), c.along, c.diamond);
  std::string hit;
  for (int b : r.ballsHit) hit += (hit.empty() ? "" : ",") + shot.ids[size_t(b)];
  std::printf("balls hit: %s\n", hit.empty() ? "none" : hit.c_str());
  if (shot.ids.size() >= 3)
    std::printf("point:     %s (%d cushions before the second ball)\n", r.scored ? "yes" : "no",
                r.cushionsBeforeSecond);
  else if (!r.ballsHit.empty()) std::printf("first hit: after %d cushions\n", r.cushionsBeforeSecond);
  if (r.mergedContacts > 0)
    std::printf("           (%d re-contacts of a rail the ball never left counted with the contact before)\n",
                r.mergedContacts);
  const RailLawRange range;
  if (rail.eq26 && rail.below + rail.above > 0)
    std::printf(
        "rail law:  Eq. 26 outside %.2f-%.2f m/s (where it gives Han's measured e = 0.6-0.95) at %d of %d "
        "cushion impacts (%d slower, %d faster; fastest %.2f m/s)\n",
        range.vLow, range.vHigh, rail.below + rail.above, rail.impacts, rail.below, rail.above, rail.fastest);
  if (rail.above > 0)
    std::fprintf(stderr,
                 "carom: warning: %d cushion impact(s) above %.2f m/s normal speed, where Han's Eq. 26 falls "
                 "below the restitutions he measured (e = 0.35 at 6 m/s, 0 at 7 m/s); for power shots consider %s\n",
                 rail.above, range.vHigh, railLawAlternatives());
  const Warnings& w = shot.final.warnings;
  if (w.total() > 0)
    std::fprintf(stderr, "carom: warning: %d event cap, %d time cap, %d non-finite, %d overlaps fixed\n", w.eventCap,
                 w.timeCap, w.nonFinite, w.overlapFixed);
  return 0;
}
}  // namespace

std::function<int()> setupSimulate(CLI::App& sub) {
  auto o = std::make_shared<SimulateOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON, docs/conventions.md)")->required();
  sub.add_option("--fps", o->fps,
                 "sampling rate of the trajectory CSV, frames per second "
                 "(default: the scene's frames.fps, else 600)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--out", o->out, "trajectory CSV: t,ball,x,y,vx,vy,wx,wy,wz,phase");
  sub.add_option("--events", o->events, "event CSV: t,type,ball,other,x,y,diamond");
  sub.add_option("--json", o->json,
                 "the summary as JSON: events, cushion sequence with diamonds, balls hit, "
                 "the point, rest time, rail-law range, warnings (docs/conventions.md)");
  sub.footer(
      "Prints the number of events, the rest time, the cue ball's cushion sequence with "
      "diamond readings, the balls it hit and whether the three-cushion point was made, and how many "
      "cushion impacts lie outside the speeds where Han's Eq. 26 was measured.\n"
      "Output files are written under a temporary name and renamed when complete.");
  return [o] { return runSimulate(*o); };
}

}  // namespace carom::cli
