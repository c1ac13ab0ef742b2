// libFuzzer target: the kinovea measurement reader (carom/measure/formats.h).
#include "carom/measure/formats.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return carom::fuzz::guarded(data, size,
                              [](const std::string& text) { (void)carom::parseKinoveaCsv(text, "fuzz.txt"); });
}
