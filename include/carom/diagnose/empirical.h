// The laws measured straight from the tracks, before any global fit (docs/empirical.md).
//
// Han (2005) found Eq. 26 and 27 by measuring rebounds on video; this module does the same on
// tracked shots. Per shot:
//  - contacts: the cushion and ball-ball contacts detectEvents() finds, each with the incoming
//    and outgoing centre velocity from a fit of the track on each side with the cloth's slide
//    and roll in it (fitContactSide, local_fit.h), the two sides of a cushion contact joined at
//    the contact line, and the model's prediction for the same incoming state (the spin carried
//    from the scene's strike along the ball's contacts, else rolling: empirical_spin.cpp);
//  - free motion: every run between contacts split into its sliding and rolling parts; on the
//    rolling part, local fits give the deceleration against speed and the residual acceleration
//    (measured minus the model's cloth deceleration) at each place on the table.
// Over all shots: the residual acceleration binned on the table, its uniform part read as a bed
// slope, and what is left searched for local residual forces (hotspots: a dip or a bump of the
// bed) by a matched filter (empirical_field.cpp); and, on request, simple laws fitted to the
// scatters (empirical_laws.cpp).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "carom/diagnose/fit.h"
#include "carom/diagnose/fit_initial.h"
#include "carom/measure/track.h"
#include "carom/physics/model.h"
#include "carom/physics/strike.h"

namespace carom {

// Tuning constants of the measurement, each with why it has its value.
struct EmpiricalTuning {
  // longest stretch of track fitted on each side of a contact, s: long enough for 1 mm noise
  // to average out (at 50 Hz, 12 samples), short enough that the spin the data do not show
  // changes little within it (0.16 and 0.32 s did worse on the synthetic tests)
  double contactWindow = 0.24;
  // stretch kept clear of a neighbouring contact of the same ball, s (two 120 fps frames)
  double contactGuard = 0.017;
  // a cushion contact's time is searched this far either side of the detected one, s (at least
  // three spacings): detection takes the first noisy local minimum of the distance within 15 mm
  // and more of the contact line, up to 50 ms early for a ball reaching it at 0.3 m/s
  double locateSpan = 0.08;
  // ... with the samples up to this much further (at least eight spacings) in the joint fit of
  // both sides, s: the quadratics near a contact hold for 0.1 s and more (the slide after it)
  double locateWindow = 0.1;
  // the joint fit's prior on each acceleration component, m/s^2: wider than any cloth's pull
  // (mu_cloth g = 0.68, real cloth up to 2.3 times it), so it only holds a side of few samples
  double locateAccelPrior = 2.0;
  // located rows of the same ball and cushion closer than this are one contact, s
  double mergeGap = 0.03;
  // contacts detection missed are sought where a ball comes within this (plus 3 noise sigmas)
  // of a contact line, m: a slow rebound the cloth turns stays within a few millimetres
  double missedMargin = 0.006;
  // ... and kept when the joint fit of both sides beats one quadratic (no contact) by more than
  // this many noise variances: its three extra numbers and the searched time cost about 10 on
  // pure noise; 36 is a 6-sigma improvement, which no stretch of a ball rolling past or along a
  // cushion reached on the synthetic shots
  double missedEvidence = 36.0;
  // two contacts of one ball on two cushions closer than this are a corner, fitted as one
  // (both times, the points and the velocity between), s: a separate fit of each leaves the side
  // between them a few samples after the guards (27 ms apart at 2 m/s: one sample at 50 Hz)
  double cornerGap = 0.08;
  // the corner fit searches each time this far around the located one (at least 3 spacings), s
  double cornerSpan = 0.012;
  // a reading outside the physical range by more than this many of its sigmas is flagged and
  // kept out of the law fits (3: noise alone crosses it for about one contact in 700)
  double flagSigmas = 3.0;
  // samples closer than this to the contact line (m) and within one spacing of the contact
  // are left out: the ball is on the nose there, and the tracker may merge it with the rail
  double noseGuard = 0.004;
  // the contact sides may slide at 0.6, 1.6, 2 or 2.4 times the model's mu_cloth g (a cloth the
  // model has wrong; real cloth is 1.8-2.3 times the preset) only when that lowers their residual
  // sum of squares (over the shot, clothScale) by more than this many noise variances: with the choice free, noise alone picked the wrong one and traded
  // it for the velocity (3 of 14 contacts off by 2-5 % or 2-3 deg on the synthetic tests); 9 is a
  // 3-sigma improvement for one extra choice
  double clothScalePenalty = 9.0;
  // the cloth the contact sides slide on, as a multiple of the model's mu_cloth g: 0 = chosen
  // once per shot (measureShot) among 0.6, 1, 1.6, 2 and 2.4 by the summed residual of all its
  // cushion contacts' sides, a scale other than 1 paying clothScalePenalty once; a cloth is the
  // table's, and a choice per side let noise pick a wrong one or keep the preset's on a cloth
  // twice it (rebounds' normal speed 10 % low)
  double clothScale = 0.0;
  // a contact tells mu (Han's law slid through it) only when sliding fits its rebound better than
  // sticking by more than this many variances of the velocity difference: 4 is a 2-sigma
  // improvement; below it noise alone made half the sticking contacts look sliding, at a mu just
  // under their threshold, and the fitted mu(theta) came out at half the truth
  double muSlideEvidence = 4.0;
  // the e(v_n) fit weighs each contact by 1 / (its e's sigma^2 + this^2): the floor stands for
  // the law's own scatter (0.02, a little under what one contact's e scatters by at 1 mm noise),
  // so well-read contacts share the weight and a loose slow rebound counts little
  double eScatterFloor = 0.02;
  // least sliding contacts (values of mu, not bounds) for a measured mu(theta): with fewer the
  // censored fit rests on one or two points and the bounds, and --fit keeps Han's Eq. 27
  int muMinSliding = 4;
  // a side fitted on its own (the cloth choice, a corner's outer side) is held to pass through
  // the contact's located point (locateCushionContacts) with this many noise sigmas of slack
  // along the cushion (both sides read at once meet at the point the incoming side, the outgoing
  // side and the contact line give)
  double contactAnchor = 1.0;
  // ... and this slack across it, m: the contact line lies R from the nose, which the table
  // gives (a real cushion's nose and the tracker's homography are good to about this)
  double contactLineSigma = 5e-4;
  // least samples on each side of a contact for a velocity (a line through 2 leaves no check)
  int minContactSamples = 3;
  // a run is cut this long after its starting contact and before its ending one, s
  double runGuard = 0.03;
  // slowest ball whose rolling motion is measured, m/s: slower balls are thinned out by the
  // tracker (2 mm rule) and the rolling resistance is no longer a small part of the motion
  double minSpeed = 0.08;
  // a window of the rolling part covers about this distance, m (and at least 0.4 s, at most
  // 1 s): an acceleration from positions has a standard error of about sigma sqrt(720 / n) / T^2
  // (n samples over T seconds), 1 mm/s^2 at 1 s and 120 fps but 0.4 m/s^2 at 0.3 s, so windows
  // are long and the field they give is coarse (the hotspot search works on whole runs)
  double windowDistance = 0.4;
  double minWindow = 0.4, maxWindow = 1.0;
  int minWindowSamples = 6;
  // shortest rolling run used for the slope and the hotspots, s
  double minRollingRun = 0.4;
  // grid of the motion field: L/32 by W/16 (a quarter of a diamond), m
  int binsX = 32, binsY = 16;
  // hotspot search: the matched filter on a grid of centres (a third of the width apart, then
  // refined in `hotspotStep` steps), widths `hotspotScales` m (dips from a few centimetres to
  // a few decimetres); a hotspot needs a z-score above `hotspotZ` (the search tries thousands
  // of centres, so 3 would pass by chance; 6 did not on shots with nothing hidden) and at most
  // `maxHotspots` are reported
  double hotspotStep = 0.01;
  // centres at least this far from the nose lines, m: next to a cushion the runs end in
  // contacts, whose leftovers (a slide not quite over, the nose) would read as local forces
  double hotspotMargin = 0.10;
  std::vector<double> hotspotScales = {0.06, 0.09, 0.12, 0.18, 0.25};
  double hotspotZ = 6.0;
  int maxHotspots = 5;
  // the strike fit behind the incoming spins (EmpiricalOptions::fitStrike): the default
  // of `carom compare --fit-initial`, which keeps what the first free run demands
  InitialFitOptions strikeFit;
  // strike fits per shot: the first holds the cushions to the contacts read with rolling spin,
  // the second to those read with the first's spins (a third changed the recovered e by
  // less than 0.005 on the synthetic tests)
  int strikePasses = 2;
};

struct EmpiricalOptions {
  EmpiricalTuning tuning;
  // per case (same order; missing or empty: none), the scene's strike: its spin is carried along
  // the ball's measured contacts (carryStrikeSpin) instead of rolling spin at every contact
  std::vector<std::optional<Strike>> strikes;
  // for a case without a strike: fit one (fitInitialState) and carry its spin. Off by default:
  // on the synthetic tests the fitted side spin was too often wrong (even in sign), and the
  // recovered e moved further from the truth (0.934 against 0.918 with rolling spin, truth 0.88)
  bool fitStrike = false;
  bool fitLaws = false;  // fit e(v_n), mu(theta) and mu_ball to the scatters (fitEmpiricalLaws)
  int threads = 2;       // shots measured in parallel (the machine's cores)
};

// Where the incoming spin of the cushion contacts comes from.
enum class SpinSource {
  Rolling,       // rolling for the measured incoming velocity, no side spin
  SceneStrike,   // the scene's strike, carried along the ball's contacts
  FittedStrike,  // a strike fitted to the shot (EmpiricalOptions::fitStrike), carried the same way
};
const char* spinSourceName(SpinSource s);  // "rolling", "scene_strike", "fitted_strike"

// A centre velocity measured on one side of a contact.
struct SideVelocity {
  bool ok = false;
  Vec2 v = Vec2::Zero();  // velocity at the contact time, m/s
  double sigma = 0.0;     // 1-sigma uncertainty of each component, m/s
  int samples = 0;        // samples fitted
  double rss = 0.0;       // residual sum of squares of the side's fit, m^2
};

// One cushion contact read from the data.
struct MeasuredCushionContact {
  std::string shot;  // case name
  double t = 0.0;    // contact time, measurement clock, s
  int ball = -1;     // scene index
  std::string ballId;
  Cushion cushion = Cushion::Bottom;
  Vec2 p = Vec2::Zero();  // centre on the contact line at t, m
  double diamond = 0.0;   // position along the rail, diamonds
  SideVelocity in, out;   // measured centre velocities just before and after
  // in the cushion frame: n towards the cushion, t along the incoming tangential motion
  double vnIn = 0.0, vtIn = 0.0;    // normal (> 0 approaching) and tangential speed in, m/s
  double vnOut = 0.0, vtOut = 0.0;  // normal (< 0 leaving) and tangential speed out, m/s
  double angleIn = 0.0;             // incidence from the normal, rad, [0, pi/2)
  double angleOut = 0.0;            // rebound angle from the normal, rad, > 0 on the incoming side
  double ratio = 0.0;               // normal rebound ratio -vnOut / vnIn, -
  // the incoming spin the model is given, rad/s: with a strike (ShotEmpirics::spinSource), the
  // strike's spin carried along the ball's measured contacts (carryStrikeSpin); else rolling
  // for the measured `in` with no side spin
  Vec3 wIn = Vec3::Zero();
  bool spinFromStrike = false;    // wIn is the carried one
  Vec2 vOutModel = Vec2::Zero();  // the model's outgoing velocity for `in` with spin wIn
  double ratioModel = 0.0, angleOutModel = 0.0;
  // Han's cushion law inverted on this contact (incoming spin wIn): the constant e and mu that
  // give the measured outgoing velocity; muLower: sticking, mu is a lower bound
  double e = NAN, mu = NAN;
  bool muLower = false;
  double eSigma = NAN;   // 1-sigma of e (its range within one noise variance of the best fit), -
  double muSigma = NAN;  // 1-sigma of mu (or of its lower bound), -
  // why the reading is kept out of the law fits ("" when it is not): `side` (a side without a
  // velocity), `ratio` (the normal rebound ratio outside [0, 1] beyond its noise), `e` (a
  // rebound above what Han's law gives with e = 1)
  std::string flag;
  bool flagged() const { return !flag.empty(); }
  bool corner = false;  // one of a corner's two contacts (read by one fit through both)
};

// One ball-ball contact read from the data.
struct BallContact {
  std::string shot;
  double t = 0.0;                 // contact time, measurement clock, s
  int striker = -1, object = -1;  // scene indices (striker: larger approach speed, docs/conventions.md §4)
  std::string strikerId, objectId;
  Vec2 pStriker = Vec2::Zero(), pObject = Vec2::Zero();  // centres at contact, m
  SideVelocity strikerIn, strikerOut, objectIn, objectOut;
  double cut = NAN;         // angle between the relative approach velocity and the line of centres, rad
  double throwAngle = NAN;  // object ball's outgoing direction from the line of centres, rad,
                            // > 0 towards the striker's tangential motion (friction throw)
  // the balls' incoming spins the model's throw is given, rad/s: carried along each ball's
  // contacts from the strike (carryStrikeSpin) where there is one, else rolling for the measured
  // incoming velocity (a ball at rest: none)
  Vec3 strikerW = Vec3::Zero(), objectW = Vec3::Zero();
  bool strikerSpinCarried = false, objectSpinCarried = false;
  double throwModel = NAN;  // the model's throw for the same incoming state (those spins), rad
  double mu = NAN;          // ball-ball friction giving the measured throw (ball_friction_constant)
};

// A free run of one ball between two contacts.
struct FreeRun {
  std::string shot;
  int ball = -1;
  double t0 = 0.0, t1 = 0.0;  // measured span, s
  bool sliding = false;       // the run starts sliding (a sliding part was found)
  double slideTime = 0.0;     // slide-to-roll time after t0, s
  double slideDecel = 0.0;    // |dv/dt| while sliding, m/s^2 (the model: mu_cloth g)
  double slip0 = 0.0;         // initial slip |u0| = 7/2 |dv| over the sliding part, m/s
};

// One local fit on the rolling part of a run.
struct RollingWindow {
  std::string shot;
  int ball = -1;
  double t = 0.0;                // window centre, s
  Vec2 p = Vec2::Zero();         // centre position at t, m
  Vec2 v = Vec2::Zero();         // velocity at t, m/s
  Vec2 a = Vec2::Zero();         // measured acceleration, m/s^2
  Vec2 residual = Vec2::Zero();  // a minus the model's cloth deceleration (Han Eq. 7), m/s^2
  double sigmaA = 0.0;           // 1-sigma of each acceleration component, m/s^2
  double decel() const { return v.norm() > 0 ? -a.dot(v.normalized()) : 0.0; }  // along -v, m/s^2
};

// The rolling part of a free run as a whole: one quadratic over it (a rolling ball moves on a
// straight line at constant deceleration, Han Eq. 7, so the quadratic is its exact path).
struct RollingRun {
  std::string shot;
  int ball = -1;
  std::vector<TrackSample> samples;                           // the measured rolling part
  double t0 = 0.0;                                            // reference time (its first sample), s
  Vec2 p = Vec2::Zero(), v = Vec2::Zero(), a = Vec2::Zero();  // the fit at t0: m, m/s, m/s^2
  Vec2 residual = Vec2::Zero();                               // a minus the model's rolling deceleration, m/s^2
  double sigmaA = 0.0;                                        // 1-sigma of each component of a, m/s^2
};

struct ShotEmpirics {
  std::string name;
  double sigma = 0.0;                           // position noise per axis (noise.h), m
  SpinSource spinSource = SpinSource::Rolling;  // where the incoming spins come from
  double clothScale = 1.0;  // the cloth the contact sides slid on, over the model's mu_cloth g
  std::vector<MeasuredCushionContact> cushions;
  std::vector<BallContact> balls;
  std::vector<FreeRun> runs;
  std::vector<RollingWindow> windows;
  std::vector<RollingRun> rolling;
};

// A bin of the motion field.
struct FieldBin {
  double x = 0.0, y = 0.0;  // bin centre, m
  Vec2 a = Vec2::Zero();    // mean residual acceleration, m/s^2
  int samples = 0;          // rolling windows in the bin
};

// A local residual force: the pull of a Gaussian dip (or the push of a bump) in the bed on the
// centre, a(p) = A (c - p)/s exp(1/2 - |p - c|^2 / (2 s^2)) (peak A at |p - c| = s), found by a
// matched filter over the rolling runs (empirical_field.cpp).
struct Hotspot {
  double x = 0.0, y = 0.0;  // centre, m
  double magnitude = 0.0;   // peak residual acceleration |A|, m/s^2
  double scale = 0.0;       // s, m
  bool dip = true;          // pulls towards the centre (A > 0)
  double depth = 0.0;       // bed depth (dip) or height (bump) for rolling balls: |A| s e^-1/2 7/(5 g), m
  double z = 0.0;           // A over its standard error
  int runs = 0;             // rolling runs that pass within 2 s
};

struct MotionField {
  std::vector<FieldBin> bins;  // binsX * binsY, row-major from the lower-left corner
  double binW = 0.0, binH = 0.0;
  Vec2 uniform = Vec2::Zero();  // uniform residual acceleration, m/s^2
  Vec2 uniformSigma = Vec2::Zero();
  // the uniform part read as a bed slope (rolling: a = 5/7 g slope), rad, docs/conventions.md §6 signs
  double slopeX = 0.0, slopeY = 0.0, slopeSigma = 0.0;
  std::vector<Hotspot> hotspots;  // strongest first
  int windows = 0;                // rolling windows binned
  int runs = 0;                   // rolling runs behind the uniform part and the hotspots
  double positionRms = 0.0;       // RMS per component of the rolling runs' position residuals after
                                  // their quadratics and the hotspots, m
};

// Laws fitted to the scatters (fitEmpiricalLaws).
struct EmpiricalLaws {
  double e[3] = {NAN, NAN, NAN};           // e(v_n) = e0 + e1 v_n + e2 v_n^2 (Han Eq. 26 form)
  double eConst = NAN, eConstSigma = NAN;  // the constant restitution that fits best
  int eContacts = 0;
  // mu(theta) = mu0 + mu1 theta + mu2 theta^2 (Han Eq. 27 form, theta in rad), the censored fit
  // over the sliding contacts' values and the sticking contacts' lower bounds; Han's Eq. 27
  // itself when the data do not determine it (muMeasured false)
  double mu[3] = {NAN, NAN, NAN};
  bool muMeasured = false;
  int muOrder = 0;                         // terms beyond the constant kept (0, 1, 2)
  double muScatter = NAN;                  // intrinsic scatter of the contacts about the law, -
  double muConst = NAN;                    // the best constant (the same censored fit), NaN if not determined
  int muContacts = 0;                      // contacts with a value or a bound, read with a carried spin
  int muSliding = 0, muBounds = 0;         // of which sliding (a value) and sticking (a lower bound)
  int muSpinUnknown = 0;                   // contacts left out of mu: incoming spin not the scene's strike's
  double muBall = NAN, muBallSigma = NAN;  // constant ball-ball friction (ball_friction_constant)
  int muBallContacts = 0;
  double rmsBefore = 0.0, rmsAfter = 0.0;  // RMS of the outgoing cushion velocity error, m/s, with
                                           // the model's law and with physics.json's (the fitted
                                           // e(v_n) and mu(theta)), each contact's incoming spin in
};

// compare's error on the shots the laws came from, with the scenes' physics and with the block
// physics.json would carry (checkEmpiricalPhysics)
struct PhysicsCheck {
  bool checked = false;  // some shot had a strike in its scene (compare runs from it)
  int shots = 0;         // shots compared
  double rmseBefore = NAN, rmseAfter = NAN;  // RMS over those shots of compare's RMSE, m
  bool refused = false;  // the block makes it worse: physics.json is not written
};

struct EmpiricalResult {
  std::vector<ShotEmpirics> shots;
  MotionField field;
  bool lawsFitted = false;
  EmpiricalLaws laws;
  PhysicsCheck check;  // with lawsFitted
  std::string preset;  // physics preset of the first case (for physics.json)
};

// Measures one shot (stages: contacts, ball contacts, the incoming spins, free motion).
// `strike`: the scene's strike (the incoming spins are carried from it); else, with
// `fitStrike`, a fitted one; else rolling spin at every contact.
ShotEmpirics measureShot(const FitCase& c, const EmpiricalTuning& tuning = {}, const Strike* strike = nullptr,
                         bool fitStrike = false);

// Bins the rolling windows of every shot, separates the uniform part and finds hotspots.
MotionField motionField(const std::vector<ShotEmpirics>& shots, const Model& model, const EmpiricalTuning& tuning = {});

// Fits e(v_n), mu(theta) and mu_ball to the contacts' inverted values.
EmpiricalLaws fitEmpiricalLaws(const std::vector<ShotEmpirics>& shots, const Model& model,
                               const EmpiricalTuning& tuning = {});

// The block empiricalPhysics(r) would write, held against the shots it came from: each case with
// a strike (strikes[i]) simulated from it as `carom compare` does, under its scene's physics and
// under the block; `refused` when the block's RMS error is the larger.
PhysicsCheck checkEmpiricalPhysics(const std::vector<FitCase>& cases, const std::vector<std::optional<Strike>>& strikes,
                                   const EmpiricalResult& r);

// The whole analysis over the cases (with fitLaws, the block checked by checkEmpiricalPhysics).
EmpiricalResult analyseEmpirics(const std::vector<FitCase>& cases, const EmpiricalOptions& opt = {});

// Output (empirical_report.cpp): impacts.csv, motion_field.csv, runs.csv, rolling.csv,
// summary.json and (with laws) physics.json into folder `dir` (which must exist).
void writeEmpirics(const EmpiricalResult& r, const Model& model, const std::string& dir);
nlohmann::json empiricalSummary(const EmpiricalResult& r, const Model& model);
nlohmann::json empiricalPhysics(const EmpiricalResult& r);

}  // namespace carom
