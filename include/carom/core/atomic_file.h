// Writing output files safely: write to a temporary name in the same folder, then rename.
#pragma once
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

}  // namespace carom
