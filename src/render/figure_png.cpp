// A plot::Figure as pixels: the layout of plot/layout.h turned into the draw list's pixel-space
// lines, markers and labels (measured with the renderer's own font), then rendered.
#include "carom/render/figure_png.h"

#include "carom/plot/layout.h"
#include "carom/render/draw_list.h"
#include "carom/render/png.h"

namespace carom::render {
namespace {
Rgba colour(plot::Colour c) { return Rgba::hex(c); }

Polyline pixelLine(const plot::LaidLine& l) {
  Polyline p;
  for (const plot::Px& q : l.points) p.points.push_back(Vec2(q.x, q.y));
  p.space = Space::Pixel;
  p.stroke.colour = colour(l.colour);
  p.stroke.width = float(l.width);
  // the draw list dashes with one on-off pair
  if (l.dash.size() >= 2) p.stroke.dash = float(l.dash[0]), p.stroke.gap = float(l.dash[1]);
  return p;
}

Marker pixelMarker(const plot::LaidMarker& m) {
  Marker k;
  k.p = Vec2(m.centre.x, m.centre.y);
  k.space = Space::Pixel;
  k.size = float(m.size);
  k.fill = colour(m.colour);
  k.outline = Rgba::hex(0xffffff);
  k.outlineWidth = 0.8f;
  return k;
}

Align align(plot::HAlign h) {
  return h == plot::HAlign::Start ? Align::Start : h == plot::HAlign::Middle ? Align::Centre : Align::End;
}
Align align(plot::VAlign v) {
  return v == plot::VAlign::Top ? Align::Start : v == plot::VAlign::Middle ? Align::Centre : Align::End;
}

// a filled box as a stack of round-capped strokes (the draw list has no filled rectangle),
// with its outline on top
void addBox(DrawList& dl, const plot::LaidRect& r) {
  const double pen = 6.0, half = 0.5 * pen;
  for (double y = r.y0 + half; y < r.y1 - half + pen - 1e-9; y += pen - 1.0) {
    const double yy = std::min(y, r.y1 - half);
    Polyline p;
    p.points = {Vec2(r.x0 + half, yy), Vec2(r.x1 - half, yy)};
    p.space = Space::Pixel;
    p.stroke.colour = colour(r.fill).withAlpha(0.92f);
    p.stroke.width = float(pen);
    dl.overlayLines.push_back(std::move(p));
  }
  if (r.strokeWidth > 0) {
    Polyline o;
    o.points = {Vec2(r.x0, r.y0), Vec2(r.x1, r.y0), Vec2(r.x1, r.y1), Vec2(r.x0, r.y1), Vec2(r.x0, r.y0)};
    o.space = Space::Pixel;
    o.stroke.colour = colour(r.stroke);
    o.stroke.width = float(r.strokeWidth);
    dl.overlayLines.push_back(std::move(o));
  }
}

DrawList figureDrawList(const plot::FigureLayout& L) {
  DrawList dl;
  dl.clear = colour(L.background);
  for (const plot::LaidLine& l : L.dataLines) dl.add(pixelLine(l));
  for (const plot::LaidMarker& m : L.dataMarkers) dl.add(pixelMarker(m));
  for (const plot::LaidRect& r : L.boxes) addBox(dl, r);
  for (const plot::LaidLine& l : L.overLines) dl.overlayLines.push_back(pixelLine(l));
  for (const plot::LaidMarker& m : L.overMarkers) dl.overlayMarkers.push_back(pixelMarker(m));
  for (const plot::LaidText& t : L.texts) {
    Label l;
    l.text = t.text;
    l.p = Vec2(t.anchor.x, t.anchor.y);
    l.space = Space::Pixel;
    l.size = float(t.size);
    l.bold = t.bold;
    l.colour = colour(t.colour);
    if (t.halo) l.halo = Rgba::hex(0xffffff, 0.95f);
    l.hAlign = align(t.h);
    l.vAlign = align(t.v);
    dl.add(std::move(l));
  }
  return dl;
}

double measure(const std::string& text, double size, bool bold) { return textWidth(text, float(size), bold); }

void draw(Renderer& r, const plot::FigureLayout& L, Image& out) {
  // any camera will do: everything is in pixels; this one only fixes the image size
  const Camera cam = topDownCamera(Table{}, 0.1, L.width, L.height);
  r.render(figureDrawList(L), cam, out);
}
}  // namespace

void drawFigure(Renderer& r, const plot::Figure& fig, Image& out) { draw(r, plot::layoutFigure(fig, measure), out); }
void drawFigure(Renderer& r, const plot::FigureGrid& grid, Image& out) {
  draw(r, plot::layoutFigure(grid, measure), out);
}
Image drawFigure(Renderer& r, const plot::Figure& fig) {
  Image img;
  drawFigure(r, fig, img);
  return img;
}

void writeFigurePng(Renderer& r, const plot::Figure& fig, const std::string& path) {
  writePng(path, drawFigure(r, fig));
}
void writeFigurePng(Renderer& r, const plot::FigureGrid& grid, const std::string& path) {
  Image img;
  drawFigure(r, grid, img);
  writePng(path, img);
}
void writeFigurePng(const plot::Figure& fig, const std::string& path) {
  Renderer r;
  writeFigurePng(r, fig, path);
}
void writeFigurePng(const plot::FigureGrid& grid, const std::string& path) {
  Renderer r;
  writeFigurePng(r, grid, path);
}

}  // namespace carom::render
