// Every `build/carom ...` command in the README's shell examples runs as written from the source
// folder's layout (scenes/ as shipped, outputs under out/), so a newcomer following the README
// never meets a missing file. The commands run in groups, a few seconds each; those that take
// longer than a test may (the full stress run, diagnose, and render's 335 full-size frames, 10-50 s
// here) are listed in kSlow and run with the rest by scripts/readme_commands.sh
// (tests/cli/cmd_render_test.cpp renders --video and --measured at a small size).
#include <catch2/catch.hpp>

#include <regex>
#include <sstream>

#include "cli/cli_helpers.h"

using namespace carom::test;
namespace fs = std::filesystem;

namespace {
const char* kSlow[] = {"carom stress --shots 100000", "carom diagnose ", "carom render "};

// the README's shell commands that call build/carom, continuation lines joined, comments cut
std::vector<std::string> readmeCommands() {
  std::istringstream in(slurp(std::string(CAROM_SOURCE_DIR) + "/README.md"));
  std::vector<std::string> out;
  std::string line, cmd;
  bool sh = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      sh = !sh && line.rfind("```sh", 0) == 0;
      continue;
    }
    if (!sh) continue;
    const size_t hash = line.find(" #");
    if (hash != std::string::npos) line = line.substr(0, hash);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    const bool more = !line.empty() && line.back() == '\\';
    if (more) line.pop_back();
    cmd += line;
    if (more) continue;
    if (cmd.rfind("build/carom ", 0) == 0) out.push_back(cmd);
    cmd.clear();
  }
  return out;
}

// runs, in a fresh folder laid out like the source tree, the README commands whose command
// line contains one of `picks` (after the synth commands they read from); returns how many ran
int runReadme(const std::string& name, const std::vector<std::string>& picks) {
  const fs::path dir = tempDir("cli_readme_" + name);
  fs::create_directory_symlink(fs::path(CAROM_SOURCE_DIR) / "scenes", dir / "scenes");
  fs::create_directory_symlink(fs::path(CAROM_SOURCE_DIR) / "examples", dir / "examples");
  fs::create_directories(dir / "out");
  const bool render = hasRenderer(dir);
  const bool ffmpeg = std::system("command -v ffmpeg >/dev/null 2>&1") == 0;
  int ran = 0;
  for (const std::string& c : readmeCommands()) {
    bool slow = false, picked = c.find("carom synth ") != std::string::npos;
    for (const char* s : kSlow) slow = slow || c.find(s) != std::string::npos;
    for (const std::string& p : picks) picked = picked || c.find(p) != std::string::npos;
    const std::string sub = c.substr(12, c.find(' ', 12) - 12);
    // the real shots live outside the repository: scripts/readme_commands.sh runs them with CAROM_DATA
    const bool external = c.find("CAROM_DATA") != std::string::npos;
    if (slow || external || !picked || (!render && (sub == "render" || sub == "diagram" || sub == "sheet"))) continue;
    if (!ffmpeg && c.find("--video") != std::string::npos) continue;
    const std::string run = "cd " + dir.string() + " && " + std::string(CAROM_BINARY) + c.substr(11) + " >" +
        (dir / "stdout.txt").string() + " 2>" + (dir / "stderr.txt").string();
    const int rc = std::system(run.c_str());
    INFO(c << "\n" << slurp((dir / "stderr.txt").string()));
    CHECK(WEXITSTATUS(rc) == 0);
    ran += c.find("carom synth ") == std::string::npos;
  }
  return ran;
}
}  // namespace

TEST_CASE("the README's commands are all found", "[cli][readme]") {
  const std::vector<std::string> cmds = readmeCommands();
  CHECK(cmds.size() >= 12);
  // every shipped file a command names exists
  std::regex file(R"(scenes/[A-Za-z0-9_]+\.(json|csv))");
  for (const std::string& c : cmds)
    for (auto it = std::sregex_iterator(c.begin(), c.end(), file); it != std::sregex_iterator(); ++it) {
      INFO(c);
      CHECK(fs::exists(fs::path(CAROM_SOURCE_DIR) / it->str()));
    }
}

TEST_CASE("the README's simulate, law and picture commands run as written", "[cli][readme]") {
  CHECK(runReadme("pictures", {"carom simulate ", "carom law ", "carom diagram ", "carom sheet "}) >= 1);
}

TEST_CASE("the README's compare example runs as written on the shipped measurement", "[cli][readme]") {
  CHECK(runReadme("compare",
                  {"carom compare scenes/han2005_three_cushion.json scenes/han2005_three_cushion_measured.csv"}) == 1);
}

TEST_CASE("the README's fit and held-physics compare run as written", "[cli][readme]") {
  CHECK(runReadme("fit", {"carom fit scenes/", "--physics out/fit/fit.json"}) == 2);
}

TEST_CASE("the README's dataset commands run as written on the bundled dataset", "[cli][readme]") {
  CHECK(runReadme("dataset", {"--dataset examples/dataset"}) == 2);
}

TEST_CASE("the README's commands write only under out/", "[cli][readme]") {
  std::regex out(R"((?:-o|--out|--events|--json|--report|--video|--write-scene|--write-scenes|--plot)\s+(\S+))");
  for (const std::string& c : readmeCommands())
    for (auto it = std::sregex_iterator(c.begin(), c.end(), out); it != std::sregex_iterator(); ++it) {
      INFO(c);
      CHECK((*it)[1].str().rfind("out/", 0) == 0);
    }
  // and git ignores out/
  CHECK(slurp(std::string(CAROM_SOURCE_DIR) + "/.gitignore").find("/out/") != std::string::npos);
}
