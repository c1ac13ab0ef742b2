// The comparison's error figure from a comparison made by hand: sparse samples are points, a
// long gap breaks a line, the legend says RMSE, every event line is labelled.
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/render/compare_figures.h"

using namespace carom;

namespace {
Event event(double t, EventType type) {
  Event e;
  e.t = t;
  e.type = type;
  return e;
}

Comparison comparison() {
  Comparison c;
  c.ids = {"white", "yellow", "red"};
  c.noiseFloor = 0.0005;
  c.threshold = 0.002;
  c.timeOffset = 0.1;
  BallErrors w;  // dense, with a 0.5 s gap where the ball sat still
  w.ball = "white";
  w.rmse = 0.0123;
  for (int i = 0; i < 20; ++i) w.t.push_back(0.02 * i), w.err.push_back(0.001 * (1 + i));
  for (int i = 0; i < 20; ++i) w.t.push_back(0.9 + 0.02 * i), w.err.push_back(0.02);
  BallErrors y;  // a ball at rest in the data: its first and last rows only
  y.ball = "yellow";
  y.rmse = 0.004;
  y.t = {0.0, 1.5};
  y.err = {0.0002, 0.006};
  c.balls = {w, y};
  EventMatch both;
  both.measured = event(0.2, EventType::BallCushion);
  both.simulated = event(0.12, EventType::BallCushion);
  both.label = "1st cushion of white (top)";
  EventMatch dataOnly;
  dataOnly.measured = event(0.5, EventType::BallBall);
  dataOnly.label = "white hits yellow";
  EventMatch modelOnly;
  modelOnly.simulated = event(0.6, EventType::BallCushion);
  modelOnly.label = "2nd cushion of white (left)";
  c.events = {both, dataOnly, modelOnly};
  Divergence d;
  d.event = "1st cushion of white (top)";
  d.eventTime = 0.2;
  d.match = 0;
  d.t = 0.3;
  c.firstDivergence = d;
  return c;
}
}  // namespace

TEST_CASE("the error figure draws sparse samples as points and labels every event", "[plot]") {
  const plot::Figure f = render::errorFigure(comparison());
  CHECK(f.y.scale == plot::AxisScale::Log);
  CHECK(f.y.label.find("mm") != std::string::npos);
  CHECK(f.x.label.find("(s)") != std::string::npos);
  REQUIRE(f.series.size() == 2);
  // white: a line broken once at the 0.5 s gap; values in mm
  const plot::Series& w = f.series[0];
  CHECK(w.style == plot::SeriesStyle::Line);
  int breaks = 0;
  for (double v : w.y) breaks += std::isnan(v);
  CHECK(breaks == 1);
  CHECK(w.y.front() == Approx(1.0));
  CHECK(w.label == "white: RMSE 12.3 mm");
  // yellow: two samples are two points, never a line
  CHECK(f.series[1].style == plot::SeriesStyle::Points);
  CHECK(f.series[1].label.find("RMSE") != std::string::npos);
  // the noise floor and threshold lines, then one labelled line per event
  int vertical = 0;
  bool floor = false, diverges = false, dataOnly = false, modelOnly = false;
  for (const plot::RefLine& r : f.refs) {
    CHECK_FALSE(r.label.empty());
    if (r.direction == plot::RefDirection::Horizontal) {
      floor |= r.label.find("noise floor 0.50 mm") != std::string::npos && r.value == Approx(0.5);
      continue;
    }
    ++vertical;
    diverges |= r.label == "diverges after: 1st cushion of white (top)" && r.value == Approx(0.2);
    dataOnly |= r.label == "white hits yellow (data only)" && r.value == Approx(0.5);
    // a model-only event sits at its simulated time on the measurement clock
    modelOnly |= r.label == "2nd cushion of white (left) (model only)" && r.value == Approx(0.7);
  }
  CHECK(vertical == 3);  // the divergence event is drawn once
  CHECK(floor);
  CHECK(diverges);
  CHECK(dataOnly);
  CHECK(modelOnly);
}
