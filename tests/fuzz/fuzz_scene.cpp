// libFuzzer target: the scene reader (carom/io/scene_json.h), then the strike it describes.
#include "carom/io/scene_json.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return carom::fuzz::guarded(data, size, [](const std::string& text) {
    carom::Scene sc = carom::parseScene(text, "fuzz.json");
    (void)sc.struck();
  });
}
