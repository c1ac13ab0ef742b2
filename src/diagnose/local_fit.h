// A local fit of a track: p(tau) = p + v tau + a tau^2 / 2 (tau = t - tRef) by least squares over
// the samples of a time span, with a Gaussian prior on the acceleration (mean aPrior, standard
// deviation aSigma per component; infinite: free, 0: held at aPrior). Between contacts the cloth
// gives a ball a constant acceleration (Han Eq. 6-8), so the quadratic is the true shape of a
// free run until the slide turns into roll; the prior keeps a short stretch of track from
// trading velocity for acceleration. Uncertainties are the posterior's, with the per-axis
// position noise `sigma`.
#pragma once
#include <vector>

#include "carom/core/vec.h"
#include "carom/measure/track.h"

namespace carom {

struct LocalFit {
  bool ok = false;
  Vec2 p = Vec2::Zero(), v = Vec2::Zero(), a = Vec2::Zero();  // at tRef: m, m/s, m/s^2
  double sigmaP = 0.0, sigmaV = 0.0, sigmaA = 0.0;            // 1-sigma per component
  int n = 0;                                                  // samples used
  double rms = 0.0;                                           // RMS residual per component, m
  // fitContactSide: 1-sigma of p per table axis (x, y), m, with the searched slides marginalised
  Vec2 pSigma = Vec2::Zero();
};


// Samples with t in [t0, t1] for which `keep` (if given) is true.
LocalFit fitLocal(const Track& tr, double t0, double t1, double tRef, double sigma, const Vec2& aPrior, double aSigma,
                  bool (*keep)(const TrackSample&, const void*) = nullptr, const void* ctx = nullptr);

// The same over explicit samples.
LocalFit fitLocal(const std::vector<TrackSample>& s, double tRef, double sigma, const Vec2& aPrior, double aSigma);

}  // namespace carom

namespace carom {

// A fit of one side of a contact with the cloth's deceleration in it: before the contact
// (`after` false) the ball may roll up to it and have slid before some time; after it (`after`
// true) it slides from the contact until some time and rolls on. Sliding pulls at a constant
// |a| = slideDecel (times 0.6, 1, 1.6, 2 or 2.4, for a cloth the model may have wrong: real cloth
// is 1.8-2.3 times the han2005 preset) in a direction
// the fit chooses; rolling at rollDecel against the motion. Over a grid of directions and switch
// times (every sample time, or none), p(tau) = p + v tau + (that acceleration integrated twice)
// is linear in p and v; the best by least squares wins, a slide other than the model's (scale 1) only when it lowers the residual sum of squares by more than scalePenalty sigma^2 (per
// axis noise sigma). tRef is the contact time. `anchor` (optional): where the centre was at tRef
// (on the contact line), held with 1-sigma anchorSigma (m) on each table axis (a cushion's normal
// is one of them: its coordinate is known from the table, the other from the data): the two
// sides of a contact meet there, which keeps a short or sliding side from trading its velocity
// for the slide.
LocalFit fitContactSide(const std::vector<TrackSample>& s, double tRef, double sigma, double slideDecel,
                        double rollDecel, bool after, double scalePenalty, const Vec2* anchor = nullptr,
                        const Vec2& anchorSigma = Vec2::Zero(), double fixedScale = 0.0);
// (fixedScale > 0: the slide pulls at that multiple of slideDecel only, no choice)

}  // namespace carom
