// holdInitialState() (fit_initial.h): a held initial state, only its clock offset fitted.
#include <algorithm>
#include <cmath>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/diagnose/optimize.h"
#include "carom/io/simulate_scene.h"

namespace carom {
namespace {
constexpr double kOffsetBox = 0.05;  // s either side of the held clock offset (as the fit's strike box)
}  // namespace

InitialFit holdInitialState(const Model& model, const State& before, const Measurement& m, const InitialFit& held,
                            const InitialFitOptions& opt) {
  InitialFit f = held;
  f.ok = true;
  f.message.clear();
  // a held strike gives its state under this model; a given state is kept as it is
  if (!f.stateGiven) {
    f.state = before;
    applyStrike(model, f.strike, f.state, "held strike");
  }
  if (opt.timeOffset) f.timeOffset = *opt.timeOffset;
  const SampleSet ss = flattenSamples(m, before.ids);
  f.window = m.t1();
  if (ss.t.empty()) return f;
  // one simulation covers every offset of the box: the offset only shifts where it is sampled
  const Simulation shot = simulateStruck(model, f.state, f.ball, m.t1() - f.timeOffset + kOffsetBox + 0.05);
  f.evals = 1;
  const Residuals res = [&](const VecX& x, VecX& r) { positionResiduals(model, shot, ss, x[0], r); };
  if (opt.fitTimeOffset && !opt.timeOffset) {
    Box box{VecX::Constant(1, f.timeOffset - kOffsetBox), VecX::Constant(1, f.timeOffset + kOffsetBox)};
    LevenbergMarquardtOptions lo;
    const OptimizeResult o = levenbergMarquardt(res, VecX::Constant(1, f.timeOffset), box, lo);
    f.evals += o.evals;
    VecX r0, r1;
    res(VecX::Constant(1, f.timeOffset), r0);
    res(o.x, r1);
    if (r1.allFinite() && (!r0.allFinite() || r1.squaredNorm() < r0.squaredNorm())) f.timeOffset = o.x[0];
  }
  VecX r;
  res(VecX::Constant(1, f.timeOffset), r);
  f.rmse = r.allFinite() ? std::sqrt(r.squaredNorm() / double(ss.t.size())) : INFINITY;
  return f;
}

}  // namespace carom
