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

}  // namespace carom
