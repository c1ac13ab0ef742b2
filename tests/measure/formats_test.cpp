// Measurement readers: each format from a small hand-written file, round trips, and the errors a
// user sees for bad input (docs/measurements.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

#include "carom/core/error.h"
#include "carom/measure/formats.h"
#include "fixtures.h"

using namespace carom;

namespace {
ReadOptions as(MeasureFormat f) {
  ReadOptions o;
  o.format = f;
  return o;
}

std::string errorOf(const std::string& text, const std::string& source, const ReadOptions& opt = {}) {
  try {
    parseMeasurement(text, source, opt);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// a small measurement with two balls, a gap and irregular times
Measurement sample() {
  std::vector<RawSample> rows = {
      {0.000, "white", 0.50, 0.40, 1},  {0.010, "white", 0.52, 0.41, 2},    {0.025, "white", 0.55, 0.425, 3},
      {0.040, "white", NAN, NAN, 4},    {0.050, "white", 0.60, 0.45, 5},    {0.000, "yellow", 2.00, 1.00, 6},
      {0.020, "yellow", 2.00, 1.00, 7}, {0.050, "yellow", 1.999, 1.001, 8},
  };
  return buildMeasurement(rows, "sample", "test");
}

void requireSame(const Measurement& a, const Measurement& b, double tolP, double tolT) {
  REQUIRE(a.tracks.size() == b.tracks.size());
  for (const Track& ta : a.tracks) {
    const Track* tb = b.find(ta.ball);
    REQUIRE(tb != nullptr);
    REQUIRE(ta.samples.size() == tb->samples.size());
    for (size_t i = 0; i < ta.samples.size(); ++i) {
      CHECK(std::abs(ta.samples[i].t - tb->samples[i].t) <= tolT);
      CHECK((ta.samples[i].p - tb->samples[i].p).norm() <= tolP);
    }
  }
}
}  // namespace

TEST_CASE("carom CSV: any row order, extra columns, NaN and empty cells are gaps", "[measure]") {
  const std::string text =
      "t,ball,x,y,quality\n"
      "0.02,white,0.52,0.41,1\n"
      "0.00,white,0.50,0.40,1\n"
      "0.00,red,1.00,0.70,1\n"
      "0.04,white,NaN,0.42,0\n"
      "0.06,white,,,0\n"
      "0.08,white,0.58,0.44,1\n"
      "0.08,white,0.58,0.44,1\n";  // an exact duplicate
  Measurement m = parseMeasurement(text, "m.csv");
  CHECK(m.format == "carom");
  REQUIRE(m.tracks.size() == 2);
  const Track* w = m.find("white");
  REQUIRE(w);
  REQUIRE(w->samples.size() == 3);
  CHECK(w->samples[0].t == 0.0);
  CHECK(w->samples[1].t == 0.02);
  CHECK(w->samples[2].p.x() == 0.58);
  CHECK(w->gapTimes.size() == 2);
  // every repair is written down
  std::string notes;
  for (const auto& n : m.notes) notes += n + "\n";
  CHECK(contains(notes, "not in time order"));
  CHECK(contains(notes, "duplicated"));
  CHECK(contains(notes, "gaps"));
}

TEST_CASE("carom CSV: semicolons and a comment line", "[measure]") {
  Measurement m = parseMeasurement("# tracked at 60 fps\nt;ball;x;y\n0;white;1.0;0.5\n0.1;white;1.1;0.5\n", "m.csv");
  REQUIRE(m.find("white"));
  CHECK(m.find("white")->samples.size() == 2);
}

TEST_CASE("pixel tracks map through the nose-corner homography", "[measure]") {
  // a fronto-parallel camera: 500 px per metre, v down, lower-left nose corner at (100, 800)
  const std::string text =
      "# corners_px: 100 800, 1520 800, 1520 90, 100 90\n"
      "t,ball,u,v\n"
      "0.0,white,100,800\n"
      "0.1,white,810,445\n"
      "0.2,white,1520,90\n";
  ReadOptions opt;
  opt.tableLength = 2.84;
  opt.tableWidth = 1.42;
  Measurement m = parseMeasurement(text, "px.csv", opt);
  CHECK(m.format == "pixel");
  const Track* w = m.find("white");
  REQUIRE(w);
  REQUIRE(w->samples.size() == 3);
  CHECK((w->samples[0].p - Vec2(0.0, 0.0)).norm() < 1e-9);
  CHECK((w->samples[1].p - Vec2(1.42, 0.71)).norm() < 1e-9);
  CHECK((w->samples[2].p - Vec2(2.84, 1.42)).norm() < 1e-9);
  // without corners: a clear error
  CHECK(contains(errorOf("t,ball,u,v\n0,white,1,2\n", "px.csv"), "corners"));
}

TEST_CASE("Tracker export: one track and #multi", "[measure]") {
  const std::string one = "white\nt\tx\ty\tv\n0.000\t0.500\t0.400\t0\n0.033\t0.530\t0.410\t0.9\n0.067\t\t\t\n";
  Measurement a = parseMeasurement(one, "white.txt");
  CHECK(a.format == "tracker");
  REQUIRE(a.find("white"));
  CHECK(a.find("white")->samples.size() == 2);
  CHECK(a.find("white")->gapTimes.size() == 1);
  CHECK(a.find("white")->samples[1].p.y() == Approx(0.41));

  const std::string multi =
      "#multi:\n"
      "\twhite\t\tred\t\n"
      "t\tx\ty\tx\ty\n"
      "0,000\t0,500\t0,400\t1,000\t0,700\n"  // decimal commas with tab separators
      "0,033\t0,530\t0,410\t1,000\t0,700\n";
  Measurement b = parseMeasurement(multi, "two.txt");
  CHECK(b.format == "tracker");
  REQUIRE(b.find("white"));
  REQUIRE(b.find("red"));
  CHECK(b.find("red")->samples[1].p.x() == Approx(1.0));
  CHECK(b.find("white")->samples[1].t == Approx(0.033));
}

TEST_CASE("Kinovea export: blocks with units and the wide layout", "[measure]") {
  const std::string blocks =
      "Trajectory: white\n"
      "Time (ms);X (cm);Y (cm)\n"
      "0;50,0;40,0\n"
      "20;52,5;41,0\n"
      "\n"
      "Trajectory: red\n"
      "Time (ms);X (cm);Y (cm)\n"
      "0;100;70\n"
      "20;100;70\n";
  Measurement a = parseMeasurement(blocks, "k.csv");
  CHECK(a.format == "kinovea");
  REQUIRE(a.find("white"));
  REQUIRE(a.find("red"));
  CHECK(a.find("white")->samples[1].t == Approx(0.020));
  CHECK(a.find("white")->samples[1].p.x() == Approx(0.525));
  CHECK(a.find("red")->samples[0].p.y() == Approx(0.70));

  const std::string wide =
      "Time (s),white X (mm),white Y (mm),red X (mm),red Y (mm)\n0,500,400,1000,700\n0.5,600,450,,\n";
  Measurement b = parseMeasurement(wide, "k.csv");
  CHECK(b.format == "kinovea");
  REQUIRE(b.find("white"));
  CHECK(b.find("white")->samples[1].p.x() == Approx(0.6));
  CHECK(b.find("red")->samples.size() == 1);
  CHECK(b.find("red")->gapTimes.size() == 1);

  // pixels are refused with a pointer to the pixel format
  CHECK(contains(errorOf("Time (ms);X (px);Y (px)\n0;1;2\n", "k.csv", as(MeasureFormat::Kinovea)), "pixel"));
}

TEST_CASE("MyWebSport telemetry: DeltaT_500us, normalised X and Y, BallColor", "[measure]") {
  const std::string text = R"({"PathTrackingId": 17, "PathTracking": {"DataSets": [
      {"BallColor": 1, "Coords": [{"DeltaT_500us": 0, "X": 0.25, "Y": 0.5},
                                  {"DeltaT_500us": 40, "X": 0.26, "Y": 0.51}]},
      {"BallColor": 3, "Coords": [{"DeltaT_500us": 0, "X": 0.75, "Y": 0.25}]}]}})";
  Measurement m = parseMeasurement(text, "shot.json");
  CHECK(m.format == "mywebsport");
  const Track* w = m.find("white");
  REQUIRE(w);
  REQUIRE(w->samples.size() == 2);
  CHECK(w->samples[1].t == Approx(0.020));
  CHECK(w->samples[0].p.x() == Approx(0.25 * 2.84));
  CHECK(w->samples[0].p.y() == Approx(0.5 * 1.42));
  REQUIRE(m.find("red"));
  CHECK(m.find("red")->samples[0].p.x() == Approx(0.75 * 2.84));

  // a match file with two tracked shots: the first by default, --shot picks another
  const std::string match = R"({"Match": {"Sets": [{"Entries": [
      {"PathTrackingId": 1, "PathTracking": {"DataSets": [{"BallColor": 2, "Coords": [{"DeltaT_500us": 0, "X": 0.1, "Y": 0.1}]}]}},
      {"PathTrackingId": 2, "PathTracking": {"DataSets": [{"BallColor": 2, "Coords": [{"DeltaT_500us": 0, "X": 0.9, "Y": 0.9}]}]}}]}]}})";
  CHECK(parseMeasurement(match, "m.json").find("yellow")->samples[0].p.x() == Approx(0.1 * 2.84));
  ReadOptions pick;
  pick.shotId = "2";
  CHECK(parseMeasurement(match, "m.json", pick).find("yellow")->samples[0].p.x() == Approx(0.9 * 2.84));
  pick.shotId = "3";
  CHECK(contains(errorOf(match, "m.json", pick), "PathTrackingId 3"));
  CHECK(contains(errorOf("{\"foo\": 1}", "x.json"), "PathTracking"));
  CHECK(contains(errorOf("{\"PathTracking\": ", "x.json"), "malformed JSON"));
}

TEST_CASE("every format round-trips through its writer", "[measure]") {
  const Measurement m = sample();
  SECTION("carom") {
    std::ostringstream s;
    writeCaromCsv(s, m);
    Measurement r = parseMeasurement(s.str(), "r.csv");
    CHECK(r.format == "carom");
    requireSame(m, r, 1e-6, 1e-6);
    CHECK(r.find("white")->gapTimes.size() == 1);
  }
  SECTION("pixel") {
    const std::array<Vec2, 4> corners = {Vec2(212, 690), Vec2(1710, 705), Vec2(1580, 140), Vec2(330, 128)};
    const Homography h = homographyFromCorners(corners, 2.84, 1.42);
    std::ostringstream s;
    writePixelCsv(s, m, h);
    ReadOptions opt;
    opt.cornersPx = corners;
    Measurement r = parseMeasurement(s.str(), "r.csv", opt);
    CHECK(r.format == "pixel");
    requireSame(m, r, 1e-5, 1e-6);  // pixels are written with 6 decimals
  }
  SECTION("tracker") {
    std::ostringstream s;
    writeTrackerText(s, m);
    Measurement r = parseMeasurement(s.str(), "r.txt");
    CHECK(r.format == "tracker");
    requireSame(m, r, 1e-6, 1e-6);
  }
  SECTION("kinovea") {
    std::ostringstream s;
    writeKinoveaCsv(s, m);
    Measurement r = parseMeasurement(s.str(), "r.csv");
    CHECK(r.format == "kinovea");
    requireSame(m, r, 1e-6, 1e-6);
  }
  SECTION("mywebsport") {
    std::ostringstream s;
    writeMyWebSportJson(s, m);
    Measurement r = parseMeasurement(s.str(), "r.json");
    CHECK(r.format == "mywebsport");
    // times are whole units of 500 us: 0.025 s and 0.010 s are exact
    requireSame(m, r, 1e-9, 1e-9);
  }
}

TEST_CASE("bad measurement input gives clear errors", "[measure]") {
  CHECK(contains(errorOf("t,ball,x,y\n0,white,0.5,0.5\n0,white,1.5,0.5\n", "m.csv"), "two different positions"));
  // two close positions at one time (a coarse clock): averaged and noted
  Measurement snapped = parseMeasurement("t,ball,x,y\n0,white,0.50,0.5\n0,white,0.52,0.5\n", "m.csv");
  CHECK(snapped.find("white")->samples.size() == 1);
  CHECK(snapped.find("white")->samples[0].p.x() == Approx(0.51));
  CHECK(contains(snapped.notes.back(), "averaged"));
  CHECK(contains(errorOf("t,ball,x,y\nNaN,white,0.5,0.5\n", "m.csv"), "m.csv:2"));
  CHECK(contains(errorOf("t,ball,x,y\n0,white,abc,0.5\n", "m.csv"), "not a number"));
  CHECK(contains(errorOf("t,ball,x,y\n0,,0.5,0.5\n", "m.csv"), "empty ball id"));
  CHECK(contains(errorOf("t,ball,x,y\n0,white\n", "m.csv"), "fields"));
  CHECK(contains(errorOf("time,who,a,b\n0,white,1,2\n", "m.csv", as(MeasureFormat::Carom)), "header"));
  CHECK(contains(errorOf("hello world\n", "m.txt"), "cannot tell the measurement format"));
  CHECK(contains(errorOf("", "m.csv", as(MeasureFormat::Carom)), "no header"));
  try {
    measureFormatFromName("kinovia");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(contains(e.what(), "kinovea"));
  }
}

TEST_CASE("a measurement against the scene: unknown ids and tracks off the table", "[measure]") {
  Scene sc = test::scene(
      R"({"table":{"preset":"match"},"balls":[{"id":"white","pos":[0.5,0.4]},{"id":"red","pos":[1,0.7]}]})");
  auto check = [&](const std::string& text) {
    Measurement m = parseMeasurement(text, "m.csv");
    checkAgainstScene(m, sc.model, sc.initial.ids);
    return m;
  };
  try {
    check("t,ball,x,y\n0,whte,0.5,0.4\n");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(contains(e.what(), "unknown ball id \"whte\""));
    CHECK(contains(e.what(), "white"));
  }
  // one sample far off the table becomes a gap, and says so
  Measurement m = check("t,ball,x,y\n0,white,0.5,0.4\n0.1,white,5.0,0.4\n0.2,white,0.6,0.4\n");
  CHECK(m.find("white")->samples.size() == 2);
  CHECK(m.find("white")->gapTimes.size() == 1);
  bool noted = false;
  for (const auto& n : m.notes) noted = noted || contains(n, "outside the table");
  CHECK(noted);
  // a whole track off the table (centimetres read as metres) is an error
  try {
    check("t,ball,x,y\n0,white,50,40\n0.1,white,52,40\n");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(contains(e.what(), "outside"));
  }
}
