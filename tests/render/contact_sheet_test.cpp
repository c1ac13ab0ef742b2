// The diagram and the contact sheet as a reader sees them: a metre scale, event labels clear of
// the paths, legend entries that cannot be mistaken for each other, captioned sheet tiles.
#include <catch2/catch.hpp>

#include <cmath>

#include "carom/render/contact_sheet.h"
#include "carom/render/label_placement.h"
#include "carom/render/scale_bar.h"
#include "fixtures.h"

using namespace carom;
using namespace carom::render;

namespace {
const char* kThreeCushion = R"({
  "table": {"preset": "han2005"},
  "balls": [ {"id": "white", "pos": [0.60, 0.40]}, {"id": "yellow", "pos": [1.90, 0.95]},
             {"id": "red", "pos": [0.95, 0.32]} ],
  "shot": {"ball": "white", "stroke_force": 600, "aim_deg": 327, "cue_point": "LF"}
})";

Renderer& renderer() {
  static Renderer r;
  return r;
}

const Label* findLabel(const DrawList& dl, const std::string& text) {
  for (const Label& l : dl.labels)
    if (l.text == text) return &l;
  return nullptr;
}

// mean colour of the box [i0, i1) x [j0, j1)
Eigen::Vector3d meanColour(const Image& img, int i0, int j0, int i1, int j1) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  int n = 0;
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i, ++n) s += Eigen::Vector3d(img.at(i, j)[0], img.at(i, j)[1], img.at(i, j)[2]);
  return s / std::max(1, n);
}
}  // namespace

TEST_CASE("the diagram has a metre scale bar, a legend for its discs, and labels clear of the paths", "[render]") {
  Scene sc = test::scene(kThreeCushion);
  Simulation shot = test::run(sc);
  const DiagramFigure f = diagramFigure(sc.model, shot, sc.cueBall, 1600, "caption");
  // the scale: "0.5 m" (or "1 m") and a bar that long at the table's scale
  const double ppm = pixelsPerMetre(f.camera, Vec2(1.0, 0.6));
  const Label* half = findLabel(f.list, "0.5 m");
  const Label* one = findLabel(f.list, "1 m");
  REQUIRE((half || one));
  const double len = half ? 0.5 : 1.0;
  bool bar = false;
  for (const Polyline& l : f.list.overlayLines)
    bar |= l.points.size() == 4 && std::abs((l.points[2] - l.points[1]).norm() - len * ppm) < 1.0;
  CHECK(bar);
  // faded start and solid rest say what they are
  CHECK(findLabel(f.list, "start (faded)"));
  CHECK(findLabel(f.list, "rest"));
  // every event label keeps off the lines, markers, balls and other labels
  int movable = 0;
  for (size_t i = 0; i < f.list.labels.size(); ++i) {
    const Label& l = f.list.labels[i];
    if (!l.movable) continue;
    ++movable;
    INFO(l.text);
    CHECK(obstaclesTouched(f.list, f.camera, labelBox(l, f.camera), int(i)) == 0);
  }
  CHECK(movable >= 3);  // the cue ball's cushion contacts in diamonds
}

TEST_CASE("diagram pixels: the scale bar is drawn, a ball's legend swatch differs from a line style's",
          "[render][gl]") {
  Scene sc = test::scene(kThreeCushion);
  Simulation shot = test::run(sc);
  const DiagramFigure f = diagramFigure(sc.model, shot, sc.cueBall, 1000, "");
  const Image img = renderer().render(f.list, f.camera);
  // the bar: dark pixels along its middle
  const Label* bar = nullptr;
  for (const Label& l : f.list.labels)
    if (l.text == "0.5 m" || l.text == "1 m" || l.text == "20 cm") bar = &l;
  REQUIRE(bar);
  const Polyline* barLine = nullptr;
  for (const Polyline& l : f.list.overlayLines)
    if (l.points.size() == 4 && std::abs(l.points[1].x() - l.points[0].x()) < 1e-9) barLine = &l;
  REQUIRE(barLine);
  const int y = int(std::lround(barLine->points[1].y()));
  int dark = 0, span = 0;
  for (int i = int(barLine->points[1].x()) + 2; i < int(barLine->points[2].x()) - 2; ++i, ++span)
    dark += img.at(i, y)[0] < 80 && img.at(i, y)[1] < 80 && img.at(i, y)[2] < 80;
  CHECK(span > 50);
  CHECK(dark == span);
  // the swatch left of "white" and the one left of "rolling (solid)" do not look alike
  const Label* white = findLabel(f.list, "white");
  const Label* rolling = findLabel(f.list, "rolling (solid)");
  REQUIRE(white);
  REQUIRE(rolling);
  const int h = int(0.5 * white->size);
  auto swatch = [&](const Label* l) {
    const int x1 = int(l->p.x()) - 3, x0 = x1 - int(2.2 * l->size), yc = int(l->p.y());
    return meanColour(img, x0, yc - h, x1, yc + h);
  };
  CHECK((swatch(white) - swatch(rolling)).norm() > 60.0);
}

TEST_CASE("an event sheet captions every tile above it with its time and event", "[render][gl]") {
  Scene sc = test::scene(kThreeCushion);
  Simulation shot = test::run(sc);
  SheetOptions so;
  so.cols = 2;
  so.rows = 1;
  so.tileWidth = 240;
  so.eventTimed = true;
  const Image img = contactSheet(renderer(), sc.model, shot, sc.cueBall, so);
  // the caption strip above the first tile holds dark text on the page, the table below it
  const float capSize = std::max(13.0f, std::max(12.0f, 240.0f / 36.0f) * 1.1f);
  const int capH = int(std::lround(1.6 * capSize));
  int ink = 0;
  for (int j = so.gutter; j < so.gutter + capH; ++j)
    for (int i = so.gutter; i < so.gutter + 240; ++i) ink += img.at(i, j)[0] < 100 && img.at(i, j)[2] < 100;
  CHECK(ink > 30);
  // the first tile is the strike, the second the last impact, each with its place
  const std::vector<SheetTile> tiles = sheetTiles(shot, 2, true);
  REQUIRE(tiles.size() == 2);
  CHECK(tiles[0].label.find("strike") != std::string::npos);
  CHECK((tiles[1].label.find(" - ") != std::string::npos || tiles[1].label.find(" hits ") != std::string::npos));
  CHECK(tiles[1].where.size() == tiles[1].kinds.size());
  // a magenta ring circles each tile's event
  int magenta = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i)
      magenta += img.at(i, j)[0] > 200 && img.at(i, j)[1] < 90 && img.at(i, j)[2] > 170;
  CHECK(magenta > 40);
}
