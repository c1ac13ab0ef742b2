#include "carom/core/atomic_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "carom/core/error.h"

namespace carom {
namespace {
std::string tempName(const std::string& path) {
  static std::random_device rd;
  return path + ".tmp-" + std::to_string(rd() % 1000000);
}
}  // namespace

void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = tempName(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary);
      if (!out) throw InputError(path, "cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw InputError(path, "write failed");
    }
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

void writeBytesAtomic(const std::string& path, const void* data, size_t size) {
  writeFileAtomic(
      path, [&](std::ostream& out) { out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size)); });
}

}  // namespace carom
