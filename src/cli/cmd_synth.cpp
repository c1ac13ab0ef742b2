// carom synth SCENE.json --effect NAME:p=v ... --noise 0.001 --fps 120 --drop 0.02 --seed N
//                        [--round 0.001 --min-move 0.002] -o measured.csv
#include <cstdio>
#include <iostream>

#include "carom/core/atomic_file.h"
#include "carom/diagnose/synth.h"
#include "carom/diagnose/synth_dataset.h"
#include "carom/core/error.h"
#include <fstream>
#include <iterator>
#include "carom/io/input_limits.h"
#include "carom/io/scene_json.h"
#include "carom/io/simulate_scene.h"
#include "carom/measure/formats.h"
#include "cli/commands.h"

namespace carom::cli {
namespace {
struct SynthCliOptions {
  std::string scene;
  std::vector<std::string> effects;
  SynthOptions synth;
  std::string out;
  std::string dataset;  // --dataset DIR: many shots sharing the hidden physics
  SynthDatasetOptions ds;
  std::vector<double> speed;  // --speed MIN,MAX
};

int runSynthDataset(const SynthCliOptions& o, const std::vector<HiddenEffect>& hidden) {
  std::ifstream in(o.scene);
  if (!in) throw InputError(o.scene, "cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Scene sc = parseScene(text, o.scene);
  SynthDatasetOptions ds = o.ds;
  ds.track = o.synth;
  ds.seed = o.synth.seed;
  if (!o.speed.empty()) {
    if (o.speed.size() != 2) throw InputError("--speed", "expected MIN,MAX in m/s");
    ds.minSpeed = o.speed[0], ds.maxSpeed = o.speed[1];
  }
  // the size of every shot's measurement is checked before it is made
  checkFrameBudget(ds.track.fps, ds.maxDuration + ds.track.before + ds.track.after, double(sc.initial.balls.size()),
                   kInputLimits.trajectoryRows, "measurement rows per shot", "--fps");
  const std::vector<SynthShot> shots = synthesizeDataset(sc, hidden, ds);
  writeSynthDataset(o.dataset, text, o.scene, sc, o.effects, hidden, ds, shots);
  size_t samples = 0;
  for (const SynthShot& s : shots) samples += s.measured.sampleCount();
  std::fprintf(stderr, "carom synth: %zu shots, %zu samples, %zu hidden effect(s) -> %s (truth in %s/truth.json)\n",
               shots.size(), samples, hidden.size(), o.dataset.c_str(), o.dataset.c_str());
  return 0;
}

int runSynth(const SynthCliOptions& o) {
  std::vector<HiddenEffect> hidden;
  for (const std::string& spec : o.effects) hidden.push_back(parseHiddenEffect(spec));
  if (!o.dataset.empty()) return runSynthDataset(o, hidden);
  if (o.out.empty()) throw InputError("synth", "-o/--out is required (or --dataset DIR)");
  Scene sc = loadScene(o.scene);
  applyHiddenEffects(sc.model, hidden);
  const Simulation shot = simulate(sc);
  // the size of the measurement before it is made
  checkFrameBudget(o.synth.fps, o.synth.before + shot.restTime - shot.startTime() + o.synth.after,
                   double(shot.ids.size()), kInputLimits.trajectoryRows, "measurement rows", "--fps");
  const Measurement m = synthesize(sc.model, shot, o.synth);
  writeFileAtomic(o.out, [&](std::ostream& s) { writeCaromCsv(s, m); });
  std::fprintf(stderr, "carom synth: %zu samples of %zu balls over %.2f s (rest at %.2f s), %zu hidden effect(s)\n",
               m.sampleCount(), m.tracks.size(), m.t1() - m.t0(), shot.restTime, hidden.size());
  return 0;
}
}  // namespace

std::function<int()> setupSynth(CLI::App& sub) {
  auto o = std::make_shared<SynthCliOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON, docs/conventions.md section 6)")->required();
  sub.add_option("--effect", o->effects,
                 "hidden effect, repeatable: NAME[:p=v[,q=w]] turns law NAME on with those "
                 "parameters; PARAM=value sets a baseline parameter (e.g. e_ball=0.85)");
  sub.add_option("--noise", o->synth.noise, "RMS of the 2-D position noise, m (each axis gets noise/sqrt(2))")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--fps", o->synth.fps, "frame rate of the measurement, 1/s (default 120)")->check(CLI::PositiveNumber);
  sub.add_option("--drop", o->synth.drop, "probability that a ball is missing from a frame (0..1)")
      ->check(CLI::Range(0.0, 0.99));
  sub.add_option("--seed", o->synth.seed, "seed of the noise and the drops (default 1)");
  sub.add_option("--t0", o->synth.strikeTime, "measurement time of the strike, s (default 0)");
  sub.add_option("--before", o->synth.before, "seconds of frames before the strike (default 0)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--round", o->synth.round,
                 "grid the positions are rounded to, m, e.g. 0.001 like a tracker (default 0: off)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--min-move", o->synth.minMove,
                 "keep a ball's row only when it moved at least this far (m) since its last kept row, "
                 "e.g. 0.002; its first and last rows are always kept (default 0: off)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--ar-sd", o->synth.arSd,
                 "a tracker's time-correlated error: standard deviation per axis of an AR(1) error per ball, m "
                 "(default 0: off)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--ar-tau", o->synth.arTau, "correlation time of the AR(1) error, s (default 0.3)")
      ->check(CLI::PositiveNumber);
  sub.add_option("-o,--out", o->out, "measurement CSV to write: t,ball,x,y");
  sub.add_option("--dataset", o->dataset,
                 "write a whole dataset into this new folder instead: DIR/shots/NNN/{scene.json,measured.csv} "
                 "with the balls placed and struck at random, sharing the hidden effects; the scenes carry only "
                 "the balls' positions (no strike), the truth is in DIR/truth.json");
  sub.add_option("--shots", o->ds.shots, "with --dataset: number of shots (default 20)")->check(CLI::PositiveNumber);
  sub.add_option("--speed", o->speed, "with --dataset: MIN,MAX ball speed after the strike, m/s (default 1.5,4.5)")
      ->delimiter(',');
  sub.add_option("--max-offset", o->ds.maxOffset, "with --dataset: largest tip offset, ball radii (default 0.5)")
      ->check(CLI::Range(0.0, 0.9));
  sub.footer(
      "Simulates the scene with the hidden effects switched on (the scene file itself is not "
      "changed), samples every ball at the frame rate from the strike until 0.3 s after rest, "
      "adds Gaussian noise and drops frames; --round and --min-move then make it look like a tracker "
      "that rounds positions and reports a ball only when it moved. The analysis is not told what was hidden.\n"
      "Laws: carom law --list. The file is written under a temporary name and renamed.\n"
      "With --dataset DIR the scene is a template (its table, balls' ids and told physics): every shot gets "
      "random ball positions and a random strike (mostly aimed at an object ball), is simulated with the hidden "
      "effects and sampled with the options above; e.g. tracking-like data as real camera systems give: "
      "--fps 50 --noise 0.0005 --round 0.001 --min-move 0.002.");
  return [o] { return runSynth(*o); };
}

}  // namespace carom::cli
