// predictShots() (prediction.h): each strike fitted on the opening, the whole shot scored.
#include "carom/diagnose/prediction.h"

#include <cmath>

#include "carom/core/parallel.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/tuning.h"
#include "carom/io/simulate_scene.h"

namespace carom {

std::vector<ShotPrediction> predictShots(const std::vector<FitCase>& cases, const PredictionOptions& opt) {
  std::vector<ShotPrediction> out(cases.size());
  parallelFor(cases.size(), opt.jobs, [&](size_t i) {
    const FitCase& c = cases[i];
    ShotPrediction& s = out[i];
    InitialFitOptions io;
    io.ball = c.ball;
    io.window = opt.window;
    io.events = opt.events;
    io.basinStarts = kFitTuning.strikeOnlyBasinStarts;
    io.windowStarts = kFitTuning.strikeOnlyWindowStarts;
    const InitialFit f = fitInitialState(c.model, c.before, c.measured, io);
    s.evals = f.evals;
    if (!f.ok) return;
    s.ball = f.ball;
    s.windowEnd = f.window;
    // the whole shot, predicted from that strike
    const SampleSet all = flattenSamples(c.measured, c.before.ids);
    const Simulation shot = simulateStruck(c.model, f.state, f.ball, c.measured.t1() - f.timeOffset + 0.05);
    ++s.evals;
    Eigen::VectorXd r;
    positionResiduals(c.model, shot, all, f.timeOffset, r);
    if (!r.allFinite() || r.size() == 0) return;
    s.ok = true;
    s.all = std::sqrt(r.squaredNorm() / double(r.size() / 2));
    const size_t b0 = all.begin[size_t(f.ball)], b1 = all.begin[size_t(f.ball) + 1];
    if (b1 > b0) s.cue = std::sqrt(r.segment(Eigen::Index(2 * b0), Eigen::Index(2 * (b1 - b0))).squaredNorm() /
                                   double(b1 - b0));
  });
  return out;
}

}  // namespace carom
