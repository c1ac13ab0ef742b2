// Events read from the measured tracks themselves: cushion contacts and ball-ball contacts.
//
// Cushion: a local minimum of the distance between the centre and the contact line (R from the
// nose) closer than a margin, with the velocity component towards that cushion positive before
// and negative after (each a straight-line fit over `window` seconds on its side). The contact
// time is where the incoming line meets the contact line, averaged with the outgoing line's
// back-extrapolation; the contact point and its diamond come from the incoming line.
// Ball-ball: a local minimum of the centre distance below 2R plus a margin, with a velocity
// change of at least one ball; the time solves |p_b - p_a| = 2R on the incoming lines; the
// striker is the ball with the larger approach speed along the line of centres (docs/conventions.md §4).
// Failure modes: contacts closer in time than `window` blur into one fit (a corner gives two
// events only when both normal velocities flip); at very low frame rates a fast contact can
// fall between samples far from the margin and is missed.
#pragma once
#include <string>
#include <vector>

#include "carom/measure/track.h"
#include "carom/physics/events.h"
#include "carom/physics/model.h"

namespace carom {

struct DetectOptions {
  double window = 0.08;   // line-fit window on each side of a contact, s
  double margin = 0.015;  // distance margin beyond the contact, m (plus noise and motion terms)
  double minSpeed =
      0.01;  // least normal speed before and after a cushion contact, m/s (plus 4 sigma of the fitted speed)
  double minChange = 0.10;  // least velocity change of a ball-ball contact, m/s
};

// Measured events in time order (Event::ball indexes `ids`; speed = normal approach speed).
// `sigma` is the per-axis position noise (noise.h), used to widen margins and speed thresholds.
std::vector<Event> detectEvents(const Measurement& m, const Model& model, const std::vector<std::string>& ids,
                                double sigma, const DetectOptions& opt = {});

// Velocity of a track over [t0, t1] by a least-squares line (false when fewer than 2 samples).
bool trackVelocity(const Track& tr, double t0, double t1, Vec2& v, Vec2* pAtT0 = nullptr);

}  // namespace carom
