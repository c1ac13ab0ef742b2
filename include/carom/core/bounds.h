// The one bound check every entry point uses for a named value (scene keys, synth effects,
// fit.json entries, --param values), so each refuses the same values with the same message.
#pragma once
#include <string>

namespace carom {

// Throws InputError(where, "X UNIT is outside [LO, HI]") unless x is finite and lo <= x <= hi.
// `unit` "-" or "" adds nothing after the value.
void checkBounds(double x, double lo, double hi, const std::string& unit, const std::string& where);

}  // namespace carom
