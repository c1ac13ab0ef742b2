// The formulas of a scene (a motion effect's force and torque, a cushion's e and mu) are parsed
// by one setup: a formula that does not parse fails at load time, naming the key and quoting
// the formula, the same way for both.
#include <catch2/catch.hpp>

#include "carom/core/error.h"
#include "fixtures.h"

using namespace carom;

namespace {
std::string messageOf(const std::string& effect) {
  try {
    test::scene(R"({"balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "red", "pos": [1.9, 0.95]}],
      "physics": {"preset": "han2005", "effects": [)" +
                effect + "]}}");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("a formula that does not parse: key, then formula \"<text>\": the parser's reason", "[physics][laws]") {
  const std::string motion = messageOf(R"({"name": "formula", "force": ["0.1*vx", "k*vy"], "params": {"c": 1}})");
  const std::string rail = messageOf(R"({"name": "rail_formula", "e": "0.9 - c*", "params": {"c": 1}})");
  INFO(motion);
  INFO(rail);
  CHECK(motion.find("physics.effects[0].force[1]: formula \"k*vy\": ") != std::string::npos);
  CHECK(rail.find("physics.effects[0].e: formula \"0.9 - c*\": ") != std::string::npos);
  // every variable and parameter is known to the parser: a good formula loads
  CHECK(messageOf(R"({"name": "formula", "force": ["-c*vx*speed", "-c*vy*speed"], "params": {"c": 0.01}})") ==
        "no error");
  CHECK(messageOf(R"({"name": "rail_formula", "e": "0.9 - c*vn", "mu": "0.2 + 0*theta", "params": {"c": 0.01}})") ==
        "no error");
}
