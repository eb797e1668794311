#include "dodge/params/param_text.hpp"

#include <charconv>
#include <cmath>

namespace dodge::params {

std::string plain_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string yaml_number(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::string s = plain_number(v);
  // "1e-08" is a string to YAML 1.1 readers without a dot; "1.0e-08" is a number to all.
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  else if (s.find('.') == std::string::npos) s.insert(s.find('e'), ".0");
  return s;
}

std::string plain_value(double v) { return plain_number(v); }
std::string plain_value(int v) { return std::to_string(v); }
std::string plain_value(const Vec3& v) {
  return "[" + plain_number(v.x()) + ", " + plain_number(v.y()) + ", " + plain_number(v.z()) + "]";
}

bool admits_infinity(param::Lower lo, param::Upper hi) {
  return (lo.inclusive && std::isinf(lo.value)) || (hi.inclusive && std::isinf(hi.value));
}

std::string range_text(param::Lower lo, param::Upper hi) {
  const bool any_lo = std::isinf(lo.value) && lo.value < 0, any_hi = std::isinf(hi.value) && hi.value > 0;
  if (any_lo && any_hi) return admits_infinity(lo, hi) ? "any, inf included" : "any finite";
  return std::string(lo.inclusive ? "[" : "(") + plain_number(lo.value) + ", " +
         plain_number(hi.value) + (hi.inclusive ? "]" : ")");
}

}  // namespace dodge::params
