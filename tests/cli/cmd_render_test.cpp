// carom render --video: frames piped to ffmpeg, one clear line when ffmpeg is missing; the
// measured tracks drawn beside the simulation.
#include <catch2/catch.hpp>

#include "cli/cli_helpers.h"

using namespace carom::test;
namespace fs = std::filesystem;

TEST_CASE("render --video writes an MP4 through ffmpeg, or says in one line that ffmpeg is missing", "[cli][gl]") {
  const fs::path dir = tempDir("cli_render_video");
  if (!hasRenderer(dir)) return;
  const std::string scene = sceneFile("han2005_one_cushion.json");
  const std::string m = (dir / "m.csv").string();
  REQUIRE(runCarom("synth " + scene + " --noise 0.001 --fps 50 -o " + m, dir).rc == 0);
  const std::string args = "render " + scene + " --fps 10 --size 320x160 --measured " + m + " --video ";
  // without ffmpeg on PATH: exit 1, one line, no file
  const std::string noPath = "PATH=/nonexistent " + std::string(CAROM_BINARY) + " " + args + (dir / "a.mp4").string() +
      " >/dev/null 2>" + (dir / "err.txt").string();
  const int rc = std::system(noPath.c_str());
  const std::string err = slurp((dir / "err.txt").string());
  INFO(err);
  CHECK(WEXITSTATUS(rc) == 1);
  CHECK(err.rfind("carom: error: --video: ffmpeg not found", 0) == 0);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK(!fs::exists(dir / "a.mp4"));
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) return;
  // with it: an MP4 (its first box is "ftyp") and nothing left under a temporary name
  const CliRun r = runCarom(args + (dir / "b.mp4").string(), dir);
  INFO(r.err);
  REQUIRE(r.rc == 0);
  const std::string mp4 = slurp((dir / "b.mp4").string());
  REQUIRE(mp4.size() > 1000);
  CHECK(mp4.substr(4, 4) == "ftyp");
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  // any other container is refused
  CHECK(runCarom(args + (dir / "c.avi").string(), dir).rc == 1);
}
