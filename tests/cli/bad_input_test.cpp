// Bad input at the command line (docs/bad-inputs.md): every case ends with one line on stderr
// that names the file (or flag) and the key, a non-zero exit, and no output file, not even a
// temporary one.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "fixtures.h"

using namespace carom::test;
namespace fs = std::filesystem;

namespace {
const char* kScene = R"({"table": {"preset": "han2005"},
  "balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "red", "pos": [1.2, 0.7]}],
  "shot": {"ball": "white", "speed": 2, "aim_deg": 10, "cue_point": "C"}})";

// a scene with one ball and `extra` spliced into the top-level object
std::string oneBall(const std::string& extra) {
  return R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [0.6, 0.4]}])" + extra + "}";
}

struct Case {
  std::string name;                   // also the input file name
  std::string content;                // input file text
  std::string args;                   // CLI arguments; IN is the input file, DIR the test folder
  int exitCode;                       // 1: bad input, 2: bad usage
  std::vector<std::string> mentions;  // what the message must name (the file is always checked)
};

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t k = s.find(from); k != std::string::npos; k = s.find(from, k + to.size())) s.replace(k, from.size(), to);
  return s;
}

void check(const Case& c) {
  const fs::path dir = tempDir("bad_" + c.name);
  const fs::path in = dir / c.name;
  write(in, c.content);
  write(dir / "scene.json", kScene);
  const std::string args = replaceAll(replaceAll(c.args, "IN", in.string()), "DIR", dir.string());
  const std::string err = (dir / "stderr.txt").string();
  const int rc = runCli(args, "/dev/null", err);
  const std::string msg = slurp(err);
  INFO(c.name << ": carom " << args << "\n" << msg);
  CHECK(rc == c.exitCode);
  // one line, the program's prefix, naming the file (or flag) and the key
  CHECK(msg.rfind("carom: error: ", 0) == 0);
  CHECK(std::count(msg.begin(), msg.end(), '\n') == 1);
  const bool aboutFlag = !c.mentions.empty() && c.mentions[0].rfind("--", 0) == 0;
  if (c.exitCode == 1 && c.args.find("IN") != std::string::npos && !aboutFlag)
    CHECK(msg.find(c.name) != std::string::npos);
  for (const std::string& m : c.mentions) CHECK(msg.find(m) != std::string::npos);
  // nothing written: no output, no temporary file, no report folder
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f != c.name && f != "scene.json" && f != "stderr.txt") left.push_back(f);
  }
  INFO("left behind: " << left.size());
  CHECK(left.empty());
}

const std::string kSim = "simulate IN --out DIR/traj.csv --events DIR/events.csv";
const std::string kCmp = "compare DIR/scene.json IN --report DIR/report";
}  // namespace

TEST_CASE("bad scene files: one clear line, exit 1, nothing written", "[cli]") {
  const std::vector<Case> cases = {
      {"malformed.json", R"({"table": {"preset": "han2005"}, "balls": [)", kSim, 1, {"malformed JSON", ":1:"}},
      {"empty.json", "", kSim, 1, {"malformed JSON"}},
      {"not_object.json", "[1, 2, 3]", kSim, 1, {"expected an object"}},
      {"unknown_key.json", oneBall(R"(, "colour": "green")"), kSim, 1, {"colour", "unknown key"}},
      {"missing_pos.json", R"({"balls": [{"id": "white"}]})", kSim, 1, {"balls[0]", "pos"}},
      {"missing_balls.json", R"({"table": {"preset": "han2005"}})", kSim, 1, {"balls"}},
      {"off_table.json", R"({"balls": [{"id": "white", "pos": [3.0, 0.4]}]})", kSim, 1, {"white", "off the table"}},
      {"overlap.json",
       R"({"balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "red", "pos": [0.62, 0.4]}]})",
       kSim,
       1,
       {"white", "red", "overlap"}},
      {"duplicate_id.json",
       R"({"balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "white", "pos": [1.6, 0.4]}]})",
       kSim,
       1,
       {"balls[1].id", "duplicate"}},
      {"nan_pos.json", R"({"balls": [{"id": "white", "pos": [NaN, 0.4]}]})", kSim, 1, {"malformed JSON"}},
      {"huge_number.json",
       oneBall(R"(, "physics": {"params": {"mu_cloth": 1e999}})"),
       kSim,
       1,
       {"malformed JSON", "1e999"}},
      {"negative_param.json",
       oneBall(R"(, "physics": {"params": {"mu_cloth": -0.1}})"),
       kSim,
       1,
       {"physics.params.mu_cloth", "outside"}},
      {"unknown_param.json", oneBall(R"(, "physics": {"params": {"mu_clot": 0.1}})"), kSim, 1, {"mu_clot"}},
      {"string_param.json",
       oneBall(R"(, "physics": {"params": {"mu_cloth": "high"}})"),
       kSim,
       1,
       {"physics.params.mu_cloth"}},
      {"unknown_table.json",
       R"({"table": {"preset": "snooker"}, "balls": [{"id": "white", "pos": [0.6, 0.4]}]})",
       kSim,
       1,
       {"table.preset", "snooker"}},
      {"unknown_physics.json", oneBall(R"(, "physics": {"preset": "pool"})"), kSim, 1, {"physics.preset", "pool"}},
      {"unknown_cue_point.json",
       oneBall(R"(, "shot": {"ball": "white", "speed": 2, "aim_deg": 0, "cue_point": "XX"})"),
       kSim,
       1,
       {"shot.cue_point", "XX"}},
      {"unknown_shot_ball.json",
       oneBall(R"(, "shot": {"ball": "blue", "speed": 2, "aim_deg": 0})"),
       kSim,
       1,
       {"shot.ball", "blue"}},
      {"negative_speed.json",
       oneBall(R"(, "shot": {"ball": "white", "speed": -2, "aim_deg": 0})"),
       kSim,
       1,
       {"shot.speed"}},
      {"zero_fps.json", oneBall(R"(, "frames": {"fps": 0})"), kSim, 1, {"frames.fps"}},
      {"unknown_effect.json",
       oneBall(R"(, "physics": {"effects": [{"name": "table_slop"}]})"),
       kSim,
       1,
       {"physics.effects[0].name", "table_slope"}},
      {"bad_formula.json",
       oneBall(R"(, "physics": {"effects": [{"name": "formula", "force": ["-k*vx+", "0"], "params": {"k": 1}}]})"),
       kSim,
       1,
       {"physics.effects[0].force[0]", "-k*vx+"}},
      {"formula_unknown_variable.json",
       oneBall(R"(, "physics": {"effects": [{"name": "formula", "force": ["-q*vx", "0"]}]})"),
       kSim,
       1,
       {"physics.effects[0].force[0]", "q"}},
      {"formula_one_force.json",
       oneBall(R"(, "physics": {"effects": [{"name": "formula", "force": ["1"]}]})"),
       kSim,
       1,
       {"physics.effects[0]"}},
      // unphysical values: refused with the key, before anything runs
      {"fast_ball.json",
       R"({"balls": [{"id": "white", "pos": [0.6, 0.4], "vel": [1e6, 0]}]})",
       kSim,
       1,
       {"balls[0].vel", "15 m/s"}},
      {"huge_ball_speed.json",
       R"({"balls": [{"id": "white", "pos": [0.6, 0.4], "vel": [1e300, 1e300]}]})",
       kSim,
       1,
       {"balls[0].vel", "1.414e+300"}},
      {"fast_spin.json",
       R"({"balls": [{"id": "white", "pos": [0.6, 0.4], "spin": [0, 0, 1e5]}]})",
       kSim,
       1,
       {"balls[0].spin", "rad/s"}},
      {"fast_strike.json",
       oneBall(R"(, "shot": {"ball": "white", "speed": 20, "aim_deg": 0})"),
       kSim,
       1,
       {"shot.speed", "15 m/s"}},
      {"strong_stroke.json",
       oneBall(R"(, "shot": {"ball": "white", "stroke_force": 1e6, "aim_deg": 0})"),
       kSim,
       1,
       {"shot.stroke_force", "gives the ball"}},
      {"fast_cue.json",
       oneBall(R"(, "shot": {"ball": "white", "cue_speed": 1e300, "aim_deg": 0})"),
       kSim,
       1,
       {"shot.cue_speed"}},
      {"steep_masse.json",
       oneBall(R"(, "shot": {"ball": "white", "speed": 3, "aim_deg": 0, "side": 0.5, "elevation_deg": 89.9})"),
       kSim,
       1,
       {"shot.speed", "spin"}},
      {"long_until.json", oneBall(R"(, "frames": {"until": 1e9})"), kSim, 1, {"frames.until", "600 s"}},
      {"high_fps.json", oneBall(R"(, "frames": {"fps": 1e7})"), kSim, 1, {"frames.fps", "limit"}},
      {"too_many_rows.json",
       oneBall(R"(, "frames": {"fps": 50000, "until": 300})"),
       kSim,
       1,
       {"frames", "trajectory rows", "limit"}},
      {"lowercase_cue_point.json",
       oneBall(R"(, "shot": {"ball": "white", "speed": 2, "aim_deg": 0, "cue_point": "lf"})"),
       kSim,
       1,
       {"shot.cue_point", "did you mean \"LF\""}},
      {"law_param_bounds.json",
       oneBall(R"(, "physics": {"effects": [{"name": "table_slope", "params": {"slope_y": 5}}]})"),
       kSim,
       1,
       {"physics.effects[0].params.slope_y", "outside"}},
  };
  for (const Case& c : cases) check(c);
}

TEST_CASE("bad measurement files: one clear line, exit 1, no report", "[cli]") {
  const std::vector<Case> cases = {
      {"unknown_ball.csv", "t,ball,x,y\n0.00,blue,0.60,0.40\n0.02,blue,0.62,0.41\n", kCmp, 1, {"blue", "--rename"}},
      {"nan_time.csv", "t,ball,x,y\nnan,white,0.60,0.40\n", kCmp, 1, {":2:", "time"}},
      {"bad_number.csv", "t,ball,x,y\n0.00,white,abc,0.40\n", kCmp, 1, {":2:", "abc"}},
      {"missing_column.csv", "t,ball,x\n0.00,white,0.60\n", kCmp, 1, {":1:"}},
      {"all_gaps.csv", "t,ball,x,y\n0,white,nan,nan\n0.02,white,,\n", kCmp, 1, {"no usable samples"}},
      {"header_only.csv", "t,ball,x,y\n", kCmp, 1, {"no usable samples"}},
      {"empty_ball.csv", "t,ball,x,y\n0,white,0.6,0.4\n0.02,,0.61,0.4\n", kCmp, 1, {":3:", "ball"}},
      {"unknown_format.txt", "hello world\n", kCmp, 1, {"--format"}},
      {"degenerate_corners.csv", "# corners_px: 0 0 0 0 0 0 0 0\nt,ball,u,v\n0,white,1,1\n", kCmp, 1, {"corners"}},
      {"collinear_corners.csv",
       "# corners_px: 0 0 100 0 200 0 300 0\nt,ball,u,v\n0,white,1,1\n",
       kCmp,
       1,
       {"collinear"}},
      {"short_corners.csv", "# corners_px: 1 2 3\nt,ball,u,v\n0,white,1,1\n", kCmp, 1, {":1:", "corners_px"}},
      {"mywebsport_bad.json",
       R"({"PathTracking": {"DataSets": [{"BallColor": 1, "Coords": [{"DeltaT_500us": "x", "X": 0.2, "Y": 0.3}]}]}})",
       kCmp,
       1,
       {"DataSets[0].Coords[0]", "DeltaT_500us"}},
      {"mywebsport_overflow.json",
       R"({"PathTracking": {"DataSets": [{"BallColor": 1, "Coords": [{"DeltaT_500us": 0, "X": 1e999, "Y": 0.3}]}]}})",
       kCmp,
       1,
       {"malformed JSON"}},
      {"mywebsport_malformed.json", R"({"PathTracking": {"DataSets": [)", kCmp, 1, {"malformed JSON"}},
      {"tracker_no_header.txt", "white\n0.00\t0.60\t0.40\n", kCmp + " --format tracker", 1, {}},
      {"kinovea_pixels.csv", "Time (ms);X (px);Y (px)\n0;1;2\n", kCmp + " --format kinovea", 1, {"pixel"}},
      {"no_ball_column.csv", "t,x,y\n0.00,0.60,0.40\n0.02,0.62,0.41\n", kCmp, 1, {"no ball column", "t,ball,x,y"}},
      {"fit_out_of_bounds.json",
       R"({"params": {"e_ball": {"value": 2.0}}})",
       "compare DIR/scene.json DIR/m.csv --report DIR/report --physics IN",
       1,
       {"params.e_ball", "outside"}},
      {"fit_unknown_param.json",
       R"({"params": {"e_bal": {"value": 0.9}}})",
       "compare DIR/scene.json DIR/m.csv --report DIR/report --physics IN",
       1,
       {"e_bal"}},
      {"no_strike.json",
       R"({"balls": [{"id": "white", "pos": [0.6, 0.4]}, {"id": "yellow", "pos": [1.9, 0.95]},
        {"id": "red", "pos": [0.95, 0.32]}]})",
       "compare IN " + std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion_measured.csv --report DIR/report",
       1,
       {"shot", "--fit-initial"}},
  };
  for (const Case& c : cases) check(c);
}

TEST_CASE("bad flags and missing files: one clear line, non-zero exit, nothing written", "[cli]") {
  const std::vector<Case> cases = {
      {"no_scene.txt", "", "simulate", 2, {"scene"}},
      {"unknown_flag.txt", "", "simulate DIR/scene.json --bogus", 2, {"--bogus"}},
      {"negative_fps.txt", "", "simulate DIR/scene.json --fps -1 --out DIR/traj.csv", 2, {"--fps"}},
      {"text_fps.txt", "", "simulate DIR/scene.json --fps abc --out DIR/traj.csv", 2, {"--fps", "abc"}},
      {"unknown_command.txt", "", "frobnicate", 2, {"unknown command", "frobnicate"}},
      {"misspelt_command.txt", "", "simulat DIR/scene.json", 2, {"simulat", "did you mean \"simulate\""}},
      {"fit_no_arguments.txt", "", "fit", 2, {"SCENE.json MEASURED", "--dataset"}},
      {"law_no_name.txt", "", "law --sweep --out DIR/sweep.csv", 2, {"NAME", "--list"}},
      {"synth_out_of_bounds.txt",
       "",
       "synth DIR/scene.json --effect e_ball=2 -o DIR/m.csv",
       1,
       {"--effect", "e_ball", "outside"}},
      {"synth_law_out_of_bounds.txt",
       "",
       "synth DIR/scene.json --effect table_slope:slope_y=3 -o DIR/m.csv",
       1,
       {"--effect", "slope_y", "outside"}},
      {"synth_fps_rows.txt", "", "synth DIR/scene.json --fps 1e7 -o DIR/m.csv", 1, {"--fps", "measurement rows"}},
      {"fps_flag_rows.txt",
       "",
       "simulate DIR/scene.json --fps 1e7 --out DIR/traj.csv",
       1,
       {"--fps", "trajectory rows"}},
      {"missing_scene.txt", "", "simulate DIR/nothere.json --out DIR/traj.csv", 1, {"nothere.json", "cannot open"}},
      {"missing_measurement.txt", "", "compare DIR/scene.json DIR/nothere.csv --report DIR/report", 1, {"nothere.csv"}},
      {"unwritable_out.txt", "", "simulate DIR/scene.json --out DIR/no/such/folder/traj.csv", 1, {"traj.csv"}},
      {"unknown_format_flag.txt",
       "t,ball,x,y\n0,white,0.6,0.4\n",
       "compare DIR/scene.json IN --report DIR/report --format xyz",
       1,
       {"--format", "xyz"}},
      {"short_corners_flag.txt",
       "t,ball,u,v\n0,white,1,1\n",
       "compare DIR/scene.json IN --report DIR/report --corners 1,2,3",
       1,
       {"--corners"}},
      {"negative_shots.txt", "", "stress --shots -5", 2, {"--shots"}},
      {"zero_repeat.txt", "", "stress --repeat 0", 2, {"--repeat"}},
  };
  for (const Case& c : cases) check(c);
}

TEST_CASE("measurement quirks docs/conventions.md section 6 allows are read, with a note", "[cli]") {
  // rows in any order, empty or NaN cells as gaps, a ball seen twice at one time (averaged)
  const std::vector<std::pair<std::string, std::string>> files = {
      {"unsorted.csv", "t,ball,x,y\n0.04,white,0.64,0.42\n0.00,white,0.60,0.40\n0.02,white,0.62,0.41\n"},
      {"gaps.csv", "t,ball,x,y\n0.00,white,0.60,0.40\n0.02,white,nan,0.41\n0.04,white,,\n0.06,white,0.66,0.43\n"},
      {"duplicate.csv", "t,ball,x,y\n0.00,white,0.60,0.40\n0.00,white,0.61,0.40\n0.02,white,0.62,0.41\n"},
  };
  for (const auto& [name, text] : files) {
    const fs::path dir = tempDir("quirk_" + name);
    write(dir / name, text);
    write(dir / "scene.json", kScene);
    const std::string err = (dir / "stderr.txt").string();
    const int rc = runCli("compare " + (dir / "scene.json").string() + " " + (dir / name).string() + " --report " +
                              (dir / "report").string(),
                          "/dev/null", err);
    const std::string msg = slurp(err);
    INFO(name << "\n" << msg);
    CHECK(rc == 0);
    CHECK(msg.find("carom: note: ") != std::string::npos);
    CHECK(fs::exists(dir / "report" / "report.md"));
  }
}

TEST_CASE("hostile measurement files: one clear line, exit 1, no report", "[cli]") {
  std::string binary = "t,ball";
  for (int i = 0; i < 4000; ++i) binary += char((i * 37 + 11) % 256);
  const std::vector<Case> cases = {
      {"truncated.csv", "t,ball,x,y\n0,white,0.6,0.4\n0.02,white,0.61,0.4\n0.04,whi", kCmp, 1, {":4:", "fields"}},
      {"binary.bin", binary, kCmp, 1, {"--format"}},
      {"nul_bytes.csv", std::string("t,ball,x,y\n0,white,0.6,0.4\n\0\0\0\0,white,0.6,0.4\n", 44), kCmp, 1, {":3:"}},
      {"inf_time.csv", "t,ball,x,y\n0,white,0.6,0.4\ninf,white,0.61,0.4\n", kCmp, 1, {":3:", "time"}},
      {"huge_time.csv", "t,ball,x,y\n0,white,0.6,0.4\n0.02,white,0.61,0.4\n1e300,white,0.62,0.4\n", kCmp, 1,
       {":4:", "3600 s"}},
      {"duplicate_far.csv", "t,ball,x,y\n0,white,0.6,0.4\n0.02,white,0.61,0.4\n0.02,white,1.9,0.9\n", kCmp, 1,
       {":4:", "two different positions"}},
      {"huge_position.csv", "t,ball,x,y\n0,white,1e300,0.4\n0.02,white,1e300,0.4\n0.04,white,0.6,0.4\n", kCmp, 1,
       {"outside"}},
  };
  for (const Case& c : cases) check(c);
}

TEST_CASE("a measurement file over 256 MB is refused at once, naming the file and the limit", "[cli]") {
  const fs::path dir = tempDir("bad_huge_file");
  write(dir / "scene.json", kScene);
  write(dir / "huge.csv", "t,ball,x,y\n0,white,0.6,0.4\n");
  fs::resize_file(dir / "huge.csv", std::uintmax_t(300) << 20);  // sparse: no disk, no time
  for (const std::string cmd : {"compare DIR/scene.json DIR/huge.csv --report DIR/out",
                                "fit DIR/scene.json DIR/huge.csv --out DIR/out",
                                "diagnose DIR/scene.json DIR/huge.csv --report DIR/out",
                                "empirical DIR/scene.json DIR/huge.csv --out DIR/out"}) {
    const auto start = std::chrono::steady_clock::now();
    const std::string err = (dir / "stderr.txt").string();
    const int rc = runCli(replaceAll(cmd, "DIR", dir.string()), "/dev/null", err);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string msg = slurp(err);
    INFO(cmd << "\n" << msg);
    CHECK(rc == 1);
    CHECK(std::count(msg.begin(), msg.end(), '\n') == 1);
    CHECK(msg.find("huge.csv") != std::string::npos);
    CHECK(msg.find("256 MB") != std::string::npos);
    CHECK(seconds < 10.0);
    size_t left = 0;
    for (const auto& e : fs::directory_iterator(dir)) left += e.path().filename().string().find("out") != std::string::npos;
    CHECK(left == 0);
  }
}

TEST_CASE("odd but readable measurements run and say what they dropped", "[cli]") {
  // mixed line endings; one ball of two; infinite or NaN positions; a position at 1e300 (off the
  // table); exact duplicate rows; a track at 20 kHz (thinned to 1 ms)
  std::string dense = "t,ball,x,y\n";
  for (int i = 0; i <= 20000; ++i)
    dense += std::to_string(i / 20000.0) + ",white," + std::to_string(0.6 + 0.5 * i / 20000.0) + ",0.4\n";
  const std::vector<std::tuple<std::string, std::string, std::string>> files = {
      {"mixed_endings.csv", "t,ball,x,y\r\n0,white,0.6,0.4\n0.02,white,0.61,0.4\r0.04,white,0.62,0.4\r\n", ""},
      {"one_ball.csv", "t,ball,x,y\n0,white,0.6,0.4\n0.02,white,0.61,0.4\n", "\"red\" of the scene has no track"},
      {"inf_position.csv", "t,ball,x,y\n0,white,0.6,0.4\n0.02,white,inf,0.4\n0.04,white,nan,-inf\n0.06,white,0.63,0.4\n",
       "treated as gaps"},
      {"far_position.csv", "t,ball,x,y\n0,white,0.6,0.4\n0.02,white,1e300,0.4\n0.04,white,0.62,0.4\n0.06,white,0.63,0.4\n",
       "outside the table"},
      {"duplicate_rows.csv", "t,ball,x,y\n0,white,0.6,0.4\n0,white,0.6,0.4\n0.02,white,0.61,0.4\n", "duplicated rows dropped"},
      {"dense.csv", dense, "thinned to one sample per ball every 1 ms"},
  };
  for (const auto& [name, text, note] : files) {
    const fs::path dir = tempDir("odd_" + name);
    write(dir / name, text);
    write(dir / "scene.json", kScene);
    const std::string err = (dir / "stderr.txt").string();
    const int rc = runCli("compare " + (dir / "scene.json").string() + " " + (dir / name).string() + " --report " +
                              (dir / "report").string(),
                          "/dev/null", err);
    const std::string msg = slurp(err);
    INFO(name << "\n" << msg);
    CHECK(rc == 0);
    CHECK(msg.find(note) != std::string::npos);
    CHECK(msg.find("error") == std::string::npos);
    CHECK(fs::exists(dir / "report" / "report.md"));
    CHECK(fs::exists(dir / "report" / "report.json"));
  }
}

TEST_CASE("hostile dataset folders: one line naming the shot, exit 1, nothing written", "[cli]") {
  const fs::path dir = tempDir("bad_datasets");
  auto shot = [&](const fs::path& ds, const std::string& n) {
    fs::create_directories(ds / "shots" / n);
    write(ds / "shots" / n / "scene.json", kScene);
    write(ds / "shots" / n / "measured.csv", "t,ball,x,y\n0,white,0.6,0.4\n0.02,white,0.61,0.4\n");
  };
  // a symlink loop among the shots
  shot(dir / "loop", "001");
  fs::create_symlink("b", dir / "loop" / "shots" / "a");
  fs::create_symlink("a", dir / "loop" / "shots" / "b");
  // measured.csv a folder (unreadable as a file; as root, chmod 000 would not stop a read, so a
  // file made unreadable by its mode cannot be tested here)
  shot(dir / "folder_file", "001");
  fs::remove(dir / "folder_file" / "shots" / "001" / "measured.csv");
  fs::create_directories(dir / "folder_file" / "shots" / "001" / "measured.csv");
  // a scene.json linking to nothing
  shot(dir / "dangling", "001");
  fs::remove(dir / "dangling" / "shots" / "001" / "scene.json");
  fs::create_symlink("nothing.json", dir / "dangling" / "shots" / "001" / "scene.json");
  // 10 000 empty shot folders
  for (int i = 0; i < 10000; ++i) fs::create_directories(dir / "empty" / "shots" / std::to_string(10000 + i));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"loop", "Too many levels of symbolic links"},
      {"folder_file", "measured.csv: is a folder"},
      {"dangling", "no scene.json"},
      {"empty", "shot 10000 has no scene.json"},
  };
  for (const auto& [name, mention] : cases)
    for (const std::string cmd : {"fit --dataset DS --out OUT", "diagnose --dataset DS --report OUT",
                                  "empirical --dataset DS --out OUT"}) {
      const fs::path out = dir / ("out_" + name);
      const std::string args =
          replaceAll(replaceAll(cmd, "DS", (dir / name).string()), "OUT", out.string());
      const auto start = std::chrono::steady_clock::now();
      const std::string err = (dir / "stderr.txt").string();
      const int rc = runCli(args, "/dev/null", err);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::string msg = slurp(err);
      INFO("carom " << args << "\n" << msg);
      CHECK(rc == 1);
      CHECK(msg.rfind("carom: error: ", 0) == 0);
      CHECK(std::count(msg.begin(), msg.end(), '\n') == 1);
      CHECK(msg.find(mention) != std::string::npos);
      CHECK(seconds < 10.0);
      size_t left = 0;
      for (const auto& e : fs::directory_iterator(dir)) left += e.path().filename().string().find("out_") != std::string::npos;
      CHECK(left == 0);
    }
}
