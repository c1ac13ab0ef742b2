// The cushion law `rail_formula`: Han's impact (Eq. 12-23) with the rail restitution e and
// friction mu written as formulas in the scene (muparser, no rebuild), the free form of Eq. 26
// and 27.
//
// Variables: vn (normal approach speed of the centre, m/s, >= 0), vt (tangential speed of the
// centre along the cushion, m/s, >= 0), theta (incidence from the normal, rad, atan2(vt, vn)) and
// every named parameter of the law. Functions: those of muparser (sin cos exp sqrt abs min max
// ...). Each formula must give a finite value in [0, 1] wherever it is evaluated; a value outside
// is a FormulaRangeError (an InputError naming the key), thrown at that impact. A scene whose own
// values give one is refused in one line; an optimiser trial that gives one (a fit moving the
// law's parameters or a strike) is scored as infeasible instead (infeasibleResiduals, compare.h).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "carom/core/error.h"
#include "carom/physics/law.h"

namespace carom {

// A formula's value outside [0, 1] (or not a number) at an impact. `excess` is how far outside,
// |value - nearest end| (1 for a value that is not a number), so an optimiser can score how
// infeasible a trial is.
class FormulaRangeError : public InputError {
 public:
  FormulaRangeError(const std::string& where, const std::string& what, double excess)
      : InputError(where, what), excess_(excess) {}
  double excess() const { return excess_; }

 private:
  double excess_;
};

struct RailFormulaSpec {
  std::string e;   // rail restitution, -; empty: Han Eq. 26 (impact.h hanRailRestitution)
  std::string mu;  // rail friction, -; empty: Han Eq. 27 (impact.h hanRailFriction)
  std::vector<std::string> paramNames;
  std::vector<double> paramValues;
  std::vector<std::pair<double, double>> bounds;  // per parameter
};

// An active `rail_formula` law. Throws InputError (prefixed by `where`, the key appended) when an
// expression does not parse, uses an unknown variable, or a parameter name clashes with a
// variable.
ActiveLaw makeRailFormulaLaw(const RailFormulaSpec& spec, const std::string& where);

}  // namespace carom
