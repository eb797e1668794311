#pragma once
// Parameter values and ranges as text, for the YAML writer, the reader's messages and
// docs/parameters.md, so the three spell them alike.
#include <string>

#include "dodge/param/table.hpp"
#include "dodge/types.hpp"

namespace dodge::params {

// Shortest text that reads back to the same double, as YAML: 1.0e-08, .inf, -.inf.
std::string yaml_number(double v);
// The same for people: 1e-08, 0.3, 2, inf.
std::string plain_number(double v);
std::string plain_value(double v);
std::string plain_value(int v);
std::string plain_value(const Vec3& v);  // [x, y, z]
// "(0, 10]", "[1, inf)", "any finite", "any (inf allowed)".
std::string range_text(param::Lower lo, param::Upper hi);
// True when the range admits an infinity (a bound closed at +-inf).
bool admits_infinity(param::Lower lo, param::Upper hi);

}  // namespace dodge::params
