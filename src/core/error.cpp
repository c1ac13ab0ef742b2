#include "carom/core/error.h"

#include <string>

namespace carom {
void demandFailed(const char* cond, const char* file, int line) {
  throw InternalError(std::string("internal error: ") + cond + " failed at " + file + ":" + std::to_string(line));
}
}  // namespace carom
