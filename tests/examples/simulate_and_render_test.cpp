// examples/simulate_and_render.cpp, run as a user would: it must build against the libraries
// alone, write a PNG and print the comparison with the measurement it makes.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "fixtures.h"

TEST_CASE("the simulate_and_render example runs end to end", "[examples][gl]") {
  // the example is built beside the carom binary
  const std::filesystem::path exe = std::filesystem::path(CAROM_BINARY).parent_path() / "simulate_and_render";
  REQUIRE(std::filesystem::exists(exe));
  const auto dir = carom::test::tempDir("example");
  const std::string scene = std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json";
  const std::string cmd = exe.string() + " " + scene + " " + dir.string() + " >" + (dir / "out.txt").string() + " 2>" +
      (dir / "err.txt").string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string png = carom::test::slurp((dir / "frame.png").string());
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
  const std::string out = carom::test::slurp((dir / "out.txt").string());
  CHECK(out.find("simulated ") != std::string::npos);
  CHECK(out.find("RMSE ") != std::string::npos);
  // bad input: one line, exit code 1
  const std::string bad = exe.string() + " /nonexistent.json " + dir.string() + " 2>/dev/null >/dev/null";
  const int rc = std::system(bad.c_str());
  CHECK(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 1);
}
