// A plot::Figure drawn as pixels with the renderer's lines, markers and text: the PNG twin of
// plot::toSvg, from the same layout (plot/layout.h).
#pragma once
#include <string>

#include "carom/plot/figure.h"
#include "carom/render/image.h"
#include "carom/render/renderer.h"

namespace carom::render {

// Draws the figure (fig.width x fig.height px) or grid with `r` into `out` (resized).
void drawFigure(Renderer& r, const plot::Figure& fig, Image& out);
void drawFigure(Renderer& r, const plot::FigureGrid& grid, Image& out);
Image drawFigure(Renderer& r, const plot::Figure& fig);

// Writes the figure as a PNG under a temporary name, then renames it. The overloads without a
// Renderer create one (a GL context: reuse one Renderer when writing many figures).
void writeFigurePng(const plot::Figure& fig, const std::string& path);
void writeFigurePng(const plot::FigureGrid& grid, const std::string& path);
void writeFigurePng(Renderer& r, const plot::Figure& fig, const std::string& path);
void writeFigurePng(Renderer& r, const plot::FigureGrid& grid, const std::string& path);

}  // namespace carom::render
