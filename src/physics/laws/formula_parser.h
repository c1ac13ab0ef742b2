// The muparser setup of the laws a scene writes as formulas (formula.cpp: a motion effect,
// rail_formula.cpp: the cushion's e and mu): an expression compiled against named variables and
// parameters that live at fixed addresses, and its errors as InputError naming the scene key and
// the formula.
#pragma once
#include <muParser.h>

#include <span>
#include <string>
#include <vector>

#include "carom/core/error.h"

namespace carom {

// The error of the formula `expr` given at scene location `where`: formula "<expr>": <what>.
inline InputError formulaError(const std::string& where, const std::string& expr, const std::string& what) {
  return InputError(where, "formula \"" + expr + "\": " + what);
}

// Compiles `expr` into `p`, reading the variable varNames[i] from vars[i] and the parameter
// paramNames[i] from params[i] (the addresses must outlive p). Evaluates it once, so that a
// formula that does not parse fails when the scene is loaded; throws formulaError at `where`.
inline void compileFormula(mu::Parser& p, const std::string& expr, std::span<const char* const> varNames, double* vars,
                           const std::vector<std::string>& paramNames, double* params, const std::string& where) {
  try {
    for (size_t i = 0; i < varNames.size(); ++i) p.DefineVar(varNames[i], &vars[i]);
    for (size_t i = 0; i < paramNames.size(); ++i) p.DefineVar(paramNames[i], &params[i]);
    p.SetExpr(expr);
    p.Eval();
  } catch (const mu::Parser::exception_type& x) {
    throw formulaError(where, expr, x.GetMsg());
  }
}

}  // namespace carom
