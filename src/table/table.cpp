#include "carom/table/table.h"

namespace carom {

const char* cushionName(Cushion c) {
  switch (c) {
    case Cushion::Bottom: return "bottom";
    case Cushion::Right: return "right";
    case Cushion::Top: return "top";
    case Cushion::Left: return "left";
  }
  return "?";
}

std::optional<Cushion> cushionFromName(std::string_view name) {
  for (Cushion c : kCushions)
    if (name == cushionName(c)) return c;
  return std::nullopt;
}

Vec2 cushionNormal(Cushion c) {
  switch (c) {
    case Cushion::Bottom: return {0.0, -1.0};
    case Cushion::Right: return {1.0, 0.0};
    case Cushion::Top: return {0.0, 1.0};
    case Cushion::Left: return {-1.0, 0.0};
  }
  return {0.0, 0.0};
}

double Table::alongRail(Cushion c, const Vec2& p) const {
  return (c == Cushion::Bottom || c == Cushion::Top) ? p.x() : p.y();
}

double Table::diamond(Cushion c, const Vec2& p) const {
  return (c == Cushion::Bottom || c == Cushion::Top) ? p.x() / (length / 8.0) : p.y() / (width / 4.0);
}

Vec2 Table::diamondPoint(Cushion c, double diamonds) const {
  switch (c) {
    case Cushion::Bottom: return {diamonds * length / 8.0, 0.0};
    case Cushion::Top: return {diamonds * length / 8.0, width};
    case Cushion::Left: return {0.0, diamonds * width / 4.0};
    case Cushion::Right: return {length, diamonds * width / 4.0};
  }
  return {0.0, 0.0};
}

}  // namespace carom
