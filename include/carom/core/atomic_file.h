// Writing output files and folders safely: write under a temporary name next to the target,
// then rename, so a run that fails or is killed never leaves a half-written result in place.
#pragma once
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace carom {

// Calls `write` with a stream on `path`.tmp-XXXX and renames it to `path` when `write`
// returns normally. On an exception the temporary file is removed and the exception passes on,
// so no half-written file is ever left at `path`.
void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write);

// Same for binary data already in memory.
void writeBytesAtomic(const std::string& path, const void* data, size_t size);

// An output folder built under a temporary name and moved into place when complete.
//
// The constructor checks that `target` is not a file and creates its parent folders when
// missing (InputError naming the target when it cannot), removes what killed runs left (scratch folders of
// this target whose process is gone), and creates a fresh scratch folder next to the target:
// `.NAME.tmp-PID-XXXX`. Everything is written into path(); commit() then replaces an earlier
// `target` folder whole (the old one is renamed aside, then removed) or renames the scratch
// folder to `target`. Without commit() (an exception, an early return) the destructor removes
// the scratch folder, so the target is either the earlier result or the complete new one.
// A process killed outright (SIGKILL, out of memory) leaves only the hidden scratch folder,
// which the next run into the same target removes.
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
  bool committed_ = false;
};

}  // namespace carom
