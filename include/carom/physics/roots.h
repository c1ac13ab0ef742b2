// Real roots of low-degree polynomials on a bounded interval.
//
// Event times are roots of polynomials of degree <= 4 (cushion: 2, ball-ball: 4). Closed-form
// quartic formulas lose all accuracy in the cases that matter here (equal accelerations make the
// leading coefficients vanish; parallel rolling gives double roots), so roots are isolated
// instead: the roots of the derivative split [a, b] into monotone pieces, and each piece with a
// sign change is solved by safeguarded Newton iteration. This never misses a simple root in
// [a, b], handles any leading coefficient (including exact zeros), and costs a few hundred flops.
#pragma once

namespace carom {

// Evaluate c[0] + c[1] t + ... + c[deg] t^deg.
double polyEval(const double* c, int deg, double t);

// The smallest t in [a, b] at which p(t) <= 0 begins, for a p with p(a) > 0: the first root
// where p crosses (or touches) zero going down. For p(a) <= 0 (in contact at a): a when p is
// falling at a (or flat and curving down); otherwise the first maximum of p at which p is still
// <= 0 (the contact never opened), or the first down-crossing after p has become positive.
// Returns a value > b when there is none.
double firstDownCrossing(const double* c, int deg, double a, double b);

// All distinct real roots of p in [a, b], ascending; returns the count (<= deg).
int polyRootsIn(const double* c, int deg, double a, double b, double* roots);

}  // namespace carom
