#include "carom/core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <thread>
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

// the temporaries and hooks an interrupt handles; one lock guards them and every rename into
// place. Never destroyed: an interrupt may arrive while static objects are torn down.
struct Registry {
  std::mutex m;
  std::map<unsigned long, fs::path> paths;
  std::map<unsigned long, std::function<void()>> hooks;
  unsigned long next = 1;
};
Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}
unsigned long addPathLocked(const fs::path& p) {
  Registry& r = registry();
  r.paths[r.next] = p;
  return r.next++;
}

// the signal handler's only work: wake the cleanup thread (write is async-signal-safe)
int wakeFds[2] = {-1, -1};
extern "C" void onInterrupt(int sig) {
  const int saved = errno;
  const unsigned char c = static_cast<unsigned char>(sig);
  [[maybe_unused]] const ssize_t n = ::write(wakeFds[1], &c, 1);
  errno = saved;
}

// waits for an interrupt, runs the hooks, removes the temporaries, ends the process by the signal
void cleanupThread() {
  unsigned char sig = 0;
  for (;;) {
    const ssize_t n = ::read(wakeFds[0], &sig, 1);
    if (n == 1) break;
    if (n < 0 && errno == EINTR) continue;
    return;
  }
  Registry& r = registry();
  r.m.lock();  // kept to the end: nothing registers, renames or commits after this point
  for (auto& [id, hook] : r.hooks) {
    try {
      hook();
    } catch (...) {
    }
  }
  for (const auto& [id, p] : r.paths) {
    // renamed first: a worker still writing by the old path can no longer add a file to it
    std::error_code ec;
    fs::path gone = p;
    gone += ".gone";
    fs::rename(p, gone, ec);
    const fs::path& q = ec ? p : gone;
    for (int k = 0; k < 20 && fs::symlink_status(q, ec).type() != fs::file_type::not_found; ++k) {
      fs::remove_all(q, ec);
      if (ec) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);  // ends the process as the signal would have
  std::_Exit(128 + sig);
}
}  // namespace

void removeTemporariesOnSignal() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (::pipe2(wakeFds, O_CLOEXEC) != 0) return;  // no cleanup, but the program still runs
    std::thread(cleanupThread).detach();
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction sa = {};
      struct sigaction old = {};
      ::sigaction(sig, nullptr, &old);
      if (old.sa_handler == SIG_IGN) continue;  // ignored by whoever started us (nohup, a background job)
      sa.sa_handler = onInterrupt;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = SA_RESTART;
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

TemporaryPath::TemporaryPath(fs::path p) : path_(std::move(p)) {
  std::lock_guard<std::mutex> lock(registry().m);
  id_ = addPathLocked(path_);
}

TemporaryPath::~TemporaryPath() { release(); }

void TemporaryPath::release() {
  if (!id_) return;
  std::lock_guard<std::mutex> lock(registry().m);
  registry().paths.erase(id_);
  id_ = 0;
}

void TemporaryPath::renameTo(const fs::path& target, std::error_code& ec) {
  std::lock_guard<std::mutex> lock(registry().m);
  fs::rename(path_, target, ec);
  if (!ec) registry().paths.erase(id_), id_ = 0;
}

InterruptHook::InterruptHook(std::function<void()> action) {
  std::lock_guard<std::mutex> lock(registry().m);
  Registry& r = registry();
  id_ = r.next++;
  r.hooks[id_] = std::move(action);
}

InterruptHook::~InterruptHook() {
  std::lock_guard<std::mutex> lock(registry().m);
  registry().hooks.erase(id_);
}

void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  TemporaryPath tmp(tempName(path));
  try {
    {
      std::ofstream out;
      {
        // created under the registry's lock: an interrupt removes it, or comes after
        std::lock_guard<std::mutex> lock(registry().m);
        out.open(tmp.path(), std::ios::binary);
      }
      if (!out) throw InputError(path, "cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw InputError(path, "write failed");
    }
    std::error_code ec;
    tmp.renameTo(path, ec);
    if (ec) throw fs::filesystem_error("cannot rename", tmp.path(), path, ec);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp.path(), ec);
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
    // made and registered as one step: an interrupt never misses it
    std::lock_guard<std::mutex> lock(registry().m);
    if (fs::create_directory(p, ec)) {
      scratch_ = p;
      id_ = addPathLocked(p);
      return;
    }
  }
  throw InputError(target, "cannot create a temporary folder next to it (" + ec.message() + ")");
}

StagedFolder::~StagedFolder() {
  if (committed_ || scratch_.empty()) return;
  std::error_code ec;
  fs::remove_all(scratch_, ec);
  std::lock_guard<std::mutex> lock(registry().m);
  registry().paths.erase(id_);
}

void StagedFolder::commit() {
  CAROM_DEMAND(!committed_);
  std::error_code ec;
  fs::path old;
  {
    // the earlier result aside and the new one in place, as one step for an interrupt
    std::lock_guard<std::mutex> lock(registry().m);
    if (fs::exists(target_, ec)) {
      if (!fs::is_directory(target_, ec)) throw InputError(target_.string(), "exists and is not a folder");
      old = scratch_;
      old += ".old";
      fs::rename(target_, old);
      fs::rename(scratch_, target_);
    } else {
      fs::rename(scratch_, target_);
    }
    registry().paths.erase(id_);
    if (!old.empty()) id_ = addPathLocked(old);
    committed_ = true;
  }
  if (!old.empty()) {
    fs::remove_all(old, ec);
    std::lock_guard<std::mutex> lock(registry().m);
    registry().paths.erase(id_);
  }
}

}  // namespace carom
