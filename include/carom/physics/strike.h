// The cue strike (Han §2) as an instantaneous impulse along the cue (docs/cue-strike.md).
#pragma once
#include <optional>
#include <string>

#include "carom/physics/model.h"
#include "carom/physics/state.h"

namespace carom {

// Han's stroke methods; follow and draw move the tip a further 0.25 R up or down.
enum class Stroke { Normal, Draw, Follow };

// A strike in physical terms. Exactly one of speed / cueSpeed / impulse is set.
struct Strike {
  int ball = 0;                    // index of the struck ball
  double aimDeg = 0.0;             // direction of the stroke in the table plane, deg from +x (CCW)
  double side = 0.0;               // tip offset at the contact point, ball radii, + = right
  double height = 0.0;             // tip offset, ball radii, + = above the centre
  double elevationDeg = 0.0;       // cue elevation above the table plane, deg
  std::optional<double> speed;     // ball speed right after the strike, m/s
  std::optional<double> cueSpeed;  // cue speed just before impact, m/s (uses cue_mass, e_tip)
  std::optional<double> impulse;   // impulse along the cue, N s
};

// Han's nine cue points (C L R F D LF LD RF RD) as tip offsets (side, height) in radii:
// 0.5 R on the axes and 0.5 R along 45 degrees on the diagonals (docs/conventions.md §6).
// Returns false for an unknown name.
bool cuePointOffset(const std::string& name, double& side, double& height);

// Han's "stroke force" (N) is read as the mean force over a 1 ms tip contact: impulse = F * 1e-3.
inline constexpr double kTipContactTime = 1e-3;  // s

// The velocity and spin the strike gives the ball (replaces v and w; phase is classified).
// Throws InputError (with `where`) for a tip offset outside the ball (side^2 + height^2 >= 1).
void applyStrike(const Model& model, const Strike& strike, State& state, const std::string& where = "shot");

}  // namespace carom
