// Running the carom binary from the CLI tests: a command line, its exit code, stdout and stderr.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "fixtures.h"

namespace carom::test {

struct CliRun {
  int rc = -1;
  std::string out, err;
};

// runs `carom ARGS` with stdout and stderr kept in `dir`
inline CliRun runCarom(const std::string& args, const std::filesystem::path& dir) {
  CliRun r;
  const std::string o = (dir / "stdout.txt").string(), e = (dir / "stderr.txt").string();
  r.rc = runCli(args, o, e);
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

inline nlohmann::json readJson(const std::filesystem::path& p) { return nlohmann::json::parse(slurp(p.string())); }

inline std::string sceneFile(const std::string& name) { return std::string(CAROM_SOURCE_DIR) + "/scenes/" + name; }

// whether the binary was built with the renderer (render, diagram, sheet)
inline bool hasRenderer(const std::filesystem::path& dir) { return runCarom("diagram --help", dir).rc == 0; }

}  // namespace carom::test
