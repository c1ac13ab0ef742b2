// The figure descriptions of `carom empirical` carry the series the figures promise, with the
// data behind them (empirical_figures.h).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "carom/report/empirical_figures.h"
#include "carom/physics/impact.h"
#include "fixtures.h"

using namespace carom;

namespace {
const plot::Series* seriesStarting(const plot::Figure& f, const std::string& prefix) {
  for (const plot::Series& s : f.series)
    if (s.label.rfind(prefix, 0) == 0) return &s;
  return nullptr;
}

// a hand-made result: n cushion contacts (one with a side not read), ball contacts, windows
EmpiricalResult handMade(int n) {
  EmpiricalResult r;
  ShotEmpirics s;
  s.name = "001";
  for (int i = 0; i < n; ++i) {
    MeasuredCushionContact k;
    k.in.ok = k.out.ok = true;
    k.in.sigma = k.out.sigma = 0.01;
    k.vnIn = 0.3 + 0.1 * i;
    k.ratio = 0.7 + 0.001 * i;
    k.ratioModel = 0.68;
    k.angleIn = 0.02 * i;
    k.angleOut = 0.018 * i;
    k.angleOutModel = 0.017 * i;
    k.out.v = Vec2(0.5, 0.1);
    k.e = 0.8 + 0.002 * i;
    k.eSigma = 0.01;
    s.cushions.push_back(k);
  }
  MeasuredCushionContact bad;  // a contact whose outgoing side was not read: no dot
  bad.in.ok = true;
  s.cushions.push_back(bad);
  for (int i = 0; i < 5; ++i) {
    BallContact b;
    b.cut = (10.0 + 12.0 * i) * M_PI / 180.0;
    b.throwAngle = 0.01 * i;
    b.throwModel = 0.0;
    b.strikerIn.v = Vec2(1.5, 0.0);
    b.objectOut.v = Vec2(0.8, 0.3);
    s.balls.push_back(b);
  }
  for (int i = 0; i < 7; ++i) {
    RollingWindow w;
    w.v = Vec2(0.2 + 0.1 * i, 0.0);
    w.a = Vec2(-0.1, 0.0);
    w.sigmaA = 0.01;
    s.windows.push_back(w);
  }
  r.shots.push_back(s);
  return r;
}
}  // namespace

TEST_CASE("empirical figures: rebound ratio, one dot per contact and Eq. 26 in closed form", "[diagnose][figures]") {
  const Model model =
      test::scene(R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [1, 0.5]}]})").model;
  EmpiricalResult r = handMade(12);
  r.lawsFitted = true;
  r.laws.e[0] = 0.8, r.laws.e[1] = 0.05, r.laws.e[2] = -0.01;
  const plot::FigureGrid g = reboundRatioFigure(r, model);
  REQUIRE(g.panels.size() == 2);
  const plot::Series* dots = seriesStarting(g.panels[0], "measured");
  const plot::Series* model0 = seriesStarting(g.panels[0], "model");
  REQUIRE(dots);
  REQUIRE(model0);
  CHECK(dots->x.size() == 12);  // the contact without an outgoing side is not drawn
  CHECK(dots->yErr.size() == 12);
  CHECK(model0->y.front() == Approx(0.68));
  CHECK(seriesStarting(g.panels[0], "median"));
  // Eq. 26 in the ratio panel, through Han's law on a rolling ball hitting head-on
  const plot::Series* hanRatio = seriesStarting(g.panels[0], "Han's law with Eq. 26");
  REQUIRE(hanRatio);
  for (double y : hanRatio->y) CHECK((y > 0.0 && y < 1.0));
  CHECK(seriesStarting(g.panels[0], "the fitted e(v_n)"));
  // Eq. 26 at 3 speeds, and the fitted law
  const plot::Series* han = seriesStarting(g.panels[1], "Han Eq. 26");
  REQUIRE(han);
  for (double v : {0.4, 0.8, 1.2}) {
    size_t i = 0;
    while (i + 1 < han->x.size() && han->x[i] < v - 1e-9) ++i;
    REQUIRE(han->x[i] == Approx(v).margin(0.02));
    CHECK(han->y[i] == Approx(0.39 + 0.257 * han->x[i] - 0.044 * han->x[i] * han->x[i]));
  }
  CHECK(hanRailRestitution(1.0) == Approx(0.603));
  const plot::Series* fit = seriesStarting(g.panels[1], "fitted");
  REQUIRE(fit);
  CHECK(fit->y.front() == Approx(0.8));
  CHECK(seriesStarting(g.panels[1], "inverted")->x.size() == 12);
  // without fitted laws: no fitted line
  r.lawsFitted = false;
  CHECK(!seriesStarting(reboundRatioFigure(r, model).panels[1], "fitted"));
}

TEST_CASE("empirical figures: a constant rail restitution is drawn as the model's e", "[diagnose][figures]") {
  const Model model = test::scene(R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [1, 0.5]}],
      "physics": {"preset": "han2005", "params": {"e_rail": 0.8}}})")
                          .model;
  const plot::FigureGrid g = reboundRatioFigure(handMade(12), model);
  const plot::Series* m = seriesStarting(g.panels[1], "model: constant e_rail = 0.800");
  REQUIRE(m);
  for (double y : m->y) CHECK(y == Approx(0.8));
  CHECK(seriesStarting(g.panels[1], "Han Eq. 26")->label.find("the model's law") == std::string::npos);
}

TEST_CASE("empirical figures: an absurd outlier is left out of the range and counted", "[diagnose][figures]") {
  const Model model =
      test::scene(R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [1, 0.5]}]})").model;
  EmpiricalResult r = handMade(30);
  r.shots[0].cushions[3].ratio = 40.0;
  const plot::FigureGrid g = reboundRatioFigure(r, model);
  CHECK(seriesStarting(g.panels[0], "measured")->x.size() == 29);
  CHECK(g.panels[0].title.find("(1 outside the range not shown)") != std::string::npos);
  // among few contacts nothing is left out
  r = handMade(12);
  r.shots[0].cushions[3].ratio = 40.0;
  CHECK(seriesStarting(reboundRatioFigure(r, model).panels[0], "measured")->x.size() == 12);
}

TEST_CASE("empirical figures: angle, throw and deceleration carry their reference curves", "[diagnose][figures]") {
  const Model model =
      test::scene(R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [1, 0.5]}]})").model;
  EmpiricalResult r = handMade(10);
  const plot::Figure a = reboundAngleFigure(r, model);
  CHECK(seriesStarting(a, "measured")->x.size() == 10);
  const plot::Series* mirror = seriesStarting(a, "mirror");
  REQUIRE(mirror);
  CHECK(mirror->y.back() == mirror->x.back());

  // the frictionless han2005_ball law: no throw at any cut; ball_friction_constant: a throw
  r.lawsFitted = true;
  r.laws.muBall = 0.06;
  const plot::Figure t = throwFigure(r, model);
  CHECK(seriesStarting(t, "measured")->x.size() == 5);
  REQUIRE(seriesStarting(t, "frictionless"));
  const plot::Series* law = seriesStarting(t, "model (han2005_ball)");
  REQUIRE(law);
  for (double y : law->y) CHECK(std::abs(y) < 1e-9);
  CHECK(law->label.find("1.5 m/s rolling striker") != std::string::npos);
  const plot::Series* fit = seriesStarting(t, "fitted mu_ball");
  REQUIRE(fit);
  CHECK(fit->y[fit->y.size() / 2] > 0.5);  // degrees of throw at a 45 degree cut

  const plot::Figure d = decelerationFigure(r, model);
  CHECK(seriesStarting(d, "measured")->x.size() == 7);
  const plot::Series* md = seriesStarting(d, "model");
  REQUIRE(md);
  for (double y : md->y) CHECK(y == Approx(5.0 / 7.0 * model.params.M_R / (model.ball.m * model.ball.R)));
}

TEST_CASE("empirical figures: a motion law's drag is in the model's rolling deceleration", "[diagnose][figures]") {
  // a bed falling towards +x by slope s: a ball rolling along +x is pushed by 5/7 g s
  const Model model = test::scene(R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [1, 0.5]}],
      "physics": {"preset": "han2005", "effects": [{"name": "table_slope", "params": {"slope_x": 0.002}}]}})")
                          .model;
  CHECK(modelRollingDecel(model, 1.0) == Approx(model.rollDecel() - 5.0 / 7.0 * model.params.g * 0.002));
}

TEST_CASE("empirical figures: the throw figure without any ball-ball contact has a y axis", "[diagnose][empirical]") {
  // a frictionless ball-ball law and no contact: every value drawn is 0, and the ticks once
  // collapsed onto it (every label "0.000000000000")
  const Model model = test::scene(R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [1, 0.5]}],
                                      "physics": {"preset": "han2005"}})")
                          .model;
  const plot::Figure f = throwFigure(EmpiricalResult{}, model);
  REQUIRE(std::isfinite(f.y.min));
  REQUIRE(std::isfinite(f.y.max));
  CHECK(f.y.max - f.y.min >= 1.0);
  CHECK(f.y.min < 0.0);
  CHECK(f.y.max > 0.0);
}
