// A plot::Figure through the renderer: the PNG has the figure's size, ink inside the axes where
// the series are drawn, and is written under its name only when complete.
#include <catch2/catch.hpp>

#include <filesystem>

#include "carom/plot/layout.h"
#include "carom/render/draw_list.h"
#include "carom/render/figure_png.h"
#include "carom/render/image.h"
#include "fixtures.h"

using namespace carom;
using namespace carom::render;

namespace {
Renderer& renderer() {
  static Renderer r;
  return r;
}

plot::Figure figure() {
  plot::Figure f;
  f.width = 420;
  f.height = 300;
  f.x.label = "time (s)";
  f.y.label = "error (mm)";
  f.y.scale = plot::AxisScale::Log;
  plot::Series s;
  s.label = "white";
  s.colour = 0xd55e00;
  s.width = 3.0;
  for (int i = 0; i <= 20; ++i) s.x.push_back(0.1 * i), s.y.push_back(1.0 + i);
  f.series = {s};
  f.refs.push_back({plot::RefDirection::Horizontal, 2.0, "noise floor", 0x1a7a1f, true, 1.5});
  return f;
}
}  // namespace

TEST_CASE("a figure drawn as pixels has its size and its series inside the axes", "[gl][plot]") {
  const plot::Figure f = figure();
  const Image img = drawFigure(renderer(), f);
  REQUIRE(img.width == 420);
  REQUIRE(img.height == 300);
  // the layout the PNG was drawn from: measured with the renderer's font
  const plot::FigureLayout L = plot::layoutFigure(
      f, [](const std::string& t, double size, bool bold) { return textWidth(t, float(size), bold); });
  // the corner of the picture is background, the series colour appears inside the axes only
  CHECK(img.at(2, 2)[0] == 255);
  int inside = 0, outside = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const uint8_t* p = img.at(i, j);
      const bool orange = p[0] > 180 && p[1] > 60 && p[1] < 130 && p[2] < 60;
      if (!orange) continue;
      const bool in = i >= L.x0 - 3 && i <= L.x1 + 3 && j >= L.y0 - 3 && j <= L.y1 + 3;
      // the legend's sample line is inside the axes too
      (in ? inside : outside) += 1;
    }
  CHECK(inside > 200);
  CHECK(outside == 0);
  // dark ink (frame, ticks, labels) beneath and left of the axes
  int ink = 0;
  for (int j = int(L.y1) + 4; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) ink += img.at(i, j)[0] < 100;
  CHECK(ink > 50);
}

TEST_CASE("writeFigurePng writes the PNG under its name only", "[gl][plot]") {
  const auto dir = test::tempDir("figure_png");
  const std::string path = (dir / "f.png").string();
  writeFigurePng(renderer(), figure(), path);
  const Image back = readImage(path);
  CHECK(back.width == 420);
  CHECK(back.height == 300);
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 1);
}

TEST_CASE("carom law --plot writes the sweep figure as SVG and PNG", "[gl][plot][cli]") {
  const auto dir = test::tempDir("law_plot_png");
  REQUIRE(test::runCli("law han2005,mathavan2010 --sweep --speed 1,2 --angles 0:80:10 --spins -1,0,1 --out " +
                       (dir / "c.csv").string() + " --plot " + (dir / "c.svg").string()) == 0);
  const std::string svg = test::slurp((dir / "c.svg").string());
  CHECK(svg.find("mathavan2010, side 1, top 0") != std::string::npos);
  CHECK(svg.find("V = 2 m/s") != std::string::npos);
  const Image png = readImage((dir / "c.png").string());
  CHECK(png.width == 2 * 560);
  CHECK(png.height > 2 * 380);
}

TEST_CASE("the SVG's text-width estimate is close to the renderer's font", "[plot]") {
  // the SVG is laid out with the estimate, the PNG with the font itself: labels land alike
  for (const char* s : {"position error |simulated - measured| (mm, log scale)", "2nd cushion of white (top)",
                        "noise floor 0.68 mm", "RMSE 12.3 mm", "0.001", "+ table_slope", "WMW iii"})
    for (bool bold : {false, true}) {
      INFO(s << (bold ? " bold" : ""));
      const double font = textWidth(s, 15.0f, bold), est = plot::estimateTextWidth(s, 15.0, bold);
      CHECK(est == Approx(font).epsilon(0.10));
    }
}
