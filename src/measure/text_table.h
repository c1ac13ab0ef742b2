// Small text helpers shared by the measurement readers (private to src/measure).
#pragma once
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace carom::measure_detail {

inline std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b &&
         (s[a] == ' ' || s[a] == '\t' || s[a] == '\r' || s[a] == '\n' || s[a] == '"' || s[a] == '\xef' ||
          s[a] == '\xbb' || s[a] == '\xbf'))
    ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r' || s[b - 1] == '\n' || s[b - 1] == '"')) --b;
  return s.substr(a, b - a);
}

inline std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// lines without their end-of-line characters
// (a line ends at "\n", "\r\n" or a lone "\r": files pasted together from Unix, Windows and old
// Mac tools mix them)
inline std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  for (size_t k = 0; k <= text.size(); ++k) {
    if (k == text.size() || text[k] == '\n' || text[k] == '\r') {
      out.push_back(text.substr(start, k - start));
      if (k + 1 < text.size() && text[k] == '\r' && text[k + 1] == '\n') ++k;
      start = k + 1;
    }
  }
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

// fields of one line split at `delim` (double quotes protect delimiters), each trimmed
inline std::vector<std::string> splitFields(const std::string& line, char delim) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == delim && !quoted) out.push_back(trim(cur)), cur.clear();
    else cur += c;
  }
  out.push_back(trim(cur));
  return out;
}

// the most frequent of tab, semicolon, comma in a line (tab wins ties, then semicolon)
inline char guessDelimiter(const std::string& line) {
  int tabs = 0, semis = 0, commas = 0;
  for (char c : line) tabs += c == '\t', semis += c == ';', commas += c == ',';
  if (tabs >= semis && tabs >= commas && tabs > 0) return '\t';
  if (semis >= commas && semis > 0) return ';';
  return ',';
}

// a number cell: returns true and sets x; empty, "nan", "na", "-" give NaN (a gap) and true;
// anything else that does not parse gives false. `decimalComma` accepts "1,5".
inline bool parseCell(std::string s, double& x, bool decimalComma = false) {
  s = trim(s);
  const std::string l = lower(s);
  if (s.empty() || l == "nan" || l == "na" || l == "-" || l == "null") {
    x = NAN;
    return true;
  }
  if (decimalComma)
    for (char& c : s)
      if (c == ',') c = '.';
  char* end = nullptr;
  x = std::strtod(s.c_str(), &end);
  if (end == s.c_str()) return false;
  while (*end == ' ') ++end;
  return *end == '\0';
}

inline bool isNumber(const std::string& s, bool decimalComma = false) {
  double x;
  return !trim(s).empty() && parseCell(s, x, decimalComma) && std::isfinite(x);
}

}  // namespace carom::measure_detail
