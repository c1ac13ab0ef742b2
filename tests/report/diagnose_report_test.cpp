// The diagnosis ladder figure: RMSE per rung on a log axis with the noise floor clear of zero,
// written through the figure sink as ladder.svg and, with the renderer, ladder.png.
#include <catch2/catch.hpp>

#include <filesystem>

#include "carom/report/diagnose_report.h"
#include "carom/plot/layout.h"
#include "fixtures.h"

using namespace carom;

namespace {
Diagnosis ladder() {
  Diagnosis d;
  d.noiseFloor = 0.0004;
  d.baselineRmse = 0.25;
  d.verdict.kind = VerdictKind::Missing;
  d.verdict.set = {"table_slope"};
  Rung base;
  base.fit.rmse = 0.25;
  Rung slope;
  slope.laws = {"table_slope"};
  slope.fit.rmse = 0.0005;
  d.ladder = {base, slope};
  return d;
}
}  // namespace

TEST_CASE("the ladder figure is RMSE per rung on a log axis with the noise floor", "[plot][diagnose]") {
  const plot::Figure f = ladderFigure(ladder());
  CHECK(f.y.scale == plot::AxisScale::Log);
  REQUIRE(f.x.ticks.size() == 2);
  CHECK(f.x.ticks[0].label == "baseline");
  CHECK(f.x.ticks[1].label == "+ table_slope");
  REQUIRE(f.series.size() == 1);
  CHECK(f.series[0].y[0] == Approx(250.0));
  CHECK(f.series[0].y[1] == Approx(0.5));
  REQUIRE(f.refs.size() == 1);
  CHECK(f.refs[0].value == Approx(0.4));
  CHECK(f.refs[0].label == "noise floor 0.40 mm");
  // the floor sits well above the bottom of the axes: the axis reaches below it
  const plot::FigureLayout L = plot::layoutFigure(f);
  CHECK(L.yTicks.lo <= 0.1);
  CHECK(L.yTicks.hi >= 250.0);
}

TEST_CASE("the diagnosis report hands ladder.svg (and ladder.png with the renderer) to the figure sink",
          "[plot][diagnose]") {
  const auto dir = test::tempDir("diagnose_report_ladder");
  FigureSink sink;
  writeDiagnosisReport(dir.string(), ladder(), FitCase{}, "scene.json", "measured.csv", sink);
  const std::string svg = test::slurp((dir / "ladder.svg").string());
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(svg.find("+ table_slope") != std::string::npos);
  CHECK(svg.find("noise floor 0.40 mm") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "ladder.png") == FigureSink::drawsPng());
  const std::string md = test::slurp((dir / "report.md").string());
  CHECK(md.find(FigureSink::drawsPng() ? "(ladder.png)" : "(ladder.svg)") != std::string::npos);
}
