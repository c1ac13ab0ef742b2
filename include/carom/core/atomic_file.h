// Writing output files and folders safely: write under a temporary name next to the target,
// then rename, so a run that fails, is interrupted or is killed never leaves a half-written
// result in place.
//
// Interrupts. Every temporary (writeFileAtomic's file, StagedFolder's folder, a TemporaryPath)
// is registered while it exists. After removeTemporariesOnSignal() (the command line calls it
// first), SIGINT, SIGTERM and SIGHUP remove every registered temporary and then end the process
// by that signal, as it would have ended without the handler (exit status 128 + signal in a
// shell). The handler only wakes a thread that does the work, so any file system call is safe
// there. A rename into place and the registry are guarded by one lock that the cleanup takes
// and keeps, so an interrupt sees a temporary either before its rename (removed) or after it
// (the complete result): never a half. SIGKILL cannot be caught: a killed run leaves only
// hidden temporaries, which the next StagedFolder into the same target removes.
#pragma once
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <system_error>

namespace carom {

// Calls `write` with a stream on `path`.tmp-XXXX and renames it to `path` when `write`
// returns normally. On an exception the temporary file is removed and the exception passes on,
// so no half-written file is ever left at `path`.
void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write);

// Same for binary data already in memory.
void writeBytesAtomic(const std::string& path, const void* data, size_t size);

// Installs the interrupt cleanup described above (once per process; later calls do nothing).
void removeTemporariesOnSignal();

// A temporary path (a file, or a folder removed with its contents) registered for removal on an
// interrupt for as long as this object holds it. The destructor only unregisters: removing the
// temporary on an error stays the owner's job.
class TemporaryPath {
 public:
  explicit TemporaryPath(std::filesystem::path p);
  ~TemporaryPath();
  TemporaryPath(const TemporaryPath&) = delete;
  TemporaryPath& operator=(const TemporaryPath&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // renames the temporary to `target` (as std::filesystem::rename) and unregisters it, as one
  // step with respect to an interrupt
  void renameTo(const std::filesystem::path& target, std::error_code& ec);
  void release();  // unregisters without renaming (the temporary is gone or has been kept)

 private:
  std::filesystem::path path_;
  unsigned long id_ = 0;
};

// Runs `action` when an interrupt arrives, before the temporaries are removed (e.g. to stop a
// child process that writes into one), for as long as this object lives.
class InterruptHook {
 public:
  explicit InterruptHook(std::function<void()> action);
  ~InterruptHook();
  InterruptHook(const InterruptHook&) = delete;
  InterruptHook& operator=(const InterruptHook&) = delete;

 private:
  unsigned long id_ = 0;
};

// An output folder built under a temporary name and moved into place when complete.
//
// The constructor checks that `target` is not a file and creates its parent folders when
// missing (InputError naming the target when it cannot), removes what killed runs left (scratch folders of
// this target whose process is gone), and creates a fresh scratch folder next to the target:
// `.NAME.tmp-PID-XXXX`. Everything is written into path(); commit() then replaces an earlier
// `target` folder whole (the old one is renamed aside, then removed) or renames the scratch
// folder to `target`. Without commit() (an exception, an early return) the destructor removes
// the scratch folder, so the target is either the earlier result or the complete new one.
// An interrupt removes the scratch folder (see above); a process killed outright (SIGKILL, out
// of memory) leaves only the hidden scratch folder, which the next run into the same target
// removes.
class StagedFolder {
 public:
  explicit StagedFolder(const std::string& target);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& path() const { return scratch_; }  // where to write
  std::string str() const { return scratch_.string(); }
  const std::filesystem::path& target() const { return target_; }
  void commit();  // moves the folder into place; at most once

 private:
  std::filesystem::path target_, scratch_;
  unsigned long id_ = 0;  // the scratch folder's registration
  bool committed_ = false;
};

}  // namespace carom
