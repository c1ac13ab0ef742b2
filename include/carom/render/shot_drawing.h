// Draw lists of a simulated shot: the table, balls, paths and event markers (no GL).
#pragma once
#include <string>
#include <vector>
#include "carom/measure/track.h"

#include "carom/physics/evolve.h"
#include "carom/physics/sample.h"
#include "carom/render/draw_list.h"

namespace carom::render {

// Opacity of a ball drawn at its start position in a figure that also shows where it went (the
// diagram, compare's paths.png): faded means "start" in every figure, solid "now" or "at rest".
inline constexpr float kGhostAlpha = 0.4f;

// Ball colours: white, yellow, red for the three-cushion set; others get a grey.
Rgba ballColour(const std::string& id);
// Colour of the six orientation dots on a ball.
Rgba ballMarkColour(const std::string& id);
// Path colour: white, yellow (Okabe-Ito 0xf0e442) and vermillion (0xd55e00) for the set, which
// stay apart for red-green colour-blind readers by the blue-yellow axis and by lightness;
// other ids take further Okabe-Ito colours in order of `index`.
Rgba pathColour(const std::string& id, int index);

struct ShotStyle {
  TableStyle table;
  float pathWidth = 2.6f;                      // px
  float dash = 9.0f, gap = 6.0f;               // px; sliding parts are dashed, rolling parts solid
  Rgba pathHalo = Rgba::hex(0x0b1a2a, 0.55f);  // dark edge that lifts light paths off the cloth
  float pathHaloWidth = 1.0f;                  // px each side
  float markerSize = 12.0f;                    // px
  float labelSize = 15.0f;                     // px
  bool paths = true;
  bool events = true;            // markers at ball-cushion and ball-ball contacts
  bool cushionLabels = true;     // diamond readings at the cue ball's cushion contacts
  bool timeLabels = false;       // event times next to the markers
  bool timestamp = true;         // "t = 1.234 s" in the top-left corner (frames)
  bool legendPositions = false;  // legend entries for the faded start and solid rest
                                 // positions (diagrams)
  bool legendEventRing = false;  // legend entry for the magenta ring round a sheet tile's event
  double pathStep = 0.003;       // m between points inside a segment
};

// The table of `model` alone: the start of every picture.
DrawList tableDrawList(const Model& model, const TableStyle& style = {});

// Balls at the given states (ids pick colours), ghosts when alpha < 1.
void addBalls(DrawList& dl, const Model& model, const std::vector<std::string>& ids,
              const std::vector<BallState>& balls, float alpha = 1.0f);

// Every ball's path from the shot's start to time t1 (s), from the exact segments, one polyline
// per run of sliding (dashed) or rolling (solid) motion.
void addShotPaths(DrawList& dl, const Model& model, const Simulation& shot, double t1, const ShotStyle& style = {});

// The same from samples alone (e.g. a trajectory CSV): frames [0, upTo], split by each sample's
// phase. `ids` gives the colours.
void addSampledPaths(DrawList& dl, const std::vector<std::string>& ids, const std::vector<Frame>& frames, size_t upTo,
                     const ShotStyle& style = {});

// Markers (and labels) of the impacts up to time t1: rings at ball-cushion contacts, diamonds at
// ball-ball contacts, both in the moving ball's path colour.
void addEventMarkers(DrawList& dl, const Model& model, const Simulation& shot, double t1, int cueBall,
                     const ShotStyle& style = {});

// One video frame: table, paths and markers so far, balls at `frame`, the time stamp.
DrawList frameDrawList(const Model& model, const Simulation& shot, const Frame& frame, int cueBall,
                       const ShotStyle& style = {});

// Measured tracks beside the simulation (render --measured): per measured ball, the samples up
// to measurement time tMeas (s) as a thin dotted trail, and the latest one as a ring (marker size),
// both in the ball's path colour, so a frame shows where the tracker saw each
// ball next to where the model puts it. `ids` gives the colours (tracks of other names are
// skipped); z is the ball-centre height, m.
// (A trail keeps one dot every kTrailSpacing of track, so a dense measurement does not hide the
// simulated path; addMeasuredLegend says what dots, ring and lines are.)
inline constexpr double kTrailSpacing = 0.012;  // m: a few dot widths at a 1280 px frame
void addMeasuredTracks(DrawList& dl, const Measurement& m, const std::vector<std::string>& ids, double tMeas, double z,
                       const ShotStyle& st = {});

// The classic diagram: faded balls at the start, solid balls at rest, full paths, every impact
// (marker labels movable, for placeLabels).
DrawList diagramDrawList(const Model& model, const Simulation& shot, int cueBall, const ShotStyle& style = {});

// The legend of a frame with a measurement beside the simulation (addMeasuredTracks draws it):
// in the frame's top-left corner, the measured trail's dots, the latest measured position's ring
// and the simulated path, white on a dark halo (readable on wood, cloth or a video frame).
void addMeasuredLegend(DrawList& dl, const ShotStyle& style = {});

// A legend in pixel space starting at `topLeft`: one entry per ball (its path colour on cloth
// ending in a disc of the ball's colour), then the line styles and markers in the text's ink
// (never in a ball's colour), and with style.legendPositions the faded start and solid rest
// discs. `dark` selects light text for a dark background. Returns the height used, px.
double addLegend(DrawList& dl, const Vec2& topLeft, const std::vector<std::string>& ids, const ShotStyle& style = {},
                 float textSize = 15.0f, bool dark = false, double maxWidth = 1e9);

}  // namespace carom::render
