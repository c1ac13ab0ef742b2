// The figures of `carom empirical` (docs/empirical.md), as plot descriptions (no GL), and their
// writer, which hands them to the figure sink: PNG when carom is built with the renderer, SVG
// without it. The table map of the residual acceleration is a draw list
// (report/empirical_field_map.h).
//
// Every figure shows the measured contacts or windows as dots (with their 1-sigma error bars
// where the measurement states one), their binned medians as larger markers, and the model's
// prediction for the same incoming states beside them. A value far outside the bulk (more than
// EmpiricalFigureTuning::clipMads robust sigmas from the median) is left out of the axis range,
// and the figure's title says how many were.
#pragma once
#include <string>
#include <vector>
#include "carom/diagnose/empirical.h"
#include "carom/plot/figure.h"
#include "carom/report/figure_sink.h"

namespace carom {

// Tuning constants of the empirical figures, each with why it has its value.
struct EmpiricalFigureTuning {
  // a value more than this many robust sigmas (1.4826 MAD) from the median of its axis is left
  // out of the range: a contact the fit read wrongly (a corner, a kiss) otherwise squeezes the
  // bulk into a few pixels; 6 keeps every value a Gaussian scatter would give among thousands
  double clipMads = 6.0;
  // ... and only in a scatter of at least this many values: among few, a robust sigma is itself
  // loose, and every point is worth seeing
  int minClipCount = 20;
  // bin widths of the medians, in the figures' x units: those of summary.json's `figures`
  double ratioBin = 0.25;  // m/s of normal speed
  double angleBin = 10.0;  // deg of incidence
  double cutBin = 10.0;    // deg of cut
  double speedBin = 0.2;   // m/s of rolling speed
  // least values in a bin for its median to be drawn (a median of one or two is a dot again)
  int minBinCount = 3;
  // the model's throw curve is computed for a rolling striker at the median incoming speed of
  // the measured ball-ball contacts, rounded to this step (m/s), or at `throwSpeedDefault` when
  // there are none (a typical three-cushion first-ball speed)
  double throwSpeedStep = 0.1;
  double throwSpeedDefault = 1.5;
  // curves are drawn through this many points over their range
  int curvePoints = 101;
};

// rebound_ratio.png: two panels against the incoming normal speed (m/s). Left, the normal
// rebound ratio -v_out,n / v_in,n per contact (dots with 1-sigma bars), its binned medians, the
// model's ratio for each contact's incoming state, and the ratio Han's law gives a rolling ball
// hitting head-on with Eq. 26's e (and with the fitted e(v_n), when fitted). Right, the restitution e of Han's law
// inverted per contact (with its sigma), its binned medians, Han's Eq. 26 (the `han2005` law's
// e), the model's own e(v_n) when its law has another, and with fitted laws the fitted e(v_n).
// The two differ: with the nose above the centre part of the impulse goes into the cloth
// (Han Eq. 24), so the ratio is not e.
plot::FigureGrid reboundRatioFigure(const EmpiricalResult& r, const Model& model, const EmpiricalFigureTuning& tu = {});

// rebound_angle.png: rebound angle against incidence angle from the normal (deg) per contact,
// the binned medians, the model's rebound angle for each contact, and the mirror line out = in.
plot::Figure reboundAngleFigure(const EmpiricalResult& r, const Model& model, const EmpiricalFigureTuning& tu = {});

// throw.png: the object ball's throw against the cut angle (deg) per ball-ball contact, the binned
// medians, the model's throw for each contact, the frictionless line (throw 0), and the throw
// of the model's ball-ball law over cut angles for a rolling striker onto a ball at rest (and,
// with fitted laws, that of ball_friction_constant with the fitted mu_ball).
plot::Figure throwFigure(const EmpiricalResult& r, const Model& model, const EmpiricalFigureTuning& tu = {});

// The model's rolling deceleration at speed v (m/s) along +x at the table's centre, m/s^2: the
// rolling resistance (Han Eq. 7, 5/7 M_R / (m R)) and the part along -v of what the scene's
// motion laws add to a rolling ball (force F and torque T at the centre: a = 5/(7m) (F + (T_y,
// -T_x)/R), the rolling constraint of docs/conventions.md §2).
double modelRollingDecel(const Model& model, double v);

// deceleration.png: rolling deceleration against speed per rolling window (dots with 1-sigma
// bars), the binned medians and the model's rolling deceleration.
plot::Figure decelerationFigure(const EmpiricalResult& r, const Model& model, const EmpiricalFigureTuning& tu = {});

// Every figure of `carom empirical` into folder `dir` through `sink`: rebound_ratio, field (the
// table map), rebound_angle, throw and deceleration as PNG with the renderer; without it the
// four plots as SVG and no table map. Returns the names written, in that order.
std::vector<std::string> writeEmpiricalFigures(FigureSink& sink, const EmpiricalResult& r, const Model& model,
                                               const std::string& dir);

}  // namespace carom
