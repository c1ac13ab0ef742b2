// The neutral draw list: what a picture shows, in table metres or pixels, with no GL in sight.
// Builders (shot_drawing.h, the comparison reports) fill it; the Renderer turns it into pixels.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "carom/core/vec.h"
#include "carom/render/image.h"
#include "carom/table/table.h"

namespace carom::render {

// Linear-light-free sRGB colour with straight alpha, each channel 0..1.
struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
  static Rgba hex(unsigned rgb, float alpha = 1.0f) {
    return {float((rgb >> 16) & 0xff) / 255.0f, float((rgb >> 8) & 0xff) / 255.0f, float(rgb & 0xff) / 255.0f, alpha};
  }
  Rgba withAlpha(float alpha) const { return {r, g, b, alpha}; }
};

// Where coordinates live: the table frame (x, y in m, drawn on the plane at height z) or the
// image (u, v in px from the top-left, v down).
enum class Space { Table, Pixel };

// How a line is stroked. Widths and dash lengths are in pixels whatever the Space.
struct LineStyle {
  Rgba colour;
  float width = 2.0f;     // px
  float dash = 0.0f;      // px drawn, 0 = solid
  float gap = 0.0f;       // px skipped between dashes
  Rgba halo{0, 0, 0, 0};  // drawn beneath, `haloWidth` px wider on each side (a = 0: none)
  float haloWidth = 0.0f;
};

struct Polyline {
  std::vector<Vec2> points;
  LineStyle stroke;
  Space space = Space::Table;
  double z = 0.0;  // height of the plane the points lie in (Space::Table), m
};

enum class MarkerShape { Circle, Ring, Square, Diamond, Triangle, Cross };

struct Marker {
  Vec2 p = Vec2::Zero();
  MarkerShape shape = MarkerShape::Circle;
  float size = 10.0f;  // outer diameter, px
  Rgba fill;           // Ring and Cross use `fill` as the stroke colour
  Rgba outline{0, 0, 0, 0};
  float outlineWidth = 0.0f;  // px
  Space space = Space::Table;
  double z = 0.0;
};

// A marker of `shape`, `size` px across, at p (m on the plane at height 0 for Space::Table, px
// for Space::Pixel; set `z` for another plane), filled (Ring, Cross: stroked) with `fill` and
// outlined `outlineWidth` px wide in `outline` (none by default).
inline Marker makeMarker(MarkerShape shape, const Vec2& p, float size, const Rgba& fill, Space space = Space::Table,
                         const Rgba& outline = {0, 0, 0, 0}, float outlineWidth = 0.0f) {
  Marker m;
  m.p = p;
  m.shape = shape;
  m.size = size;
  m.fill = fill;
  m.outline = outline;
  m.outlineWidth = outlineWidth;
  m.space = space;
  return m;
}

enum class Align { Start, Centre, End };

// A line of text. In Space::Table the anchor is projected and `offset` (px) added.
struct Label {
  std::string text;
  Vec2 p = Vec2::Zero();
  Vec2 offset = Vec2::Zero();  // px, added after projection
  Space space = Space::Table;
  double z = 0.0;
  float size = 16.0f;  // em size, px
  bool bold = false;
  Rgba colour{1, 1, 1, 1};
  Rgba halo{0, 0, 0, 0};  // outline of about size / 10 px (a = 0: none)
  Align hAlign = Align::Start;
  Align vAlign = Align::End;  // End: anchor on the baseline; Start: top; Centre: middle
  bool movable = false;       // placeLabels (label_placement.h) may move it around its anchor to keep
                              // it off the lines, markers and balls
};

// A label placed in pixels (figure text: titles, legends, captions).
inline Label pixelLabel(const std::string& text, Vec2 p, float size, Rgba colour, Align h = Align::Start,
                        Align v = Align::End, bool bold = false) {
  Label l;
  l.text = text;
  l.p = p;
  l.space = Space::Pixel;
  l.size = size;
  l.bold = bold;
  l.colour = colour;
  l.hAlign = h;
  l.vAlign = v;
  return l;
}

// A ball drawn as a shaded sphere with markings that turn with q.
struct BallDraw {
  Vec2 p = Vec2::Zero();      // centre, m (drawn at height R)
  Quat q = Quat::Identity();  // orientation body -> table
  double R = 0.03275;         // radius, m
  Rgba colour;                // base colour (alpha < 1: see-through)
  Rgba markColour;            // colour of the markings on the body axes (a = 0: none)
  bool shadow = true;
  bool outline = false;  // a ghost (a start position, kGhostAlpha): a flat see-through disc of
                         // opacity colour.a inside a solid rim of the ball's colour
};

// Colours and proportions of the table (m beyond the nose line, heights above the cloth).
struct TableStyle {
  Rgba cloth = Rgba::hex(0x2a6cb0);    // bed
  Rgba cushion = Rgba::hex(0x22609f);  // cushion top (cloth-covered)
  Rgba noseLine = Rgba::hex(0xdce8f5, 0.85f);
  Rgba rail = Rgba::hex(0x6b3f22);  // wood
  Rgba railEdge = Rgba::hex(0x3e2312);
  Rgba diamond = Rgba::hex(0xf2efe6);
  double cushionWidth = 0.050;  // nose to rail, m
  double railWidth = 0.110;     // wooden rail, m
  double diamondSize = 0.026;   // diamond inlay, tip to tip along the rail, m
  float noseLineWidth = 1.25f;  // px
  double border() const { return cushionWidth + railWidth; }
  // distance of the diamonds from the nose line (middle of the wooden rail), m
  double diamondOffset() const { return cushionWidth + 0.5 * railWidth; }
};

struct TableDraw {
  Table table;
  double noseHeight = 0.042;  // height of the cushion nose above the cloth (R + eps), m
  TableStyle style;
  bool visible = true;    // false: only the nose line (for drawing onto a video frame)
  bool noseOnly = false;  // draw the nose outline even when invisible
};

struct DrawList {
  Rgba clear = Rgba::hex(0xffffff);         // background where nothing is drawn
  std::shared_ptr<const Image> background;  // stretched over the whole image when set
  std::optional<TableDraw> table;
  std::vector<BallDraw> balls;
  std::vector<Polyline> lines;         // drawn over the table, beneath the balls, in order
  std::vector<Marker> markers;         // over the lines
  std::vector<Label> labels;           // on top of everything
  std::vector<Polyline> overlayLines;  // Space::Pixel decorations over the balls (legends)
  std::vector<Marker> overlayMarkers;

  void add(Polyline l) { lines.push_back(std::move(l)); }
  void add(Marker m) { markers.push_back(std::move(m)); }
  void add(Label l) { labels.push_back(std::move(l)); }
  void add(BallDraw b) { balls.push_back(std::move(b)); }
};

// Width of `text` at em size `size` px in the renderer's font (no GL needed), px.
double textWidth(const std::string& text, float size, bool bold = false);

}  // namespace carom::render
