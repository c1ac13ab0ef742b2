// carom simulate SCENE.json [--fps N] [--out traj.csv] [--events events.csv]
#include <cstdio>
#include <iostream>

#include "carom/core/atomic_file.h"
#include "carom/io/scene_json.h"
#include "carom/io/trajectory_csv.h"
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
};

int runSimulate(const SimulateOptions& o) {
  Scene sc = loadScene(o.scene);
  EvolveOptions eo;
  eo.strikeBall = sc.strike ? sc.strike->ball : -1;
  Shot shot = simulate(sc.model, sc.struck(), eo);  // the general evolver when effects need it
  const double fps = o.fps > 0.0 ? o.fps : sc.frames.fps;

  if (!o.out.empty()) {
    auto frames = sampleFrames(sc.model, shot, fps, sc.frames.until);
    writeFileAtomic(o.out, [&](std::ostream& s) { writeTrajectoryCsv(s, shot.ids, frames); });
  }
  if (!o.events.empty())
    writeFileAtomic(o.events, [&](std::ostream& s) { writeEventsCsv(s, shot); });

  // summary
  ThreeCushionReading r = readThreeCushion(sc.model, shot, sc.cueBall);
  int impacts = 0;
  for (const Event& e : shot.events)
    impacts += e.type == EventType::BallBall || e.type == EventType::BallCushion;
  std::printf("scene:     %s (%s table, %s physics)\n", o.scene.c_str(), sc.model.table.preset.c_str(),
              sc.model.physicsPreset.c_str());
  std::printf("events:    %zu (%d impacts)\n", shot.events.size(), impacts);
  std::printf("rest at:   %.3f s\n", shot.restTime);
  std::printf("cue ball:  %s, cushions: %s\n", shot.ids[size_t(sc.cueBall)].c_str(),
              r.cushions.empty() ? "none" : r.cushionSequence().c_str());
  for (const auto& c : r.cushions)
    std::printf("           %.3f s  %-6s at %.3f m = %.2f diamonds\n", c.t, cushionName(c.cushion),
                c.along, c.diamond);
  std::string hit;
  for (int b : r.ballsHit) hit += (hit.empty() ? "" : ",") + shot.ids[size_t(b)];
  std::printf("balls hit: %s\n", hit.empty() ? "none" : hit.c_str());
  if (shot.ids.size() >= 3)
    std::printf("point:     %s (%d cushions before the second ball)\n", r.scored ? "yes" : "no",
                r.cushionsBeforeSecond);
  else if (!r.ballsHit.empty())
    std::printf("first hit: after %d cushions\n", r.cushionsBeforeSecond);
  const Warnings& w = shot.final.warnings;
  if (w.total() > 0)
    std::fprintf(stderr, "carom: warning: %d event cap, %d time cap, %d non-finite, %d overlaps fixed\n",
                 w.eventCap, w.timeCap, w.nonFinite, w.overlapFixed);
  return 0;
}
}  // namespace

std::function<int()> setupSimulate(CLI::App& sub) {
  auto o = std::make_shared<SimulateOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON, DESIGN.md section 6)")->required();
  sub.add_option("--fps", o->fps, "sampling rate of the trajectory CSV, frames per second "
                                  "(default: the scene's frames.fps, else 600)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--out", o->out, "trajectory CSV: t,ball,x,y,vx,vy,wx,wy,wz,phase");
  sub.add_option("--events", o->events, "event CSV: t,type,ball,other,x,y,diamond");
  sub.footer("Prints the number of events, the rest time, the cue ball's cushion sequence with "
             "diamond readings, the balls it hit and whether the three-cushion point was made.\n"
             "Output files are written under a temporary name and renamed when complete.");
  return [o] { return runSimulate(*o); };
}

}  // namespace carom::cli
