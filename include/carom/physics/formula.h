// Motion effects written as formulas in the scene, evaluated with muparser (no rebuild).
//
// Variables: x y vx vy wx wy wz (ball state, SI), speed (|v|), t (s), m R g (ball and gravity),
// sliding rolling spinning (1 or 0), and every named parameter of the effect. Functions: those of
// muparser (sin cos exp sqrt abs min max sign ...). Force components are in N, torque in N m.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "carom/physics/law.h"

namespace carom {

struct FormulaSpec {
  std::vector<std::string> force;   // 2 (or 3, z ignored) expressions, N
  std::vector<std::string> torque;  // 3 expressions, N m (may be empty)
  std::vector<std::string> paramNames;
  std::vector<double> paramValues;
  std::vector<std::pair<double, double>> bounds;  // per parameter
};

// An active `formula` law. Throws InputError (prefixed by `where`) when an expression does not
// parse or uses an unknown variable.
ActiveLaw makeFormulaLaw(const FormulaSpec& spec, const std::string& where);

}  // namespace carom
