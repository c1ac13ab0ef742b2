// Comma-separated option values ("mu_cloth,M_R", "001,002"): the items, empty ones dropped.
#pragma once
#include <string>
#include <vector>

namespace carom::cli {

inline std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    size_t c = s.find(',', start);
    if (c == std::string::npos) c = s.size();
    if (c > start) out.push_back(s.substr(start, c - start));
    start = c + 1;
  }
  return out;
}

}  // namespace carom::cli
