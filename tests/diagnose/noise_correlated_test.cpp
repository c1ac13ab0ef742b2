// A tracker's time-correlated error read on quiet windows (noise.h, CorrelatedError), against the
// error put into the data: an AR(1) error of known size and correlation time on straight rolling
// paths (a quadratic in t, Han Eq. 7-8), and white noise alone.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "carom/diagnose/fit.h"
#include "carom/diagnose/noise.h"

using namespace carom;

namespace {
// three balls each rolling to rest in windows of `len` s (a fresh straight run each window),
// sampled at `fps`, white noise of `white` per axis, an AR(1) error (`arSd` per axis, `tau`) and
// positions rounded to 1 mm; returns the measurement and fills the quiet windows
Measurement rollingTracks(double fps, double white, double arSd, double tau, std::uint64_t seed,
                          std::vector<QuietWindow>& quiet, int windows = 8, double len = 1.5) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<RawSample> rows;
  const double dt = 1.0 / fps, phi = std::exp(-dt / tau);
  const char* ids[] = {"white", "yellow", "red"};
  for (size_t b = 0; b < 3; ++b) {
    double ex = arSd * g(rng), ey = arSd * g(rng);
    for (int w = 0; w < windows; ++w) {
      const double t0 = w * len;
      // a run: position, speed and direction of its own, decelerating like a rolling ball
      const double x0 = 0.4 + 0.2 * double(b), y0 = 0.3 + 0.05 * w, v = 0.4 + 0.1 * double(w % 3), a = 0.05;
      const double c = std::cos(0.3 * w + double(b)), s = std::sin(0.3 * w + double(b));
      for (double t = 0.0; t < len - 0.5 * dt; t += dt) {
        ex = phi * ex + std::sqrt(1.0 - phi * phi) * arSd * g(rng);
        ey = phi * ey + std::sqrt(1.0 - phi * phi) * arSd * g(rng);
        const double d = v * t - 0.5 * a * t * t;
        RawSample r;
        r.t = t0 + t;
        r.ball = ids[b];
        r.x = std::round((x0 + c * d + ex + white * g(rng)) * 1e3) / 1e3;
        r.y = std::round((y0 + s * d + ey + white * g(rng)) * 1e3) / 1e3;
        rows.push_back(r);
      }
    }
  }
  Measurement m = buildMeasurement(rows, "test", "carom");
  quiet.clear();
  for (size_t k = 0; k < m.tracks.size(); ++k)
    for (int w = 0; w < windows; ++w) quiet.push_back({k, w * len + 0.01, (w + 1) * len - 0.03});
  return m;
}
}  // namespace

TEST_CASE("correlated tracking error: found on quiet windows with its size and correlation time",
          "[diagnose][noise]") {
  for (const std::uint64_t seed : {1u, 2u}) {
    std::vector<QuietWindow> quiet;
    const Measurement m = rollingTracks(50.0, 0.35e-3, 1.5e-3, 0.3, seed, quiet);
    const CorrelatedError ce = estimateCorrelatedError(m, quiet);
    INFO("seed " << seed << ": sd " << ce.sd * 1e3 << " mm, tau " << ce.tau << " s, white " << ce.whiteSd * 1e3
                 << " mm, gain " << ce.logLikelihood);
    REQUIRE(ce.found);
    CHECK(ce.sd == Approx(1.5e-3).epsilon(0.3));
    CHECK(ce.tau > 0.15);
    CHECK(ce.tau < 0.6);
    CHECK(ce.step == Approx(0.02).epsilon(1e-6));
    // the floor a right model leaves: the white part and both axes of the correlated one
    const NoiseEstimate white = estimateNoise(m);
    CHECK(ce.floorRms(white) == Approx(std::sqrt(white.rms * white.rms + 2.0 * ce.sd * ce.sd)));
    CHECK(ce.floorRms(white) > 1.5 * white.rms);  // the five-sample windows do not see it
  }
}

TEST_CASE("correlated tracking error: none on white noise, and the floor stays the white one",
          "[diagnose][noise]") {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    for (const double fps : {50.0, 120.0}) {
      std::vector<QuietWindow> quiet;
      const Measurement m = rollingTracks(fps, 0.7e-3, 0.0, 0.3, seed, quiet);
      const CorrelatedError ce = estimateCorrelatedError(m, quiet);
      INFO("seed " << seed << ", " << fps << " fps: gain " << ce.logLikelihood);
      CHECK_FALSE(ce.found);
      CHECK(ce.sd == 0.0);
      const NoiseEstimate white = estimateNoise(m);
      CHECK(ce.floorRms(white) == white.rms);
      CHECK(ce.correlationSamples() == 1.0);
    }
  }
}

TEST_CASE("correlated tracking error: the residuals it correlates count as fewer", "[diagnose][noise]") {
  // all of the variance correlated: the integrated autocorrelation time of an AR(1) sequence,
  // (1 + phi) / (1 - phi)
  CorrelatedError ce;
  ce.found = true;
  ce.sd = 1e-3;
  ce.whiteSd = 0.0;
  ce.tau = 0.3;
  ce.step = 0.02;
  const double phi = std::exp(-0.02 / 0.3);
  CHECK(ce.correlationSamples() == Approx((1.0 + phi) / (1.0 - phi)));
  // half of it: 1 + 2 (1/2) phi / (1 - phi)
  ce.whiteSd = 1e-3;
  CHECK(ce.correlationSamples() == Approx(1.0 + phi / (1.0 - phi)));
  // the evidence: N / that, where it is fewer than the residuals' own lag-1 count
  FitResult fit, ref;
  fit.residuals = ref.residuals = 3000;
  fit.rho = ref.rho = 0.0;
  fit.rss = 0.9, ref.rss = 1.0;
  fit.dof = 6, ref.dof = 5;
  const double n = 3000.0 / ce.correlationSamples();
  CHECK(fit.effectiveResiduals(ce.correlationSamples()) == Approx(n));
  CHECK(deltaBicEffective(fit, ref, ce.correlationSamples()) == Approx(n * std::log(0.9) + std::log(n)));
  // white noise leaves the count as it was
  CHECK(deltaBicEffective(fit, ref) == Approx(3000.0 * std::log(0.9) + std::log(3000.0)));
  CHECK(fit.effectiveResiduals(1.0) == fit.effectiveResiduals());
}
