// libFuzzer target: pixel tracks mapped through the homography of the four nose corners
// (carom/measure/formats.h); the corners come from the file's "# corners_px:" line, so a
// degenerate or non-finite homography is part of the input.
#include "carom/measure/formats.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return carom::fuzz::guarded(
      data, size, [](const std::string& text) { (void)carom::parsePixelCsv(text, "fuzz.csv", carom::ReadOptions{}); });
}
