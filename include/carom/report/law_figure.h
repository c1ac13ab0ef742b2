// The figure of an impact-law sweep (what `carom law --plot` writes): one row of panels per
// approach speed, the outgoing angle and the outgoing speed (cushion) or the object ball's throw
// and the cue ball's deflection (ball-ball) against the incidence / cut angle; a colour per
// spin, a dash pattern per law, so laws sit side by side.
#pragma once
#include <vector>

#include "carom/physics/law_table.h"
#include "carom/plot/figure.h"

namespace carom {

plot::FigureGrid lawSweepFigure(LawKind kind, const std::vector<SweepRow>& rows);

}  // namespace carom
