// Golden hashes: every bundled scene simulated as `carom simulate` does, its event CSV and its
// trajectory CSV at 50 frames/s hashed (FNV-1a 64 over the exact text the writers produce).
// The values were recorded once, from `carom simulate SCENE --fps 50 --out ... --events ...`
// before the libraries were split by module; any change in the physics, the sampling or the CSV text
// shows here as drift. When a change is meant to alter results, record the new values in the
// same commit and say why.
#include <catch2/catch.hpp>

#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>

#include "carom/io/scene_json.h"
#include "carom/io/trajectory_csv.h"
#include "carom/physics/sample.h"

using namespace carom;

namespace {
// FNV-1a, 64 bit: offset basis and prime of the published definition
std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex(std::uint64_t h) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016" PRIx64, h);
  return buf;
}

struct Golden {
  const char* scene;         // file in scenes/
  std::uint64_t events;      // hash of the event CSV
  std::uint64_t trajectory;  // hash of the trajectory CSV at kFps
};

constexpr double kFps = 50.0;  // frames/s: a tracker's rate, few rows, every phase still sampled

constexpr Golden kGolden[] = {
    {"han2005_carom.json", 0x1f686c16e79be191ULL, 0xb89b5d87a8818e3fULL},
    {"han2005_one_cushion.json", 0x5b779d8bb0215771ULL, 0x067459ee4ec9b87fULL},
    {"han2005_three_cushion.json", 0xa323d943e82dc4adULL, 0x19755600bc68777dULL},
    {"han2005_two_cushion.json", 0xd22e65697d1192b1ULL, 0xc0b1fe1c081d2e29ULL},
    {"match_three_cushion.json", 0x0b1c52eaadd13eacULL, 0x60ae9500083f5320ULL},
};
}  // namespace

TEST_CASE("golden: bundled scenes give the recorded event and trajectory CSVs", "[golden]") {
  for (const Golden& g : kGolden) {
    Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/" + g.scene);
    EvolveOptions eo;
    eo.strikeBall = sc.strike ? sc.strike->ball : -1;
    Simulation shot = simulate(sc.model, sc.struck(), eo);
    std::ostringstream events, trajectory;
    writeEventsCsv(events, shot);
    writeTrajectoryCsv(trajectory, shot.ids, sampleFrames(sc.model, shot, kFps, sc.frames.until));
    const std::uint64_t he = fnv1a64(events.str()), ht = fnv1a64(trajectory.str());
    INFO(g.scene << ": events " << hex(he) << ", trajectory " << hex(ht));
    CHECK(hex(he) == hex(g.events));
    CHECK(hex(ht) == hex(g.trajectory));
  }
}

TEST_CASE("golden: FNV-1a 64 matches its published test vectors", "[golden]") {
  CHECK(fnv1a64("") == 0xcbf29ce484222325ULL);
  CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(fnv1a64("foobar") == 0x85944171f73967e8ULL);
}
