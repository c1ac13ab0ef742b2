// carom: the command line. Parses flags, calls the library, prints one line on error.
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "carom/core/params.h"
#include "cli/commands.h"

namespace carom::cli {
namespace {
// the version printed by --version; the same as project(carom VERSION ...) in CMakeLists.txt
// (a test holds them together)
constexpr const char* kVersion = "0.1";

const Command kCommands[] = {
    {"simulate", "simulate a scene and write its trajectory and events as CSV", setupSimulate},
    {"compare", "compare a scene with measured tracks and write a report", setupCompare},
    {"law", "apply an impact law to pre-impact states, or tabulate and plot it", setupLaw},
    {"fit", "fit physics parameters (and initial states) to one shot or a dataset of shots", setupFit},
    {"diagnose", "find which physical effect the model is missing, with the error ladder", setupDiagnose},
    {"empirical", "measure rebounds, throw, deceleration and the residual force field from the tracks", setupEmpirical},
    {"synth", "make a synthetic measurement with hidden effects, noise and dropped frames", setupSynth},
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
  // SIGINT, SIGTERM, SIGHUP: temporaries and scratch folders removed, then the usual end
  carom::removeTemporariesOnSignal();
  CLI::App app{
      "carom: carom and three-cushion billiards physics (Han 2005), rendering and "
      "model-versus-measurement analysis"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("carom ") + kVersion);
  std::function<int()> run;
  std::vector<std::string> names;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    auto fn = c.setup(*sub);
    sub->callback([&run, fn] { run = fn; });
    names.push_back(c.name);
  }
  // an unknown command gets the nearest name rather than CLI11's "subcommand is required"
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const std::string& n : names) known = known || n == argv[1];
    if (!known) {
      std::cerr << "carom: error: unknown command \"" << argv[1] << "\" (did you mean \""
                << carom::closestName(argv[1], names) << "\"? see --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // a usage error: one line, and no DBL_MAX written out in full by CLI11's range checks
    std::string msg = e.what();
    const auto huge = msg.find(" to 179769313486231570");
    if (huge != std::string::npos) msg = msg.substr(0, huge) + " to infinity";
    std::cerr << "carom: error: " << msg << " (see --help)\n";
    return 2;
  }
  try {
    return run ? run() : 2;
  } catch (const UsageError& e) {
    std::cerr << "carom: error: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const carom::InputError& e) {
    std::cerr << "carom: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "carom: error: " << e.what() << "\n";
    return 1;
  }
}
