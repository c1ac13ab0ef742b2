// cue-ball squirt: with side spin the ball leaves at a small angle off the aim line, away from
// the side struck; the angle grows with the tip offset: alpha = squirt_k * side (rad)
#include <cmath>

#include "carom/physics/law.h"
#include "carom/physics/strike.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"squirt_k", 0.0, "rad", 0.0, 0.2, "squirt angle per unit tip offset (side in radii)"},
};

void apply(const Model&, const Strike& st, const double* p, BallState& b) {
  // right side (side > 0) sends the ball to the left of the aim: a counter-clockwise turn
  const double a = p[0] * st.side;
  const double c = std::cos(a), s = std::sin(a);
  b.v = Vec2(c * b.v.x() - s * b.v.y(), s * b.v.x() + c * b.v.y());
}
}  // namespace

extern const Law cue_squirt{
    .name = "cue_squirt",
    .summary = "squirt: the struck ball leaves squirt_k * side rad off the aim",
    .kind = LawKind::CueStrike,
    .params = kParams,
    .source = "Alciatore, 'Squirt', TP A-31 (2008): angle proportional to tip offset for small offsets",
    .shot = apply};
}  // namespace carom::laws
