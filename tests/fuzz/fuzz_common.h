// Shared by the libFuzzer targets: bad input must end in carom::InputError, never in a crash,
// a leak, a hang or any other exception.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "carom/core/error.h"

namespace carom::fuzz {

// runs `f`; an InputError is the expected answer to bad input, anything else is a finding
template <class F>
int guarded(const uint8_t* data, size_t size, F&& f) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    f(text);
  } catch (const InputError&) {
    // a clear message for the user: fine
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unexpected exception (not an InputError): %s\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace carom::fuzz
