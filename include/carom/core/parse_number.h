// One reader of a number typed by the user (a CSV cell, a list on the command line).
#pragma once
#include <string>

namespace carom {

// `text` as a finite double, the whole of it; else an InputError at `where` saying what
// (`what`: "not a number" or "not a finite number", with the text).
double parseFiniteNumber(const std::string& text, const std::string& where, const std::string& what);

}  // namespace carom
