// Small helpers shared by the tests: scenes from strings, running the CLI.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>

#include "carom/io/scene_json.h"
#include "carom/physics/evolve.h"

namespace carom::test {

inline Scene scene(const std::string& json) { return parseScene(json, "test.json"); }

inline Simulation run(const Scene& sc, EvolveOptions opt = {}) {
  opt.strikeBall = sc.strike ? sc.strike->ball : -1;
  return evolveExact(sc.model, sc.struck(), opt);
}

// a fresh empty directory under the build's temp area
inline std::filesystem::path tempDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("carom_test_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// runs the carom CLI with arguments (shell syntax), returns the exit code; stdout and stderr
// go to out/err files when given
inline int runCli(const std::string& args, const std::string& outFile = "/dev/null",
                  const std::string& errFile = "/dev/null") {
  std::string cmd = std::string(CAROM_BINARY) + " " + args + " >" + outFile + " 2>" + errFile;
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

inline std::string slurp(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return {};
  std::string s;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

}  // namespace carom::test
