#pragma once
// Reads one YAML map into a parameter table's struct (core/dodge/param/table.hpp), as the
// table's visitor: every row is read by its key, checked against its declared range where it
// stands in the file, and left at its default when absent. The pipeline's sections
// (pipeline_params_yaml.cpp) and dodge-onboard's `onboard:` section read through it, so the
// two cannot differ in how a key is spelt, checked or reported.
//
// Besides the core's row forms it takes two that only the ports' tables use:
//   v.text(key, std::string&, purpose)       a string (addresses, paths)
//   v.flat_section(key, struct&, purpose)    a nested struct whose rows are keys of this map
#include <string>
#include <utility>

#include "dodge/param/table.hpp"
#include "dodge/params/param_text.hpp"
#include "dodge/params/yaml_reader.hpp"

namespace dodge::params {

class TableReader {
 public:
  explicit TableReader(MapReader r) : r_(std::move(r)) {}
  template <class T>
  void number(const char* key, T& x, const char*, param::Lower lo, param::Upper hi, const char*) {
    if (!r_.has(key)) return r_.skip(key);
    // Read wide and checked before it is stored: a narrow field (a uint16 port) must not
    // wrap an out-of-range value into its range.
    const auto value = read(key, x, admits_infinity(lo, hi));
    r_.require(param::in_range(value, lo, hi), key,
               "expected a value in " + range_text(lo, hi) + ", got " + plain_value(value));
    x = static_cast<T>(value);
  }
  template <class T>
  void derived(const char* key, T&, const char*, param::Lower, param::Upper, const char* source,
               const char*) {
    if (r_.has(key)) r_.fail(key, std::string("is set from ") + source + ": set it there");
  }
  void flag(const char* key, bool& x, const char*) { x = r_.boolean(key, x); }
  void text(const char* key, std::string& x, const char*) { x = r_.text(key, x); }
  template <class E, std::size_t N>
  void choice(const char* key, E& x, const param::EnumName<E> (&names)[N], const char*) {
    std::string current;
    for (const auto& n : names)
      if (n.value == x) current = n.name;
    const std::string given = r_.text(key, current);
    std::string allowed;
    for (const auto& n : names) {
      if (given == n.name) {
        x = n.value;
        return;
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(n.name);
    }
    r_.fail(key, "expected one of " + allowed + ", got '" + given + "'");
  }
  template <class S> void section(const char* key, S& s, const char*) {
    TableReader sub(r_.map_or_empty(key));
    visit_params(sub, s);
    sub.r_.finish();
  }
  template <class S> void flat_section(const char*, S& s, const char*) { visit_params(*this, s); }
  MapReader& map() { return r_; }

 private:
  double read(const char* key, double x, bool infinite_ok) {
    return infinite_ok ? r_.extended_number(key, x) : r_.number(key, x);
  }
  int read(const char* key, int x, bool) { return r_.integer(key, x); }
  Vec3 read(const char* key, const Vec3& x, bool infinite_ok) {
    return infinite_ok ? r_.extended_vec3(key, x) : r_.vec3(key, x);
  }
  MapReader r_;
};

}  // namespace dodge::params
