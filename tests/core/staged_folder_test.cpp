// Output folders built under a scratch name (carom/core/atomic_file.h): the target is either the
// earlier result or the complete new one, never half of either, and what killed runs left is
// cleared by the next run.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "fixtures.h"

using namespace carom;
namespace fs = std::filesystem;

namespace {
size_t entries(const fs::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}
}  // namespace

TEST_CASE("a staged folder appears whole at commit and replaces an earlier one", "[core]") {
  const fs::path dir = test::tempDir("staged_commit");
  const fs::path target = dir / "report";
  {
    StagedFolder f(target.string());
    std::ofstream(f.path() / "a.txt") << "first";
    CHECK(!fs::exists(target));  // nothing at the target while it is written
    f.commit();
  }
  CHECK(fs::exists(target / "a.txt"));
  {
    StagedFolder f((target.string() + "/"));  // a trailing slash names the same folder
    std::ofstream(f.path() / "b.txt") << "second";
    f.commit();
  }
  CHECK(fs::exists(target / "b.txt"));
  CHECK(!fs::exists(target / "a.txt"));  // the earlier result is replaced whole
  CHECK(entries(dir) == 1);              // no scratch or old folder left beside it
}

TEST_CASE("a staged folder not committed leaves nothing, and a dead run's scratch is cleared", "[core]") {
  const fs::path dir = test::tempDir("staged_abort");
  const fs::path target = dir / "out";
  try {
    StagedFolder f(target.string());
    std::ofstream(f.path() / "half.txt") << "half";
    throw std::runtime_error("the run died");
  } catch (const std::runtime_error&) {
  }
  CHECK(entries(dir) == 0);
  // a scratch folder of a process that no longer runs (pid 999999999 cannot exist) goes
  fs::create_directories(dir / ".out.tmp-999999999-abcdef" / "frames");
  fs::create_directories(dir / ".other.tmp-999999999-abcdef");  // another target's: kept
  {
    StagedFolder f(target.string());
    CHECK(!fs::exists(dir / ".out.tmp-999999999-abcdef"));
    CHECK(fs::exists(dir / ".other.tmp-999999999-abcdef"));
  }
}

TEST_CASE("a staged folder refuses a file, a parent that is a file and the current folder", "[core]") {
  const fs::path dir = test::tempDir("staged_bad");
  std::ofstream(dir / "file") << "x";
  CHECK_THROWS_AS(StagedFolder((dir / "file").string()), InputError);
  CHECK_THROWS_AS(StagedFolder((dir / "file" / "out").string()), InputError);
  {
    StagedFolder f((dir / "new" / "parents" / "out").string());  // missing parents are made
    f.commit();
  }
  CHECK(fs::is_directory(dir / "new" / "parents" / "out"));
  CHECK_THROWS_AS(StagedFolder("."), InputError);
  CHECK_THROWS_AS(StagedFolder(".."), InputError);
}
