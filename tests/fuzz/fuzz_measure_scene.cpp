// libFuzzer target: a measurement as a comparison takes it in (carom/measure/formats.h,
// track.h): any format, thinned to 1 ms, checked against a three-ball scene. Besides the reader
// fuzzed alone, this reaches what only whole files show: huge or duplicate times, lines ending
// in CR, LF or both, NaN, inf and 1e300 cells, a ball of the scene missing, a dense track.
// Whatever the bytes, the result must be an InputError or a measurement whose tracks are
// sorted, finite, within the span limit and at least 1 ms apart after thinning.
#include <cmath>

#include "carom/measure/formats.h"
#include "carom/measure/track.h"
#include "carom/physics/model.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return carom::fuzz::guarded(data, size, [](const std::string& text) {
    static const carom::Model model = [] {
      carom::Model md;
      md.table = carom::tablePreset("han2005");
      md.ball = carom::ballPreset("han2005");
      md.params = carom::physicsPreset("han2005");
      return md;
    }();
    carom::Measurement m = carom::parseMeasurement(text, "fuzz.csv");
    carom::checkAgainstScene(m, model, {"white", "yellow", "red"});
    for (const carom::Track& tr : m.tracks) {
      for (size_t i = 0; i < tr.samples.size(); ++i) {
        const carom::TrackSample& s = tr.samples[i];
        if (!std::isfinite(s.t) || !std::isfinite(s.p.x()) || !std::isfinite(s.p.y())) std::abort();
        if (i > 0 && i + 1 < tr.samples.size() && s.t - tr.samples[i - 1].t < 1e-3 - 1e-9) std::abort();
        if (i > 0 && s.t <= tr.samples[i - 1].t) std::abort();
      }
      if (!tr.empty() && tr.t1() - tr.t0() > carom::kMaxMeasurementSpan) std::abort();
    }
  });
}
