// The table as triangles in the table frame (GL-free, so tests can read it).
#pragma once
#include <vector>

#include "carom/render/draw_list.h"

namespace carom::render {

struct MeshVertex {
  float pos[3];     // table frame, m
  float normal[3];  // unit
  float colour[4];  // sRGB, straight alpha
};

// Cloth bed (darkening a little under the cushion noses), cushion tops, cushion faces, wooden
// rails with their outer faces, and the diamonds; every triangle counter-clockwise seen from
// the side its normal points to.
std::vector<MeshVertex> tableMesh(const TableDraw& t);

// Centres of the diamonds on the rail tops, m: 7 per long rail at x = kL/8, 3 per short rail at
// y = kW/4 (docs/conventions.md §1), `TableStyle::diamondOffset()` outside the nose line.
std::vector<Vec3> diamondCentres(const TableDraw& t);

// Height of the rail top above the cloth, m.
double railHeight(const TableDraw& t);

}  // namespace carom::render
