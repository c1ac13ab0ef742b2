// libFuzzer target: format detection and whichever reader it picks (carom/measure/formats.h).
#include "carom/measure/formats.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return carom::fuzz::guarded(data, size,
                              [](const std::string& text) { (void)carom::parseMeasurement(text, "fuzz.txt"); });
}
