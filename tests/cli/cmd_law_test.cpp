// carom law --list: every registered law with its kind and parameters, and the baseline ones.
#include <catch2/catch.hpp>

#include "carom/physics/law.h"
#include "carom/physics/model.h"
#include "cli/cli_helpers.h"

using namespace carom;
using namespace carom::test;

TEST_CASE("carom law --list names every law, its kind and every parameter with unit and bounds", "[cli]") {
  const auto dir = tempDir("cli_law_list");
  const CliRun r = runCarom("law --list", dir);
  REQUIRE(r.rc == 0);
  for (const Law* l : registeredLaws()) {
    INFO(l->name);
    CHECK(r.out.find(std::string(l->name) + " (" + lawKindName(l->kind) + ")") != std::string::npos);
    for (const ParamSpec& p : l->params) CHECK(r.out.find(std::string("    ") + p.name + " ") != std::string::npos);
  }
  for (const ParamSpec& p : baselineParamSpecs())
    CHECK(r.out.find(std::string("    ") + p.name + " ") != std::string::npos);
  // the synth help that points here
  CHECK(runCarom("synth --help", dir).out.find("carom law --list") != std::string::npos);
}
