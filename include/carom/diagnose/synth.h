// Synthetic measurements: a simulated shot seen through a tracker, with laws switched on that
// the analysis is not told about (hidden effects), position noise, a frame rate and dropped
// frames. The test suite and users make data with it to check that diagnosis finds what was
// hidden.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "carom/measure/track.h"
#include "carom/physics/evolve.h"
#include "carom/physics/model.h"

namespace carom {

struct SynthOptions {
  double noise = 0.0;       // RMS of the 2-D position error, m (each axis: noise / sqrt 2)
  double fps = 120.0;       // frame rate, 1/s
  double drop = 0.0;        // probability that a ball's position is missing in a frame
  std::uint64_t seed = 1;   // seed of the noise and the drops
  double strikeTime = 0.0;  // measurement time of the strike, s (the clock the file uses)
  double before = 0.0;      // seconds of frames before the strike (balls at rest)
  double after = 0.3;       // seconds of frames after the last ball stops
  double round = 0.0;       // m: positions rounded to this grid (0: off)
  double minMove = 0.0;     // m: a row kept only when the ball moved at least this far since its
                            // last kept row; each ball's first and last rows are always kept (0: off)
  // A tracker's time-correlated error: per ball and axis an autoregressive (AR(1)) error of this
  // standard deviation (m, per axis) and correlation time (s), e_k = phi e_(k-1) + sqrt(1 - phi^2)
  // arSd z_k with phi = exp(-dt / arTau), added to the white noise before rounding (0: off). It
  // has its own generator, so turning it on leaves the white noise and the drops as they were.
  double arSd = 0.0;
  double arTau = 0.3;
};

// A hidden change to the model: a law turned on with parameter values, or a baseline
// parameter set to a value.
struct HiddenEffect {
  std::string law;                                     // registered law, or "" for a parameter
  std::vector<std::pair<std::string, double>> params;  // name = value
};

// Parses "NAME[:p=v[,q=w...]]" (a registered law with parameter values) or "PARAM=value" (a
// baseline parameter, e.g. e_ball=0.85). Throws InputError naming `what` on a bad spec.
HiddenEffect parseHiddenEffect(const std::string& spec, const std::string& what = "--effect");

// Applies the effects to a model (turning laws on, setting parameters). Throws InputError for an
// unknown law or parameter (with the closest valid name).
void applyHiddenEffects(Model& model, const std::vector<HiddenEffect>& effects, const std::string& what = "--effect");

// Samples `shot` at the frame rate and adds noise and drops. Frames run from
// strikeTime - before to strikeTime + restTime + after on the measurement clock. Like a tracker
// that reports a ball only when it moved, `round` then puts each noisy position on a grid and
// `minMove` thins each ball's rows (measured on the rounded positions, from its last kept row).
Measurement synthesize(const Model& model, const Simulation& shot, const SynthOptions& opt);

}  // namespace carom
