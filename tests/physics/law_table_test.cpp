// `carom law`: impact laws applied to rows of pre-impact states and tabulated over a grid,
// through the library and through the CLI.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "carom/core/error.h"
#include "carom/physics/impact.h"
#include "carom/physics/law_table.h"
#include "fixtures.h"

using namespace carom;

namespace {
void writeText(const std::filesystem::path& p, const std::string& s) { std::ofstream(p) << s; }

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(test::slurp(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }
}  // namespace

TEST_CASE("impact laws by name, with parameters and presets", "[physics][law_table]") {
  ImpactLaw h = makeImpactLaw("han2005");
  CHECK(h.kind == LawKind::CushionImpact);
  CHECK(h.base.eps == 0.00925);
  CHECK(makeImpactLaw("han2005_ball").kind == LawKind::BallImpact);
  ImpactLaw m = makeImpactLaw("mathavan2010", {{"e_e", 0.5}, {"eps", 0.01}}, "match");
  CHECK(m.params[0] == 0.5);
  CHECK(m.base.eps == 0.01);
  CHECK(m.ball.R == 0.03075);
  CHECK(makeImpactLaw("han2005", {}, "match").base.eps == 0.00625);
  CHECK_THROWS_AS(makeImpactLaw("mathavan"), InputError);
  CHECK_THROWS_AS(makeImpactLaw("table_slope"), InputError);  // a motion law
  CHECK_THROWS_AS(makeImpactLaw("mathavan2010", {{"e_x", 0.5}}), InputError);
  CHECK_THROWS_AS(makeImpactLaw("mathavan2010", {{"e_e", 1.5}}), InputError);
  CHECK_THROWS_AS(makeImpactLaw("han2005", {}, "snooker"), InputError);
  const auto names = impactLawNames();
  CHECK(names[0] == "han2005");
  CHECK(std::find(names.begin(), names.end(), "ball_friction_alciatore") != names.end());
}

TEST_CASE("carom law --states applies han2005 row by row (docs/conventions.md §3)", "[physics][law_table][cli]") {
  auto dir = test::tempDir("law_states");
  writeText(dir / "in.csv",
            "id,cushion,vx,vy,wx,wy,wz,note\n"
            "1,right,1.0,0.3,0,0,0,a\n"
            "2,top,0.4,1.7,-20,5,30,b\n"
            "3,left,-2.2,-0.5,10,-60,-40,c\n"
            "4,bottom,0.5,-0.02,1,2,3,d\n"
            "5,right,-1.0,0.3,0,0,0,leaving\n");
  REQUIRE(test::runCli("law han2005 --states " + q(dir / "in.csv") + " --out " + q(dir / "out.csv")) == 0);
  auto rows = readCsv((dir / "out.csv").string());
  REQUIRE(rows.size() == 6);
  CHECK(rows[0] == std::vector<std::string>{"id", "cushion", "vx", "vy", "wx", "wy", "wz", "note"});
  const BallSpec ball{};
  const char* in[5][6] = {{"right", "1.0", "0.3", "0", "0", "0"},
                          {"top", "0.4", "1.7", "-20", "5", "30"},
                          {"left", "-2.2", "-0.5", "10", "-60", "-40"},
                          {"bottom", "0.5", "-0.02", "1", "2", "3"},
                          {"right", "-1.0", "0.3", "0", "0", "0"}};
  for (int i = 0; i < 5; ++i) {
    Vec2 v(std::stod(in[i][1]), std::stod(in[i][2]));
    Vec3 w(std::stod(in[i][3]), std::stod(in[i][4]), std::stod(in[i][5]));
    hanCushionImpact(ball, 0.00925, NAN, NAN, v, w, cushionNormal(*cushionFromName(in[i][0])));
    const auto& r = rows[size_t(i + 1)];
    REQUIRE(r.size() == 8);
    CHECK(r[0] == std::to_string(i + 1));
    CHECK(r[1] == in[i][0]);
    CHECK(std::stod(r[2]) == v.x());
    CHECK(std::stod(r[3]) == v.y());
    CHECK(std::stod(r[4]) == w.x());
    CHECK(std::stod(r[5]) == w.y());
    CHECK(std::stod(r[6]) == w.z());
  }
  // docs/conventions.md §3's number: a spinless 1 m/s head-on hit comes back at about 0.50 m/s
  writeText(dir / "head.csv", "cushion,vx,vy,wx,wy,wz\nright,1,0,0,0,0\n");
  REQUIRE(test::runCli("law han2005 --states " + q(dir / "head.csv") + " --out " + q(dir / "head_out.csv")) == 0);
  CHECK(std::stod(readCsv((dir / "head_out.csv").string())[1][1]) == Approx(-0.50).margin(0.01));
  // the last row leaves the cushion: unchanged
  CHECK(std::stod(rows[5][2]) == -1.0);
  // --table match: the match balls and cushion height
  REQUIRE(test::runCli("law han2005 --table match --states " + q(dir / "in.csv") + " --out " + q(dir / "match.csv")) ==
          0);
  Vec2 v(0.4, 1.7);
  Vec3 w(-20, 5, 30);
  hanCushionImpact(BallSpec{0.03075, 0.210}, 0.00625, NAN, NAN, v, w, cushionNormal(Cushion::Top));
  auto mrows = readCsv((dir / "match.csv").string());
  CHECK(std::stod(mrows[2][3]) == v.y());
  CHECK(std::stod(mrows[2][6]) == w.z());
}

TEST_CASE("carom law --states applies ball-ball laws", "[physics][law_table][cli]") {
  auto dir = test::tempDir("law_states_ball");
  const double R = 0.03275;
  std::ostringstream s;
  s.precision(17);
  s << "vx1,vy1,wx1,wy1,wz1,vx2,vy2,wx2,wy2,wz2,x1,y1,x2,y2,tag\n";
  s << "1.0,0.5,-15,30,20,0,0,0,0,0,1.0,0.6," << 1.0 + 2 * R << ",0.6,x\n";
  s << "0.8,-0.3,0,0,0,-0.2,0.1,3,4,5,0.5,0.5," << 0.5 + 2 * R * std::cos(0.4) << "," << 0.5 + 2 * R * std::sin(0.4)
    << ",y\n";
  writeText(dir / "in.csv", s.str());
  for (const char* name : {"han2005_ball", "ball_friction_constant", "ball_friction_alciatore"}) {
    INFO(name);
    const std::string out = (dir / (std::string(name) + ".csv")).string();
    REQUIRE(test::runCli(std::string("law ") + name + " --states " + q(dir / "in.csv") + " --out '" + out + "'") == 0);
    const ImpactLaw law = makeImpactLaw(name);
    auto in = readCsv((dir / "in.csv").string());
    auto rows = readCsv(out);
    REQUIRE(rows.size() == 3);
    CHECK(rows[0] == in[0]);
    for (size_t i = 1; i < 3; ++i) {
      auto d = [&](size_t k) { return std::stod(in[i][k]); };
      BallState b1, b2;
      b1.v = {d(0), d(1)}, b1.w = {d(2), d(3), d(4)};
      b2.v = {d(5), d(6)}, b2.w = {d(7), d(8), d(9)};
      b1.p = {d(10), d(11)}, b2.p = {d(12), d(13)};
      law.ballBall(b1, b2);
      const double want[10] = {b1.v.x(), b1.v.y(), b1.w.x(), b1.w.y(), b1.w.z(),
                               b2.v.x(), b2.v.y(), b2.w.x(), b2.w.y(), b2.w.z()};
      for (size_t k = 0; k < 10; ++k) CHECK(std::stod(rows[i][k]) == want[k]);
      for (size_t k = 10; k < 15; ++k) CHECK(rows[i][k] == in[i][k]);
    }
  }
}

TEST_CASE("carom law --states rejects bad rows and writes nothing", "[physics][law_table][cli]") {
  auto dir = test::tempDir("law_states_bad");
  const std::string good = "cushion,vx,vy,wx,wy,wz\nright,1,0.2,0,0,0\n";
  const std::pair<std::string, std::string> cases[] = {
      {good + "left,nan,0,0,0,0\n", ":3"},
      {good + "middle,1,0,0,0,0\n", "unknown cushion"},
      {good + "top,1,0,0,0\n", ":3"},
      {good + "top,1,0,0,0,0,7\n", "expected 6 cells"},
      {good + "top,1,,0,0,0\n", "column vy"},
      {good + "top,1,inf,0,0,0\n", "finite"},
      {"cushion,vx,vy,wx,wy\nright,1,0,0,0\n", "missing column \"wz\""},
  };
  int k = 0;
  for (const auto& [text, message] : cases) {
    INFO(text);
    const auto in = dir / ("bad" + std::to_string(k) + ".csv");
    const auto out = dir / ("out" + std::to_string(k) + ".csv");
    const auto err = dir / ("err" + std::to_string(k) + ".txt");
    writeText(in, text);
    CHECK(test::runCli("law han2005 --states " + q(in) + " --out " + q(out), "/dev/null", err.string()) == 1);
    CHECK_FALSE(std::filesystem::exists(out));
    const std::string e = test::slurp(err.string());
    CHECK(e.find(message) != std::string::npos);
    CHECK(std::count(e.begin(), e.end(), '\n') == 1);  // one line
    ++k;
  }
  // no temporary files left behind
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files += entry.path().filename().string().rfind("out", 0) == 0;
  CHECK(files == 0);
  // a ball law wants its own columns; a cushion file is refused
  writeText(dir / "c.csv", good);
  CHECK(test::runCli("law ball_friction_constant --states " + q(dir / "c.csv") + " --out " + q(dir / "o.csv")) == 1);
  // unknown law, unknown parameter, both modes or none
  CHECK(test::runCli("law nosuchlaw --states " + q(dir / "c.csv") + " --out " + q(dir / "o.csv")) == 1);
  CHECK(test::runCli("law han2005 --param mu_x=1 --states " + q(dir / "c.csv") + " --out " + q(dir / "o.csv")) == 1);
  // both modes or none is a usage error (exit 2)
  CHECK(test::runCli("law han2005 --sweep --states " + q(dir / "c.csv") + " --out " + q(dir / "o.csv")) == 2);
  CHECK(test::runCli("law han2005 --out " + q(dir / "o.csv")) == 2);
  CHECK_FALSE(std::filesystem::exists(dir / "o.csv"));
}

TEST_CASE("carom law --sweep tabulates and plots laws side by side", "[physics][law_table][cli]") {
  auto dir = test::tempDir("law_sweep");
  REQUIRE(test::runCli("law han2005,mathavan2010 --sweep --speed 0.5,1,2 --angles 0:85:5 "
                       "--spins -1,0,1 --out " +
                       q(dir / "c.csv") + " --plot " + q(dir / "c.svg")) == 0);
  auto rows = readCsv((dir / "c.csv").string());
  REQUIRE(rows.size() == 1 + 2 * 3 * 3 * 18);
  CHECK(rows[0] ==
        std::vector<std::string>{"law", "speed", "side", "top", "incidence_deg", "rebound_deg", "rebound_speed", "vx",
                                 "vy", "wx", "wy", "wz"});
  CHECK(rows[1][0] == "han2005");
  CHECK(rows.back()[0] == "mathavan2010");
  // the spinless head-on han2005 row at 1 m/s: docs/conventions.md §3's 0.50 m/s, straight back
  bool found = false;
  for (const auto& r : rows)
    if (r[0] == "han2005" && r[1] == "1" && r[2] == "0" && r[4] == "0") {
      CHECK(std::stod(r[6]) == Approx(0.50).margin(0.01));
      CHECK(std::stod(r[5]) == Approx(0.0).margin(1e-9));
      found = true;
    }
  CHECK(found);
  const std::string svg = test::slurp((dir / "c.svg").string());
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(svg.find("mathavan2010") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);

  // ball-ball: throw and cue deflection against the cut angle
  REQUIRE(test::runCli("law han2005_ball,ball_friction_constant,ball_friction_alciatore --sweep "
                       "--speed 1 --angles 0,30,60 --spins 0 --top 0,1 --out " +
                       q(dir / "b.csv") + " --plot " + q(dir / "b.svg")) == 0);
  rows = readCsv((dir / "b.csv").string());
  REQUIRE(rows.size() == 1 + 3 * 2 * 3);
  CHECK(rows[0] ==
        std::vector<std::string>{"law", "speed", "side", "top", "cut_deg", "throw_deg", "object_speed",
                                 "cue_deflection_deg", "cue_speed"});
  for (const auto& r : std::vector(rows.begin() + 1, rows.end())) {
    const double cut = std::stod(r[4]), throwDeg = std::stod(r[5]);
    if (r[0] == "han2005_ball" || cut == 0.0) CHECK(throwDeg == Approx(0.0).margin(1e-12));
    else CHECK((throwDeg > 1.0 && throwDeg < 5.0));
    // a stun cut without friction sends the cue ball along the tangent line (e close to 1)
    if (r[0] == "han2005_ball" && r[3] == "0" && cut > 0.0) CHECK(std::stod(r[7]) == Approx(90.0 - cut).margin(1.0));
  }
  // mixing kinds is refused
  CHECK(test::runCli("law han2005,han2005_ball --sweep --out " + q(dir / "x.csv")) == 1);
  CHECK_FALSE(std::filesystem::exists(dir / "x.csv"));
}

TEST_CASE("carom law's cushion output is what the evolver applies at a cushion impact", "[physics][law_table][cli]") {
  // one ball into the right cushion through the exact evolver; its state just before the first
  // cushion event, given to `carom law` (library and CLI), must come back as the state the
  // evolver continued with, bit for bit. The last case is a plastic hit (0.5 mm/s) with top spin:
  // its cloth slip would press it into the cushion, so the rail takes that spin (docs/physics.md)
  // — the rule the law table left out before.
  struct Case {
    const char* law;
    const char* vel;
    const char* spin;
    double x;
  };
  const double R = 0.03275, L = 2.54;
  const Case cases[] = {
      {"han2005", "[1.5, 0.4]", "[-20, 30, -60]", 2.3},  // side spin against, some top
      {"han2005", "[1.2, -0.7]", "[25, -40, 45]", 2.3},  // draw, running side
      {"mathavan2010", "[1.5, 0.4]", "[-20, 30, -60]", 2.3},
      {"han2005", "[0.0005, 0.2]", "[0, 60, 0]", L - R - 1e-8},  // plastic, slip into the rail
  };
  auto dir = test::tempDir("law_vs_evolver");
  for (const Case& c : cases) {
    INFO(c.law << " v " << c.vel << " w " << c.spin);
    const std::string effects =
        std::string(c.law) == "han2005" ? "" : std::string(R"(, "effects": [{"name": ")") + c.law + R"("}])";
    std::ostringstream json;
    json.precision(17);
    json << R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [)" << c.x << R"(, 0.6], "vel": )"
         << c.vel << R"(, "spin": )" << c.spin << R"(}],
               "physics": {"preset": "han2005")"
         << effects << R"(}})";
    const Scene sc = test::scene(json.str());
    const Simulation shot = test::run(sc);
    const Event* hit = nullptr;
    for (const Event& e : shot.events)
      if (e.type == EventType::BallCushion && !hit) hit = &e;
    REQUIRE(hit != nullptr);
    REQUIRE(hit->cushion == Cushion::Right);
    const BallState before = shot.stateBefore(sc.model, 0, hit->t), after = shot.stateAt(sc.model, 0, hit->t);

    // the library
    BallState b = before;
    makeImpactLaw(c.law).cushion(cushionNormal(Cushion::Right), b);
    CHECK(b.v == after.v);
    CHECK(b.w == after.w);
    CHECK(b.phase == after.phase);
    if (c.x > 2.4) {  // the plastic case took the rail spin: no w_y, no normal speed left
      CHECK(after.w.y() == 0.0);
      CHECK(after.v.x() == 0.0);
    }

    // the command line, through the states CSV
    std::ostringstream in;
    in.precision(17);
    in << "cushion,vx,vy,wx,wy,wz\nright," << before.v.x() << ',' << before.v.y() << ',' << before.w.x() << ','
       << before.w.y() << ',' << before.w.z() << '\n';
    writeText(dir / "in.csv", in.str());
    REQUIRE(test::runCli(std::string("law ") + c.law + " --states " + q(dir / "in.csv") + " --out " +
                         q(dir / "out.csv")) == 0);
    const auto rows = readCsv((dir / "out.csv").string());
    REQUIRE(rows.size() == 2);
    CHECK(std::stod(rows[1][1]) == after.v.x());
    CHECK(std::stod(rows[1][2]) == after.v.y());
    CHECK(std::stod(rows[1][3]) == after.w.x());
    CHECK(std::stod(rows[1][4]) == after.w.y());
    CHECK(std::stod(rows[1][5]) == after.w.z());
  }
}
