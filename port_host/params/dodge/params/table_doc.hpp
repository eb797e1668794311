#pragma once
// A parameter table (core/dodge/param/table.hpp) as Markdown: one table per section, each row
// the key path, type, unit, range, default and purpose, taken from the rows themselves and the
// defaults of a default-constructed struct. dodge-params-doc writes docs/parameters.md with it
// and dodge-onboard-params-doc the onboard section of port_jetson/README.md.
#include <cctype>
#include <cmath>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "dodge/math/angles.hpp"
#include "dodge/params/param_text.hpp"

namespace dodge::params {

struct DocRow {
  std::string key, type, unit, range, value, purpose;
};
struct DocSection {
  std::string path, purpose;
  std::vector<DocRow> rows;
};

inline const char* type_name(double) { return "number"; }
inline const char* type_name(int) { return "integer"; }
inline const char* type_name(const Vec3&) { return "[x, y, z]"; }

// A value, and for angles the same in degrees (to 1e-6 deg).
template <class T> std::string value_text(const T& x, const std::string& unit) {
  std::string text = plain_value(x);
  if constexpr (std::is_same_v<T, double>) {
    if (unit.rfind("rad", 0) == 0 && x != 0.0)
      text += " (" + plain_number(std::round(rad_to_deg(x) * 1e6) / 1e6) + " deg)";
  }
  return text;
}

// The visitor: collects the rows of a table and its sections into `out`, whose element
// `index` is the section being filled (out[0] the table's own rows, path `path`).
class DocWriter {
 public:
  DocWriter(std::vector<DocSection>& out, std::string path, std::size_t index = 0)
      : out_(out), path_(std::move(path)), index_(index) {}

  template <class T>
  void number(const char* key, const T& x, const char* unit, param::Lower lo, param::Upper hi,
              const char* purpose) {
    add({key, type_name(x), unit, range_text(lo, hi), value_text(x, unit), purpose});
  }
  template <class T>
  void derived(const char* key, const T& x, const char* unit, param::Lower lo, param::Upper hi,
               const char* source, const char* purpose) {
    add({std::string(key), type_name(x), unit, range_text(lo, hi), value_text(x, unit),
         std::string("*derived*, not a key: set from ") + source + "; " + purpose});
  }
  void flag(const char* key, bool x, const char* purpose) {
    add({key, "bool", "", "true, false", x ? "true" : "false", purpose});
  }
  void text(const char* key, const std::string& x, const char* purpose) {
    add({key, "text", "", "any", x.empty() ? "(empty)" : x, purpose});
  }
  template <class E, std::size_t N>
  void choice(const char* key, E x, const param::EnumName<E> (&names)[N], const char* purpose) {
    std::string allowed, value;
    for (const auto& n : names) {
      allowed += (allowed.empty() ? "" : ", ") + std::string(n.name);
      if (n.value == x) value = n.name;
    }
    add({key, "choice", "", allowed, value, purpose});
  }
  template <class S> void section(const char* key, const S& s, const char* purpose) {
    const std::string path = path_.empty() ? key : path_ + "." + key;
    out_.push_back(DocSection{path, purpose, {}});
    DocWriter sub(out_, path, out_.size() - 1);
    visit_params(sub, s);
  }
  template <class S> void flat_section(const char*, const S& s, const char*) {
    visit_params(*this, s);
  }

 private:
  void add(DocRow row) {
    row.key = path_ + "." + row.key;
    out_[index_].rows.push_back(std::move(row));
  }
  std::vector<DocSection>& out_;
  std::string path_;
  std::size_t index_;
};

// Each section with rows as "<heading> path", its purpose as a sentence, and its table.
void print_doc_sections(std::ostream& out, const std::vector<DocSection>& sections,
                        const std::string& heading);

}  // namespace dodge::params
