#include "carom/core/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "carom/core/error.h"

namespace carom {
namespace fs = std::filesystem;
namespace {
std::string tempName(const std::string& path) {
  static std::random_device rd;
  return path + ".tmp-" + std::to_string(rd() % 1000000);
}

// the scratch-folder prefix of a target: ".NAME.tmp-" in the target's parent
std::string scratchPrefix(const fs::path& target) { return "." + target.filename().string() + ".tmp-"; }

// removes scratch folders of `target` whose process no longer runs (a run killed outright)
void removeStale(const fs::path& target) {
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = scratchPrefix(target);
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM)) continue;  // still running
    stale.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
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

StagedFolder::StagedFolder(const std::string& target) : target_(target) {
  // "out/report/" names the folder "report"
  while (target_.has_parent_path() && !target_.has_filename()) target_ = target_.parent_path();
  const std::string name = target_.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw InputError(target, "name a new folder for the output (not the current or a parent folder)");
  std::error_code ec;
  if (fs::exists(target_, ec) && !fs::is_directory(target_, ec))
    throw InputError(target, "exists and is not a folder");
  const fs::path parent = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
  if (!fs::is_directory(parent, ec)) {
    fs::create_directories(parent, ec);  // as the commands always did for their output folders
    if (!fs::is_directory(parent, ec))
      throw InputError(target, "cannot create the folder " + parent.string() + " it would go into");
  }
  removeStale(target_);
  std::random_device rd;
  for (int k = 0; k < 100; ++k) {
    char tag[32];
    std::snprintf(tag, sizeof tag, "%ld-%06x", long(::getpid()), unsigned(rd() & 0xffffff));
    const fs::path p = parent / (scratchPrefix(target_) + tag);
    if (fs::create_directory(p, ec)) {
      scratch_ = p;
      return;
    }
  }
  throw InputError(target, "cannot create a temporary folder next to it (" + ec.message() + ")");
}

StagedFolder::~StagedFolder() {
  if (committed_ || scratch_.empty()) return;
  std::error_code ec;
  fs::remove_all(scratch_, ec);
}

void StagedFolder::commit() {
  CAROM_DEMAND(!committed_);
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    if (!fs::is_directory(target_, ec)) throw InputError(target_.string(), "exists and is not a folder");
    fs::path old = scratch_;
    old += ".old";
    fs::rename(target_, old);
    fs::rename(scratch_, target_);
    fs::remove_all(old, ec);
  } else {
    fs::rename(scratch_, target_);
  }
  committed_ = true;
}

}  // namespace carom
