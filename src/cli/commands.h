// The CLI's subcommand table: each cmd_*.cpp fills in its flags and returns what runs it.
#pragma once
#include <functional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace carom::cli {

// A command line that asks for nothing runnable (missing or conflicting arguments): main prints
// one line and exits 2, as CLI11's own usage errors do. Bad input files are InputError (exit 1).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Adds the command's flags to `sub`; the returned function runs it (exit code).
using SetupFn = std::function<int()> (*)(CLI::App& sub);

struct Command {
  const char* name;
  const char* summary;
  SetupFn setup;
};

std::function<int()> setupSimulate(CLI::App& sub);
std::function<int()> setupCompare(CLI::App& sub);
std::function<int()> setupLaw(CLI::App& sub);
std::function<int()> setupStress(CLI::App& sub);
std::function<int()> setupSynth(CLI::App& sub);
std::function<int()> setupFit(CLI::App& sub);
std::function<int()> setupDiagnose(CLI::App& sub);
std::function<int()> setupEmpirical(CLI::App& sub);
std::function<int()> setupRender(CLI::App& sub);  // cmd_render.cpp (with CAROM_HAVE_RENDER)
std::function<int()> setupDiagram(CLI::App& sub);
std::function<int()> setupSheet(CLI::App& sub);

}  // namespace carom::cli
