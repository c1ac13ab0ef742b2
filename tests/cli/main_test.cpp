// The command table: --version, unknown commands, usage errors (docs/conventions.md §7).
#include <catch2/catch.hpp>

#include <regex>

#include "cli/cli_helpers.h"

using namespace carom::test;

TEST_CASE("carom --version prints the project version of CMakeLists.txt", "[cli]") {
  const auto dir = tempDir("cli_version");
  const CliRun r = runCarom("--version", dir);
  CHECK(r.rc == 0);
  std::smatch m;
  const std::string cmake = slurp(std::string(CAROM_SOURCE_DIR) + "/CMakeLists.txt");
  REQUIRE(std::regex_search(cmake, m, std::regex(R"(project\(carom VERSION ([0-9.]+))")));
  CHECK(r.out == "carom " + m[1].str() + "\n");
}

TEST_CASE("an unknown command gets the nearest name and exit code 2", "[cli]") {
  const auto dir = tempDir("cli_unknown");
  for (const auto& [typed, meant] : std::vector<std::pair<std::string, std::string>>{
           {"simulat", "simulate"}, {"compar", "compare"}, {"diagnos", "diagnose"}, {"fitt", "fit"}}) {
    const CliRun r = runCarom(typed + " x.json", dir);
    INFO(r.err);
    CHECK(r.rc == 2);
    CHECK(r.err.find("did you mean \"" + meant + "\"") != std::string::npos);
  }
}
