// Contact sheets: a grid of frames of one shot with time stamps, and a legend beneath.
#pragma once
#include <string>
#include <vector>

#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"

namespace carom::render {

struct SheetOptions {
  int cols = 4, rows = 3;
  int tileWidth = 640;     // px; the tile height follows the table's aspect ratio
  int gutter = 12;         // px between tiles
  bool eventTimed = false;  // tiles at impacts (and start and rest) instead of evenly spaced
  ShotStyle style;
};

// Times (s) of the tiles: evenly from the start to rest, or at impacts.
std::vector<double> sheetTimes(const Shot& shot, int count, bool eventTimed);

Image contactSheet(Renderer& r, const Model& model, const Shot& shot, int cueBall,
                   const SheetOptions& opt = {});

// The whole shot in one figure, `width` px wide: the diagram of diagramDrawList on a white
// page, a legend beneath it and a one-line caption (may be empty) under that.
Image shotDiagram(Renderer& r, const Model& model, const Shot& shot, int cueBall, int width,
                  const std::string& caption, const ShotStyle& style = {});

}  // namespace carom::render
