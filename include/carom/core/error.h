// Error tiers: bad user input (InputError), broken invariants (CAROM_DEMAND / CAROM_ASSERT).
#pragma once
#include <stdexcept>
#include <string>

namespace carom {

// `s` with control bytes (a NUL, a line break, an escape) written as \xNN, so a message that
// quotes a hostile input stays one printable line.
inline std::string printableLine(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
      continue;
    }
    const char* hex = "0123456789abcdef";
    out += "\\x";
    out += hex[u >> 4];
    out += hex[u & 15];
  }
  return out;
}

// Bad user input: a scene, a CSV or a flag. `where` names the file and the line or JSON path.
// The message is one printable line (printableLine) whatever the input quoted in it.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& where, const std::string& what)
      : std::runtime_error(printableLine(where.empty() ? what : where + ": " + what)), where_(where) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// An internal invariant was broken: a bug in carom, not in the input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void demandFailed(const char* cond, const char* file, int line);

}  // namespace carom

#define CAROM_DEMAND(cond)                                         \
  do {                                                             \
    if (!(cond)) ::carom::demandFailed(#cond, __FILE__, __LINE__); \
  } while (0)
#ifdef NDEBUG
#define CAROM_ASSERT(cond) ((void)0)
#else
#define CAROM_ASSERT(cond) CAROM_DEMAND(cond)
#endif
