// Big and hostile measurements on reading (carom/measure/track.h, formats.h): a dense track is
// thinned to what a comparison can use and says so, a file too large or a clock spanning hours
// is refused in one line before any work, and every line ending is read.
#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include "carom/core/error.h"
#include "carom/measure/formats.h"
#include "carom/measure/track.h"
#include "fixtures.h"

using namespace carom;
namespace fs = std::filesystem;

namespace {
// `n` rows of two balls at `hz`, white moving along x, red at rest
std::string denseCsv(int n, double hz) {
  std::ostringstream o;
  o << "t,ball,x,y\n";
  for (int i = 0; i < n; ++i) {
    const double t = i / hz;
    o << t << ",white," << 0.5 + 1.5 * t << ",0.4\n" << t << ",red,1.2,0.7\n";
  }
  return o.str();
}

std::string error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a dense track is thinned to one sample per ms on reading, and says so", "[measure]") {
  const Measurement m = parseMeasurement(denseCsv(10001, 10000.0), "dense.csv");  // 1 s at 10 kHz
  REQUIRE(m.tracks.size() == 2);
  for (const Track& tr : m.tracks) {
    INFO(tr.ball);
    CHECK(tr.samples.size() == 1001);
    CHECK(tr.samples.front().t == 0.0);
    CHECK(tr.samples.back().t == Approx(1.0));  // the last sample is always kept
    for (size_t i = 1; i < tr.samples.size(); ++i) CHECK(tr.samples[i].t - tr.samples[i - 1].t >= 1e-3 - 1e-9);
  }
  CHECK(m.thinned == 2 * 10001 - 2 * 1001);
  bool noted = false;
  for (const std::string& n : m.notes)
    noted |= n.find("thinned") != std::string::npos && n.find("20002 samples") != std::string::npos &&
             n.find("10000 per second") != std::string::npos;
  CHECK(noted);
  // at or below 1000 Hz nothing is dropped, and 0 keeps a dense track whole
  CHECK(parseMeasurement(denseCsv(1001, 1000.0), "k.csv").thinned == 0);
  ReadOptions all;
  all.minSampleInterval = 0.0;
  CHECK(parseMeasurement(denseCsv(10001, 10000.0), "dense.csv", all).sampleCount() == 20002);
}

TEST_CASE("a measurement file over the size limit is refused before it is read", "[measure]") {
  const fs::path dir = test::tempDir("measure_huge");
  const fs::path p = dir / "huge.csv";
  std::ofstream(p) << "t,ball,x,y\n0,white,0.6,0.4\n";
  fs::resize_file(p, std::uintmax_t(kMaxMeasurementBytes) + 4096);  // sparse: no time, no disk
  const std::string msg = error([&] { readMeasurement(p.string()); });
  CHECK(msg.find("huge.csv") != std::string::npos);
  CHECK(msg.find("256 MB") != std::string::npos);
  CHECK(error([&] { readMeasurement(dir.string()); }).find("is a folder") != std::string::npos);
}

TEST_CASE("times spanning more than an hour are refused naming the line", "[measure]") {
  const std::string msg =
      error([] { parseMeasurement("t,ball,x,y\n0,white,0.6,0.4\n0.02,white,0.61,0.4\n1e300,white,0.62,0.4\n", "c.csv"); });
  CHECK(msg.find("c.csv:4") != std::string::npos);
  CHECK(msg.find("3600 s") != std::string::npos);
  // a clock in ms over a short shot stays a measurement (compare warns about it)
  CHECK_NOTHROW(parseMeasurement("t,ball,x,y\n0,white,0.6,0.4\n2000,white,0.61,0.4\n", "ms.csv"));
}

TEST_CASE("lines ending in LF, CRLF or a lone CR, mixed in one file, are all read", "[measure]") {
  const Measurement m =
      parseMeasurement("t,ball,x,y\r\n0,white,0.6,0.4\n0.02,white,0.61,0.4\r0.04,white,0.62,0.4\r\n0.06,white,0.63,0.4",
                       "mixed.csv");
  REQUIRE(m.tracks.size() == 1);
  CHECK(m.tracks[0].samples.size() == 4);
  CHECK(m.tracks[0].samples[2].p.x() == Approx(0.62));
}
