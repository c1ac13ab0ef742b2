// The pieces every JSON file of the diagnosis writes the same way (report.json, fit.json,
// summary.json, physics.json): numbers that may be missing, and the file written whole.
#pragma once
#include <cmath>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "carom/core/atomic_file.h"

namespace carom {

// A number, or null where it is not finite (JSON has no NaN or infinity).
inline nlohmann::json jsonNumber(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// Writes j to `path` indented by 2 with a final newline, under a temporary name renamed when
// complete (core/atomic_file.h).
inline void writeJsonFile(const std::string& path, const nlohmann::json& j) {
  writeFileAtomic(path, [&](std::ostream& o) { o << j.dump(2) << "\n"; });
}

}  // namespace carom
