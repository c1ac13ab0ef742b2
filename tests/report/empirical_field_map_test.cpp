// field.png's draw list: one arrow per bin with windows, one ring per hotspot (no GL).
#include <catch2/catch.hpp>

#include "carom/report/empirical_field_map.h"
#include "fixtures.h"

using namespace carom;

TEST_CASE("field map: one arrow per bin with windows, faded when few, a ring per hotspot", "[render][figures]") {
  const Model model =
      test::scene(R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [1, 0.5]}]})").model;
  MotionField f;
  f.binW = model.table.length / 32, f.binH = model.table.width / 16;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 32; ++i) {
      FieldBin b;
      b.x = (i + 0.5) * f.binW, b.y = (j + 0.5) * f.binH;
      b.samples = (i + j) % 3;  // a third empty, a third with one window, a third with two
      if (i == 5 && j == 5) b.samples = 9;
      b.a = Vec2(0.01 * (i % 4), -0.005 * (j % 3));
      f.bins.push_back(b);
    }
  int withSamples = 0;
  for (const FieldBin& b : f.bins) withSamples += b.samples > 0;
  f.uniform = Vec2(0.02, 0.0);
  f.hotspots = {Hotspot{1.2, 0.6, 0.05, 0.12, true, 0.0008, 8.0, 10},
                Hotspot{0.5, 0.3, 0.04, 0.09, false, 0.0005, 6.5, 7}};
  FieldMapTuning tu;
  const FieldMapFigure m = fieldMapFigure(f, model, tu);
  CHECK(m.arrows == withSamples);
  CHECK(m.faded == withSamples - 1);  // every bin but (5, 5) has fewer than 3 windows
  CHECK(m.hotspots == 2);
  int rings = 0, ranks = 0;
  for (const render::Marker& k : m.list.markers)
    rings += k.shape == render::MarkerShape::Cross && k.space == render::Space::Table;
  for (const render::Label& l : m.list.labels)
    ranks += l.space == render::Space::Table && (l.text == "1" || l.text == "2");
  CHECK(rings == 2);
  CHECK(ranks == 2);
  // table-space arrows: one shaft (two points) per bin, and the uniform part's
  int shafts = 0;
  for (const render::Polyline& l : m.list.lines) shafts += l.space == render::Space::Table && l.points.size() == 2;
  CHECK(m.uniformArrow);
  CHECK(shafts == withSamples + 1);
  // a uniform part too short to see is a dot alone
  f.uniform = Vec2(1e-6, 0.0);
  CHECK(!fieldMapFigure(f, model, tu).uniformArrow);
  // an arrow's length is proportional to its bin's residual: |a| x metresPerAccel
  CHECK(m.metresPerAccel > 0);
  CHECK(m.scaleValue > 0);
  REQUIRE(m.list.table);
}
