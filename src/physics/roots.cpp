#include "carom/physics/roots.h"

#include <algorithm>
#include <cmath>

namespace carom {
namespace {

// highest index with a non-zero coefficient (0 for the zero polynomial)
int effectiveDegree(const double* c, int deg) {
  while (deg > 0 && c[deg] == 0.0) --deg;
  return deg;
}

void derivative(const double* c, int deg, double* d) {
  for (int k = 1; k <= deg; ++k) d[k - 1] = k * c[k];
}

// root of a monotone polynomial on [lo, hi] with p(lo), p(hi) of opposite signs (or one zero):
// Newton steps, falling back to bisection whenever a step leaves the bracket
double solveBracketed(const double* c, const double* d, int deg, double lo, double hi, double plo) {
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    double px = polyEval(c, deg, x);
    if (px == 0.0) return x;
    if ((px > 0.0) == (plo > 0.0)) lo = x, plo = px;
    else hi = x;
    if (hi - lo <= 4e-16 * std::max(1.0, std::abs(x))) break;
    double dx = polyEval(d, deg - 1, x);
    double xn = dx != 0.0 ? x - px / dx : 0.5 * (lo + hi);
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
    if (xn == x) break;
    x = xn;
  }
  // the bracket end on the sign side of hi is the conservative answer for "first <= 0"
  return (plo > 0.0) ? hi : lo;
}

// breakpoints a = x0 < x1 < ... < xk = b with p monotone on each piece; returns k+1
int monotonePieces(const double* c, int deg, double a, double b, double* xs) {
  double d[4] = {0, 0, 0, 0};
  int n = 0;
  xs[n++] = a;
  if (deg >= 2) {
    derivative(c, deg, d);
    double crit[4];
    int nc = polyRootsIn(d, deg - 1, a, b, crit);
    for (int i = 0; i < nc; ++i)
      if (crit[i] > xs[n - 1] && crit[i] < b) xs[n++] = crit[i];
  }
  xs[n++] = b;
  return n;
}

}  // namespace

double polyEval(const double* c, int deg, double t) {
  double r = c[deg];
  for (int k = deg - 1; k >= 0; --k) r = r * t + c[k];
  return r;
}

int polyRootsIn(const double* c, int deg, double a, double b, double* roots) {
  deg = effectiveDegree(c, deg);
  if (deg == 0 || !(a <= b)) return 0;
  if (deg == 1) {
    double t = -c[0] / c[1];
    if (t >= a && t <= b) {
      roots[0] = t;
      return 1;
    }
    return 0;
  }
  double xs[6], d[4] = {0, 0, 0, 0};
  derivative(c, deg, d);
  int n = monotonePieces(c, deg, a, b, xs);
  int count = 0;
  double plo = polyEval(c, deg, xs[0]);
  for (int i = 0; i + 1 < n; ++i) {
    double phi = polyEval(c, deg, xs[i + 1]);
    double r;
    bool found = false;
    if (plo == 0.0) {
      r = xs[i];
      found = true;
    } else if ((plo > 0.0) != (phi > 0.0) && phi != 0.0) {
      r = solveBracketed(c, d, deg, xs[i], xs[i + 1], plo);
      found = true;
    }
    if (found && (count == 0 || r > roots[count - 1])) roots[count++] = r;
    plo = phi;
  }
  if (plo == 0.0 && (count == 0 || xs[n - 1] > roots[count - 1])) roots[count++] = xs[n - 1];
  return count;
}

double firstDownCrossing(const double* c, int deg, double a, double b) {
  const double kNone = std::nextafter(b, INFINITY) + 1.0;
  deg = effectiveDegree(c, deg);
  if (!(a <= b)) return kNone;
  double p0 = polyEval(c, deg, a);
  if (deg == 0) return kNone;  // constant: never crosses
  double d[4] = {0, 0, 0, 0};
  derivative(c, deg, d);
  // touching or overlapping at the start: a contact now if p is decreasing
  // (or, at zero rate, if it is curving down)
  bool outside = p0 > 0.0;
  if (!outside) {
    double d1 = polyEval(d, deg - 1, a);
    if (d1 < 0.0) return a;
    if (d1 == 0.0 && deg >= 2) {
      double dd[3] = {0, 0, 0};
      derivative(d, deg - 1, dd);
      if (polyEval(dd, deg - 2, a) < 0.0) return a;
    }
  }
  double xs[6];
  int n = monotonePieces(c, deg, a, b, xs);
  double plo = p0;
  for (int i = 0; i + 1 < n; ++i) {
    double phi = polyEval(c, deg, xs[i + 1]);
    if (outside && phi <= 0.0) return solveBracketed(c, d, deg, xs[i], xs[i + 1], plo);
    if (!outside && phi > 0.0) {
      outside = true;  // left the contact: watch for the next one
    } else if (!outside && i + 2 < n && polyEval(c, deg, xs[i + 2]) < phi) {
      // still in contact at a maximum of p: the gap never opened and closes from here on, so
      // the contact is now (without this the two would pass into each other unseen)
      return xs[i + 1];
    }
    plo = phi;
  }
  return kNone;
}

}  // namespace carom
