#pragma once
// The range part of validate(): every parameter of a table (and of its sections) within its
// declared range, every choice one of its names. Cross-field conditions (near < far, ...) are
// checked by each component's validate() beside it.
#include "dodge/param/table.hpp"

namespace dodge::param {

class RangeCheck {
 public:
  template <class T>
  void number(const char*, const T& x, const char*, Lower lo, Upper hi, const char*) {
    ok_ = ok_ && in_range(x, lo, hi);
  }
  template <class T>
  void derived(const char* key, const T& x, const char* unit, Lower lo, Upper hi, const char*,
               const char* purpose) {
    number(key, x, unit, lo, hi, purpose);
  }
  void flag(const char*, bool, const char*) {}
  template <class E, std::size_t N>
  void choice(const char*, E x, const EnumName<E> (&names)[N], const char*) {
    ok_ = ok_ && is_named(x, names);
  }
  template <class S> void section(const char*, const S& s, const char*) {
    visit_params(*this, s);
  }
  bool ok() const { return ok_; }

 private:
  bool ok_ = true;
};

// True when every parameter of p is within its table's range.
template <class P> bool in_declared_ranges(const P& p) {
  RangeCheck check;
  visit_params(check, p);
  return check.ok();
}

}  // namespace dodge::param
