#pragma once
// The vocabulary of the parameter tables (core/dodge/*/*_params.def): each parameter is one row
// there, declaring its name, type, default, unit, range and purpose once. The row is expanded
// into the struct's field (fields.inc), into visit_params(), which walks the fields with their
// metadata (visit.inc), and from that into the range part of validate() (range_check.hpp), the
// YAML reader and writer (port_host/params) and docs/parameters.md (dodge-params-doc).
//
// Why an X-macro table and not a generator: the table is C++ the compiler reads, so a default
// can be any constant expression (deg_to_rad(12.0), a capacity constant) and is the value the
// struct holds, bit for bit; nothing is generated into the tree but docs/parameters.md, whose
// generator is itself compiled from the same rows. The rows are one line each, so tables merge
// like the struct they replace.
//
// Row forms (the includer defines all five; undef.inc removes them):
//   DODGE_PARAM(type, name, default, "unit", lower, upper, "purpose")  double, int or Vec3
//   DODGE_DERIVED(type, name, default, "unit", lower, upper, "source", "purpose")
//       a parameter the pipeline sets from its sensor model (sensor_model.hpp): no YAML key of
//       its own; "source" names the key it follows
//   DODGE_FLAG(name, default, "purpose")                               bool
//   DODGE_CHOICE(type, name, default, names, "purpose")                enum; names: EnumName[]
//   DODGE_SECTION(type, name, "purpose")                               a nested table's struct
// lower is gt(x) or ge(x), upper lt(x) or le(x); a Vec3's range holds for each component.
// An infinite bound that is closed (ge(-kInf), le(kInf)) admits that infinity; NaN is never in
// range, and a finite parameter is one whose bounds are open at infinity or finite.
#include <limits>
#include <type_traits>

#include "dodge/types.hpp"

namespace dodge::param {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct Lower {
  double value;
  bool inclusive;
};
struct Upper {
  double value;
  bool inclusive;
};
constexpr Lower gt(double v) { return {v, false}; }
constexpr Lower ge(double v) { return {v, true}; }
constexpr Upper lt(double v) { return {v, false}; }
constexpr Upper le(double v) { return {v, true}; }

// Comparisons are false for NaN, so NaN is out of every range.
constexpr bool in_range(double x, Lower lo, Upper hi) {
  const bool above = lo.inclusive ? x >= lo.value : x > lo.value;
  const bool below = hi.inclusive ? x <= hi.value : x < hi.value;
  return above && below;
}
constexpr bool in_range(int x, Lower lo, Upper hi) {
  return in_range(static_cast<double>(x), lo, hi);
}
inline bool in_range(const Vec3& x, Lower lo, Upper hi) {
  return in_range(x.x(), lo, hi) && in_range(x.y(), lo, hi) && in_range(x.z(), lo, hi);
}

// One spelling of an enumerator in YAML and in the docs.
template <class E> struct EnumName {
  const char* name;
  E value;
};

template <class E, std::size_t N> constexpr bool is_named(E x, const EnumName<E> (&names)[N]) {
  for (const EnumName<E>& n : names)
    if (n.value == x) return true;
  return false;
}

// visit_params(v, p) is declared for P = Struct and P = const Struct.
template <class P, class Struct>
using IfParams = std::enable_if_t<std::is_same_v<std::remove_const_t<P>, Struct>>;

}  // namespace dodge::param
