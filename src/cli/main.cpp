// carom: the command line. Parses flags, calls the library, prints one line on error.
#include <iostream>

#include "carom/core/error.h"
#include "cli/commands.h"

namespace carom::cli {
namespace {
const Command kCommands[] = {
    {"simulate", "simulate a scene and write its trajectory and events as CSV", setupSimulate},
    {"compare", "compare a scene with measured tracks and write a report", setupCompare},
    {"law", "apply an impact law to pre-impact states, or tabulate and plot it", setupLaw},
    {"stress", "run random and adversarial shots and count broken invariants", setupStress},
#ifdef CAROM_HAVE_RENDER
    {"render", "render a shot as PNG frames (and camera.json) for video", setupRender},
    {"diagram", "draw the whole shot in one image: paths, contacts, rest positions", setupDiagram},
    {"sheet", "draw a contact sheet: a grid of frames with time stamps", setupSheet},
#endif
};
}  // namespace
}  // namespace carom::cli

int main(int argc, char** argv) {
  using namespace carom::cli;
  CLI::App app{"carom: carom and three-cushion billiards physics (Han 2005), rendering and "
               "model-versus-measurement analysis"};
  app.require_subcommand(1);
  std::function<int()> run;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    auto fn = c.setup(*sub);
    sub->callback([&run, fn] { run = fn; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run ? run() : 2;
  } catch (const carom::InputError& e) {
    std::cerr << "carom: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "carom: error: " << e.what() << "\n";
    return 1;
  }
}
