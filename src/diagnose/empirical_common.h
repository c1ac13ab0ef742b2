// Pieces the stages of the empirical analysis share (empirical.h); private to src/diagnose.
#pragma once
#include <vector>

#include "carom/diagnose/empirical.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/physics/cushion_geometry.h"
#include "carom/physics/events.h"

namespace carom::empirical {

// distance from the centre to the contact line of cushion c (R from the nose), m, >= 0 on the
// table: the physics' noseGap (cushion_geometry.h)
inline double contactDistance(const Model& model, Cushion c, const Vec2& p) {
  return noseGap(model.table, model.ball.R, c, p);
}

// a side of a corner contact measured by the joint fit of both contacts (the middle's velocity)
struct CornerSide {
  bool corner = false;  // the event is one of a corner's two contacts
  SideVelocity in, out;  // ok: this side is the corner's middle
};

// stage 0 (empirical_locate.cpp): the detected events with each cushion contact's time and point
// found from both sides at once, contacts detection missed added, rows of one contact merged,
// and corners fitted as one (`corners`: per returned event, the sides the corner fit measured)
std::vector<Event> locateCushionContacts(const Measurement& m, const std::vector<std::string>& ids,
                                         const std::vector<Event>& events, const Model& model, double sigma,
                                         const EmpiricalTuning& tu, std::vector<CornerSide>* corners = nullptr);

// stage 1 (empirical_contacts.cpp): one measured contact; `all` = every detected event of the shot;
// `joint` false: each side held to the located point on its own (cheaper; what the choice of the
// shot's cloth compares), true: both sides read at once with the contact time refined
MeasuredCushionContact measureCushionContact(const Track& tr, const Event& ev, const std::vector<Event>& all,
                                             const Model& model, double sigma, const EmpiricalTuning& tu,
                                             const CornerSide& corner = {}, bool joint = true);
// the model's outgoing velocity and Han's law inverted for contact k with its incoming spin k.wIn
void predictCushionContact(const Model& model, MeasuredCushionContact& k, const EmpiricalTuning& tu);
// k.flag from its readings: `side` (a side without a velocity), `ratio` (the normal rebound ratio
// outside [0, 1] by more than tu.flagSigmas of its sigma), `e` (a rebound Han's law gives with no e <= 1)
void flagCushionContact(MeasuredCushionContact& k, const EmpiricalTuning& tu);
// the model's throw and the inverted mu_ball for ball contact k with its incoming spins
void predictBallContact(const Model& model, BallContact& k);
BallContact measureBallContact(const Measurement& m, const Event& ev, const std::vector<Event>& all,
                               const std::vector<std::string>& ids, const Model& model, double sigma,
                               const EmpiricalTuning& tu);

// stage 2 (empirical_motion.cpp): the free runs of one ball and the local fits of their rolling parts
void measureFreeMotion(const Track& tr, int ball, const std::vector<Event>& all, const Model& model, double sigma,
                       const EmpiricalTuning& tu, ShotEmpirics& out);

// stage 3 (empirical_spin.cpp): the fitted strike's spin carried along each ball's measured
// contacts, replacing the rolling spin assumed at every cushion contact
void carryStrikeSpin(const Model& model, const InitialFit& fit, const EmpiricalTuning& tu, ShotEmpirics& out);

}  // namespace carom::empirical
