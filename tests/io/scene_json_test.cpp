// Scene reader: presets, overrides, cue vocabulary, and the errors a user sees.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "carom/core/error.h"
#include "fixtures.h"

using namespace carom;

namespace {
std::string errorOf(const std::string& json) {
  try {
    parseScene(json, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("presets and parameter overrides", "[io]") {
  Scene a = test::scene(R"({"table":{"preset":"match"},"balls":[{"id":"white","pos":[1,0.6]}]})");
  CHECK(a.model.table.length == 2.84);
  CHECK(a.model.table.width == 1.42);
  CHECK(a.model.ball.R == 0.03075);
  CHECK(a.model.ball.m == 0.210);
  CHECK(a.model.params.eps == 0.00625);
  Scene b = test::scene(R"({"balls":[{"id":"white","pos":[1,0.6]}],
     "physics":{"preset":"han2005","params":{"mu_cloth":0.2,"e_rail":0.8}}})");
  CHECK(b.model.table.length == 2.54);
  CHECK(b.model.params.eps == 0.00925);
  CHECK(b.model.params.mu_cloth == 0.2);
  CHECK(b.model.params.e_rail == 0.8);
  CHECK(std::isnan(b.model.params.mu_rail));
}

TEST_CASE("Han's cue points give the spin signs of docs/conventions.md §6", "[io][shot]") {
  auto struck = [](const std::string& cp, const std::string& stroke = "normal") {
    Scene s = test::scene(R"({"balls":[{"id":"white","pos":[1,0.6]}],
      "shot":{"ball":"white","speed":2,"aim_deg":0,"cue_point":")" +
                          cp + R"(","stroke":")" + stroke + R"("}})");
    return s.struck().balls[0];
  };
  BallState c = struck("C");
  CHECK(c.v.x() == Approx(2.0));
  CHECK(c.w.norm() == Approx(0.0).margin(1e-12));
  CHECK(struck("R").w.z() > 0);  // right side: counter-clockwise from above
  CHECK(struck("L").w.z() < 0);
  CHECK(struck("F").w.y() > 0);  // follow along +x: topspin
  CHECK(struck("D").w.y() < 0);  // draw
  CHECK(struck("RF").w.z() > 0);
  CHECK(struck("RF").w.y() > 0);
  CHECK(struck("LD").w.z() < 0);
  CHECK(struck("LD").w.y() < 0);
  // offsets: spin = 5 v h / (2 R) for a horizontal cue (r x P, I = 2/5 m R^2)
  const double R = 0.03275;
  CHECK(struck("F").w.y() == Approx(5.0 * 2.0 * 0.5 / (2.0 * R)));
  CHECK(struck("R").w.z() == Approx(5.0 * 2.0 * 0.5 / (2.0 * R)));
  CHECK(struck("RF").w.z() == Approx(5.0 * 2.0 * 0.5 * std::sqrt(0.5) / (2.0 * R)));
  // follow and draw strokes move the tip 0.25 R
  CHECK(struck("C", "follow").w.y() == Approx(5.0 * 2.0 * 0.25 / (2.0 * R)));
  CHECK(struck("C", "draw").w.y() == Approx(-5.0 * 2.0 * 0.25 / (2.0 * R)));
}

TEST_CASE("stroke force, impulse and cue speed set the ball speed", "[io][shot]") {
  auto speedOf = [](const std::string& key) {
    Scene s = test::scene(R"({"balls":[{"id":"white","pos":[1,0.6]}],
      "shot":{"ball":"white",)" +
                          key + R"(,"aim_deg":90}})");
    return s.struck().balls[0].v;
  };
  CHECK(speedOf(R"("impulse":0.46)").y() == Approx(2.0));
  CHECK(speedOf(R"("stroke_force":460)").y() == Approx(2.0));  // 1 ms contact
  CHECK(speedOf(R"("impulse":0.46)").x() == Approx(0.0).margin(1e-12));
  // a centre hit by a 0.54 kg cue, tip restitution 0.75: v = (1+e) V0 / (1 + m/M)
  CHECK(speedOf(R"("cue_speed":2.0)").norm() == Approx(1.75 * 2.0 / (1.0 + 0.230 / 0.54)));
}

TEST_CASE("bad scenes give one clear line naming the file and key", "[io]") {
  CHECK_THAT(errorOf("{\"balls\": [ {\"id\": \"w\" \n }"),
             Catch::Contains("s.json:2") && Catch::Contains("malformed JSON"));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[1,0.5]}],"physcs":{}})"),
             Catch::Contains("physcs") && Catch::Contains("did you mean \"physics\""));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[1,0.5],"spinn":[0,0,0]}]})"),
             Catch::Contains("balls[0].spinn") && Catch::Contains("\"spin\""));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w"}]})"), Catch::Contains("balls[0]") && Catch::Contains("\"pos\""));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[3,0.5]}]})"), Catch::Contains("off the table"));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"a","pos":[1,0.5]},{"id":"b","pos":[1.03,0.5]}]})"),
             Catch::Contains("overlap"));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[1,0.5]}],"physics":{"params":{"mu_cloth":-0.1}}})"),
             Catch::Contains("physics.params.mu_cloth") && Catch::Contains("outside"));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[1,0.5]}],"physics":{"params":{"mu_clot":0.1}}})"),
             Catch::Contains("did you mean \"mu_cloth\""));
  CHECK_THAT(errorOf(R"({"table":{"preset":"mach"},"balls":[{"id":"w","pos":[1,0.5]}]})"),
             Catch::Contains("unknown preset") && Catch::Contains("match"));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[1,0.5]}],"shot":{"ball":"w","speed":1,"cue_point":"RX"}})"),
             Catch::Contains("shot.cue_point") && Catch::Contains("unknown cue point"));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[1,0.5]}],"shot":{"ball":"x","speed":1}})"),
             Catch::Contains("shot.ball"));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[1,0.5]}],"shot":{"ball":"w"}})"), Catch::Contains("exactly one of"));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[1,0.5]},{"id":"w","pos":[2,0.5]}]})"),
             Catch::Contains("duplicate ball id"));
  CHECK_THAT(errorOf(R"({"balls":[{"id":"w","pos":[1,"a"]}]})"), Catch::Contains("balls[0].pos[1]"));
}

TEST_CASE("carom simulate writes both CSVs and leaves nothing behind on bad input", "[io][cli]") {
  auto dir = test::tempDir("simulate");
  const std::string scene = std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json";
  const std::string traj = (dir / "t.csv").string(), ev = (dir / "e.csv").string();
  REQUIRE(test::runCli("simulate " + scene + " --fps 100 --out " + traj + " --events " + ev,
                       (dir / "stdout").string()) == 0);
  std::string t = test::slurp(traj), e = test::slurp(ev), out = test::slurp((dir / "stdout").string());
  CHECK(t.rfind("t,ball,x,y,vx,vy,wx,wy,wz,phase\n", 0) == 0);
  CHECK(e.rfind("t,type,ball,other,x,y,diamond\n", 0) == 0);
  CHECK_THAT(e, Catch::Contains(",ball_cushion,white,bottom,"));
  CHECK_THAT(out, Catch::Contains("point:     yes"));
  // rows: 3 balls per frame at 100 fps
  size_t rows = size_t(std::count(t.begin(), t.end(), '\n')) - 1;
  CHECK(rows % 3 == 0);
  CHECK(rows > 3 * 100 * 5);

  const std::string bad = (dir / "bad.json").string();
  {
    std::FILE* f = std::fopen(bad.c_str(), "w");
    std::fputs(R"({"balls":[{"id":"w","pos":[9,0.5]}]})", f);
    std::fclose(f);
  }
  const std::string traj2 = (dir / "t2.csv").string();
  CHECK(test::runCli("simulate " + bad + " --out " + traj2, "/dev/null", (dir / "err").string()) == 1);
  std::string err = test::slurp((dir / "err").string());
  CHECK_THAT(err, Catch::Contains("bad.json") && Catch::Contains("off the table"));
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK_FALSE(std::filesystem::exists(traj2));
}
