// The table: playing surface measured at the cushion noses, cushion names, diamonds (docs/conventions.md §1).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "carom/core/vec.h"

namespace carom {

// The four cushions. The table frame has its origin at the lower-left nose corner.
enum class Cushion { Bottom, Right, Top, Left };  // y = 0, x = L, y = W, x = 0
inline constexpr std::array<Cushion, 4> kCushions = {Cushion::Bottom, Cushion::Right, Cushion::Top, Cushion::Left};

// docs/conventions.md id: "bottom", "right", "top", "left".
const char* cushionName(Cushion c);
std::optional<Cushion> cushionFromName(std::string_view name);

// Horizontal unit vector from a ball centre towards the cushion.
Vec2 cushionNormal(Cushion c);

// Playing-surface size, m. Diamonds: 7 per long rail at x = kL/8, 3 per short rail at y = kW/4.
struct Table {
  std::string preset;    // name it came from ("han2005", "match" or "custom")
  double length = 2.54;  // L, along x, m
  double width = 1.27;   // W, along y, m

  // position along the rail of a contact at p (m), counted from the lower or left corner
  double alongRail(Cushion c, const Vec2& p) const;
  // the same in diamond units (L/8 per diamond on long rails, W/4 on short rails)
  double diamond(Cushion c, const Vec2& p) const;
  // the point on the nose line of cushion c at `diamonds` diamonds from its lower/left corner
  Vec2 diamondPoint(Cushion c, double diamonds) const;
};

}  // namespace carom
