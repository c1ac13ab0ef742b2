// Contact sheets: a grid of frames of one shot, each tile captioned with its time (and, for
// event tiles, the event it shows), and a legend beneath.
#pragma once
#include <string>
#include <vector>

#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"

namespace carom::render {

struct SheetOptions {
  int cols = 4, rows = 3;
  int tileWidth = 640;       // px; the tile height follows the table's aspect ratio
  int gutter = 12;           // px between tiles
  bool eventTimed = false;   // tiles at the strike and the impacts instead of evenly spaced
  bool phaseEvents = false;  // with eventTimed: the phase changes too (slide_to_roll,
                             // roll_to_spin, spin_stop, stop)
  ShotStyle style;
};

// One tile of a sheet.
struct SheetTile {
  double t = 0.0;                // shot time of the frame, s (Simulation clock)
  std::string label;             // caption: "t = 1.39 s  white - bottom cushion", or "t = 1.390 s"
  std::vector<EventType> kinds;  // the events shown (empty for evenly spaced tiles)
  std::vector<Vec2> where;       // centre of the ball of each event, m (circled on the tile)
};

// What an event is, in words: "strike (white)", "white - bottom cushion", "white hits yellow",
// "white slide → roll", "white roll → spin", "white stops spinning", "white stops".
std::string eventCaption(const Simulation& shot, const Event& e);

// The tiles of a sheet of at most `count` tiles. Evenly spaced: `count` times from the strike to
// rest. Event-timed: the strike and every impact (with phaseEvents the phase changes too), events
// at one instant sharing a tile; when there are more than `count`, the strike and the impacts
// come first (an even choice of them, the first and last included, when they alone are too
// many), then an even choice of the phase changes in the tiles left. An event-timed sheet may have fewer tiles than `count`:
// tiles never show an instant at which nothing happens.
std::vector<SheetTile> sheetTiles(const Simulation& shot, int count, bool eventTimed, bool phaseEvents = false);

// The sheet: tiles of sheetTiles(shot, cols x rows, ...) filled row by row (rows left empty at
// the bottom are dropped), each with its caption above it on the page; on an event tile a
// magenta ring circles where each of its events happens.
Image contactSheet(Renderer& r, const Model& model, const Simulation& shot, int cueBall, const SheetOptions& opt = {});

// The whole shot in one figure, `width` px wide: the diagram of diagramDrawList on a white
// page, a legend beneath it, then a row with the one-line caption (may be empty) on the left
// and a metre scale bar on the right. Event labels are moved off the paths (placeLabels).
struct DiagramFigure {
  Camera camera;  // the whole picture
  DrawList list;
};
DiagramFigure diagramFigure(const Model& model, const Simulation& shot, int cueBall, int width,
                            const std::string& caption, const ShotStyle& style = {});
// The one-line caption `carom diagram` writes under the diagram: the scene's file name, the cue
// ball, its cushions, the balls it hit, the point and the rest time ("shot.json  ·  cue ball
// white  ·  cushions: bottom, right, top  ·  hit: red, yellow  ·  point  ·  rest at 4.21 s").
std::string shotCaption(const std::string& scenePath, const Model& model, const Simulation& shot, int cueBall);

// diagramFigure rendered
Image shotDiagram(Renderer& r, const Model& model, const Simulation& shot, int cueBall, int width,
                  const std::string& caption, const ShotStyle& style = {});

}  // namespace carom::render
