// Numbers as text: the few ways carom prints a double, so every report, CSV and label that
// means the same thing prints it the same way.
//
// All of them use the C locale's printf rules (a point for the decimal separator, "nan",
// "inf"); none of them pads.
#pragma once
#include <string>

namespace carom {

// One number through a printf conversion that takes one double: "%.2f", "%+.1f", "%.6g",
// "%.3e", with any text around it ("%.2f s", "x%.1f"). The spec comes from the program, never
// from a user. At most 127 characters are kept.
std::string fmt(const char* spec, double x);

// The same, but `nonFinite` for a NaN or an infinity (the gap in a table: "-" or "").
std::string fmt(const char* spec, double x, const char* nonFinite);

// `decimals` digits after the point ("%.*f"): 1.50 for (1.5, 2).
std::string fmtFixed(double x, int decimals);

// `digits` significant digits, trailing zeros dropped ("%.*g"): 0.0123 for (0.01234, 3).
std::string fmtSig(double x, int digits);

// The shortest text that reads back as the same double (std::to_chars): values of a JSON or
// CSV file that another program reads in again.
std::string fmtShortest(double x);

// A length in metres printed in millimetres with `decimals` digits after the point: 1.25 for
// (0.00125, 2).
std::string fmtMm(double metres, int decimals);

// `decimals` digits after the point, then trailing zeros and a trailing point dropped, and
// "-0" written "0": 12.5 for (12.50, 2), 3 for (3.00, 2). Compact coordinates (SVG).
std::string fmtTrimmed(double x, int decimals);

}  // namespace carom
