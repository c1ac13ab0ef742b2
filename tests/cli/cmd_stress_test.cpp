// carom stress --save-failures: the failing cases' folder is staged like every output folder
// (atomic_file.h): it appears whole at the end, replaces an earlier one whole, leaves no scratch
// folder, and is not made when nothing failed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli/cli_helpers.h"
#include "fixtures.h"

namespace fs = std::filesystem;
using namespace carom;

namespace {
size_t count(const fs::path& dir, const std::string& ending) {
  size_t k = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    k += n.size() >= ending.size() && n.compare(n.size() - ending.size(), ending.size(), ending) == 0;
  }
  return k;
}

size_t lines(const std::string& text, const std::string& start) {
  size_t k = 0;
  for (size_t p = 0; p != std::string::npos && p < text.size(); p = text.find('\n', p), p = p == std::string::npos ? p : p + 1)
    k += text.compare(p, start.size(), start) == 0;
  return k;
}
}  // namespace

TEST_CASE("stress --save-failures: the folder replaces an earlier one whole and holds every failing case",
          "[cli][stress]") {
  const fs::path dir = test::tempDir("stress_save_failures");
  const fs::path out = dir / "failures";
  // an earlier run's folder with a case this run does not have
  fs::create_directories(out);
  std::ofstream(out / "earlier_0_0.json") << "{}\n";
  // an event cap of 1 fails every shot that has a second event
  const test::CliRun run =
      test::runCarom("stress --shots 12 --max-events 1 --save-failures " + out.string(), dir);
  CHECK(run.rc == 1);
  const size_t failed = lines(run.out, "FAIL ");
  REQUIRE(failed > 0);
  CHECK(!fs::exists(out / "earlier_0_0.json"));
  CHECK(count(out, ".json") == failed);
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  // each saved case is a scene that simulate reads
  const fs::path first = fs::directory_iterator(out)->path();
  CHECK(test::runCarom("simulate " + first.string() + " --out " + (dir / "sim.csv").string(), dir).rc == 0);
}

TEST_CASE("stress --save-failures: nothing failed, no folder", "[cli][stress]") {
  const fs::path dir = test::tempDir("stress_save_none");
  const test::CliRun run = test::runCarom("stress --shots 5 --save-failures " + (dir / "none").string(), dir);
  REQUIRE(run.rc == 0);
  CHECK(!fs::exists(dir / "none"));
}
