// libFuzzer target: the formula motion effect (carom/physics/formula.h). The input is split at
// newlines into up to five expressions: force x, force y, then torque x, y, z; the effect has one
// parameter "k". A formula that compiles is then evaluated on a few ball states.
#include <vector>

#include "carom/physics/formula.h"
#include "carom/physics/state.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return carom::fuzz::guarded(data, size, [](const std::string& text) {
    std::vector<std::string> lines;
    size_t start = 0;
    while (lines.size() < 5) {
      const size_t nl = text.find('\n', start);
      lines.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
      if (nl == std::string::npos) break;
      start = nl + 1;
    }
    carom::FormulaSpec spec;
    spec.force.assign(lines.begin(), lines.begin() + std::min<size_t>(2, lines.size()));
    if (lines.size() >= 5) spec.torque.assign(lines.begin() + 2, lines.end());
    spec.paramNames = {"k"};
    spec.paramValues = {0.5};
    spec.bounds = {{-1.0, 1.0}};
    carom::ActiveLaw law = carom::makeFormulaLaw(spec, "fuzz.json: physics.effects[0]");
    carom::BallState b;
    const double k = 0.5;
    for (int i = 0; i < 3; ++i) {
      b.p = carom::Vec2(0.5 * i, 0.3);
      b.v = carom::Vec2(i - 1.0, 0.25 * i);
      b.w = carom::Vec3(3.0 * i, -2.0, 40.0 * (i - 1));
      b.phase = i == 0 ? carom::Phase::Sliding : i == 1 ? carom::Phase::Rolling : carom::Phase::Stationary;
      carom::BallView view{b, 0.21, 0.03075, 9.81, 0.1 * i};
      (void)law.law->motion(view, &k, law.data.get());
    }
  });
}
