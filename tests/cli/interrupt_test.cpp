// SIGINT and SIGTERM sent to a running command (carom/core/atomic_file.h): the command ends by
// that signal, its temporaries are gone, no half-written output is left and an earlier result
// stays as it was. Each case starts carom, waits until it is writing into its hidden scratch
// folder (or temporary file), signals it and looks at what is left.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_helpers.h"
#include "fixtures.h"

extern char** environ;

namespace fs = std::filesystem;
using namespace carom;

namespace {
// starts `carom ARGS` in `dir` (stdout and stderr into files there); the process id
pid_t spawnCarom(const std::vector<std::string>& args, const fs::path& dir) {
  std::vector<std::string> all = {CAROM_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, (dir / "stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // the test runner may itself ignore SIGINT (a background job): the child starts with defaults
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  sigset_t dflt;
  sigemptyset(&dflt);
  sigaddset(&dflt, SIGINT);
  sigaddset(&dflt, SIGTERM);
  posix_spawnattr_setsigdefault(&at, &dflt);
  posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, CAROM_BINARY, &fa, &at, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  REQUIRE(rc == 0);
  return pid;
}

// polls `ready` every 5 ms for up to `seconds`, or until the process ends
bool waitUntil(pid_t pid, const std::function<bool()>& ready, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;  // ended before it got there
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// entries of `dir` (not recursive) whose names hold ".tmp", the temporaries' mark
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) t.push_back(e.path().filename().string());
  return t;
}

// the one scratch folder of `target` in `dir` holding at least `files` entries, or empty
fs::path scratchWith(const fs::path& dir, const std::string& target, size_t files) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("." + target + ".tmp-", 0) != 0 || !e.is_directory()) continue;
    size_t k = 0;
    std::error_code ec;
    for (fs::directory_iterator it(e.path(), ec), end; !ec && it != end; it.increment(ec)) ++k;
    if (k >= files) return e.path();
  }
  return {};
}

// sends `sig` and returns how the process ended (the signal that ended it, or -exit status)
int signalAndWait(pid_t pid, int sig) {
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) ? WTERMSIG(status) : -WEXITSTATUS(status);
}

size_t entries(const fs::path& dir) {
  size_t k = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++k;
  return k;
}
}  // namespace

TEST_CASE("interrupt: SIGTERM during render --out leaves no scratch folder and the earlier frames whole",
          "[cli][interrupt]") {
  const fs::path dir = test::tempDir("interrupt_render");
  if (!test::hasRenderer(dir)) return;
  // an earlier result, which the interrupted run must leave as it was
  fs::create_directories(dir / "frames");
  std::ofstream(dir / "frames" / "earlier.txt") << "earlier\n";
  const pid_t pid = spawnCarom({"render", test::sceneFile("han2005_three_cushion.json"), "--out", (dir / "frames").string(),
                                "--fps", "120", "--size", "320x160", "--threads", "1"},
                               dir);
  // frames are being written into the hidden scratch folder
  REQUIRE(waitUntil(pid, [&] { return !scratchWith(dir, "frames", 4).empty(); }, 60.0));
  CHECK(signalAndWait(pid, SIGTERM) == SIGTERM);
  CHECK(temporaries(dir).empty());
  CHECK(fs::exists(dir / "frames" / "earlier.txt"));
  CHECK(entries(dir / "frames") == 1);
}

TEST_CASE("interrupt: SIGINT during diagnose --dataset leaves no report and no scratch folder",
          "[cli][interrupt]") {
  const fs::path dir = test::tempDir("interrupt_diagnose");
  const std::string data = std::string(CAROM_SOURCE_DIR) + "/examples/dataset";
  const pid_t pid = spawnCarom({"diagnose", "--dataset", data, "--report", (dir / "report").string(), "--folds", "0"}, dir);
  REQUIRE(waitUntil(pid, [&] { return !scratchWith(dir, "report", 0).empty(); }, 30.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the fits
  CHECK(signalAndWait(pid, SIGINT) == SIGINT);
  CHECK(temporaries(dir).empty());
  CHECK(!fs::exists(dir / "report"));
}

TEST_CASE("interrupt: SIGTERM during render --video leaves no temporary video", "[cli][interrupt]") {
  const fs::path dir = test::tempDir("interrupt_video");
  if (!test::hasRenderer(dir) || std::system("command -v ffmpeg >/dev/null 2>&1") != 0) return;
  const pid_t pid = spawnCarom({"render", test::sceneFile("han2005_three_cushion.json"), "--video",
                                (dir / "shot.mp4").string(), "--fps", "120", "--size", "320x160", "--threads", "1"},
                               dir);
  // the encoder has started writing its temporary file
  REQUIRE(waitUntil(pid, [&] { return !temporaries(dir).empty(); }, 60.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CHECK(signalAndWait(pid, SIGTERM) == SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // an encoder left running would write on
  CHECK(temporaries(dir).empty());
  CHECK(!fs::exists(dir / "shot.mp4"));
}
