// The noise floor of a measurement, estimated from the data alone.
//
// Between events a ball's centre moves with constant acceleration (Han Eq. 6-8), so a quadratic
// in t through five consecutive samples fits the true path exactly and its residual at the
// centre sample is pure measurement noise: Var(r) = sigma^2 (1 - h), h the hat value of that
// sample. Windows that straddle an impact have large residuals; the median (read through the
// median of chi^2(1), 0.455) ignores them as long as fewer than half the windows do. Windows
// longer than maxWindow seconds (sparse or dropped samples) are skipped, and so are windows with a
// gap (steps differing by more than a factor 1.5): a tracker that keeps a row only when the ball
// moved far enough keeps, where a ball is slow, the rows its noise carried far, and their
// residuals overstate the noise.
//
// Positions rounded to a grid (trackers often give whole millimetres) make most of those
// residuals exactly zero on smooth motion, and the median then says there is no noise at all.
// When every coordinate lies on a grid of spacing q, the rounding alone leaves a uniform error
// of variance q^2 / 12 per axis, so sigma is at least q / sqrt(12) (2-D RMS q / sqrt(6): 0.41 mm
// for whole millimetres). On such a grid the residuals are discrete and their median moves in
// steps, so there the variance is the mean of the standardised squares within three sigmas
// (the windows on an impact left out; sigma from the median, then from that mean, three times,
// corrected for the Gaussian variance beyond three sigmas).
#pragma once
#include <vector>

#include "carom/measure/track.h"

namespace carom {

struct NoiseEstimate {
  double sigma = 0.0;  // per-axis standard deviation of the position noise, m
  double rms = 0.0;    // RMS of the 2-D position error that noise alone gives: sqrt(2) sigma, m
  int windows = 0;     // residuals it rests on (0: not enough data, sigma = 0)
  double grid = 0.0;   // spacing of the grid every coordinate lies on, m (0: none found)
};

// The spacing of a grid every coordinate of the measurement lies on (rounded positions), or 0.
double positionGrid(const Measurement& m);

NoiseEstimate estimateNoise(const Track& track, double maxWindow = 0.25);
// pooled over every track
NoiseEstimate estimateNoise(const Measurement& m, double maxWindow = 0.25);

// A tracker's time-correlated error beside the white noise (docs/diagnosis.md, "The noise floor
// of correlated tracking error"). Camera trackers leave an error that wanders slowly (a blob's
// centroid drifting with the light, a lens model off by a little): per ball and axis it is read
// as an AR(1) (Ornstein-Uhlenbeck) error of standard deviation `sd` and correlation time `tau`,
// on top of white noise. The five-sample windows of estimateNoise cannot see it (a quadratic
// through 0.1 s absorbs it), but a model that is right leaves it in its residuals.
//
// Estimated on quiet windows: stretches where a ball's centre moves with constant acceleration
// (rolling, or at rest: Han Eq. 7-8), so a quadratic in t per axis fits the true path exactly.
// On each window the residuals' contrasts orthogonal to the quadratic (Q^T y, Q an orthonormal
// basis of the complement of [1 t t^2]) have covariance s^2 Q^T ((1 - lambda) I + lambda R) Q with
// R_ij = exp(-|t_i - t_j| / tau); their restricted (REML) likelihood is maximised over a grid of
// tau and lambda, s^2 in closed form. The correlated part counts only when the likelihood ratio
// against white noise alone passes FoundLogLikelihood and it adds at least a sixth of the white
// variance. Windows whose residual RMS is far above the median window's (an event the quiet
// window should not hold) are left out. Failure modes: windows too short against tau see only
// part of the error (tau is then a lower bound); a missing effect that bends a rolling path
// (air drag) is partly read as correlated error.
struct QuietWindow {
  size_t track = 0;          // index into Measurement::tracks
  double t0 = 0.0, t1 = 0.0;  // measurement clock, s
};

struct CorrelatedError {
  bool found = false;      // the correlated part passes the tests above (else sd = 0)
  double sd = 0.0;         // per-axis standard deviation of the correlated error, m
  double tau = 0.0;        // its correlation time, s
  double whiteSd = 0.0;    // per-axis standard deviation of the white part on the windows, m
  double step = 0.0;       // median time between a track's samples, s
  int windows = 0;         // quiet windows used
  int samples = 0;         // their samples (per axis)
  double logLikelihood = 0.0;  // REML log-likelihood gain over white noise alone
  // 2-D RMS of the error a right model leaves: sqrt(white.rms^2 + 2 sd^2) (white.rms when not found)
  double floorRms(const NoiseEstimate& white) const;
  // the integrated autocorrelation time of the error at the sampling step, in samples:
  // 1 + 2 lambda phi / (1 - phi), phi = exp(-step / tau), lambda the correlated share of the
  // variance (1 when not found): N residuals hold N / this independent numbers
  double correlationSamples() const;
};

// The correlated error on the given quiet windows (each at least `minWindow` seconds with 8
// samples; longer ones are cut into pieces of at most `maxWindow` seconds).
CorrelatedError estimateCorrelatedError(const Measurement& m, const std::vector<QuietWindow>& windows,
                                        double minWindow = 0.3, double maxWindow = 2.0);

}  // namespace carom
